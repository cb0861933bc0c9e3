#![no_main]
//! Fuzz target `recording`: see harness/recording.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/recording.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
