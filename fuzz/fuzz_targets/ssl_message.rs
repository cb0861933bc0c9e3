#![no_main]
//! Fuzz target `ssl_message`: see harness/ssl_message.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/ssl_message.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
