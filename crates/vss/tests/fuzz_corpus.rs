//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/vss_message.rs"]
mod vss_message;

#[test]
fn vss_message_corpus_decodes_without_panic() {
    corpus::replay("vss_message", vss_message::run);
}
