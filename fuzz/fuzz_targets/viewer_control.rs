#![no_main]
//! Fuzz target `viewer_control`: see harness/viewer_control.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/viewer_control.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
