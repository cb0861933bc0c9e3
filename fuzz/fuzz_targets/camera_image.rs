#![no_main]
//! Fuzz target `camera_image`: see harness/camera_image.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/camera_image.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
