//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/ssl_message.rs"]
mod ssl_message;

#[test]
fn ssl_message_corpus_decodes_without_panic() {
    corpus::replay("ssl_message", ssl_message::run);
}

#[path = "../../../fuzz/harness/ssl_log.rs"]
mod ssl_log;

#[test]
fn ssl_log_corpus_decodes_without_panic() {
    corpus::replay("ssl_log", ssl_log::run);
}
