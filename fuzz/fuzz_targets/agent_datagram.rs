#![no_main]
//! Fuzz target `agent_datagram`: see harness/agent_datagram.rs (shared with the crate's corpus test).
use libfuzzer_sys::fuzz_target;

#[path = "../harness/agent_datagram.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::run(data));
