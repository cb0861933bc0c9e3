//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/agent_datagram.rs"]
mod agent_datagram;

#[test]
fn agent_datagram_corpus_decodes_without_panic() {
    corpus::replay("agent_datagram", agent_datagram::run);
}
