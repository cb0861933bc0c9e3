//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/viewer_control.rs"]
mod viewer_control;

#[test]
fn viewer_control_corpus_decodes_without_panic() {
    corpus::replay("viewer_control", viewer_control::run);
}

#[path = "../../../fuzz/harness/recording.rs"]
mod recording;

#[test]
fn recording_corpus_reads_without_panic() {
    corpus::replay("recording", recording::run);
}
