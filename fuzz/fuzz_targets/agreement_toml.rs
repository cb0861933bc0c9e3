#![no_main]
//! Fuzz target `agreement_toml`: see harness/agreement_toml.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/agreement_toml.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
