#![no_main]
//! Fuzz target `ssl_log`: see harness/ssl_log.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/ssl_log.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
