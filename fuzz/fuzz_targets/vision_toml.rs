#![no_main]
//! Fuzz target `vision_toml`: see harness/vision_toml.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/vision_toml.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
