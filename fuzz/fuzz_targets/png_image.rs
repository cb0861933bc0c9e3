#![no_main]
//! Fuzz target `png_image`: see harness/png_image.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/png_image.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
