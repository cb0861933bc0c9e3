#![no_main]
//! Fuzz target `vss_message`: see harness/vss_message.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/vss_message.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
