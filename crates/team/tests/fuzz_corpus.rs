//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
#[path = "../../../fuzz/harness/corpus.rs"]
mod corpus;

#[path = "../../../fuzz/harness/agreement_toml.rs"]
mod agreement_toml;

#[test]
fn agreement_toml_corpus_decodes_without_panic() {
    corpus::replay("agreement_toml", agreement_toml::run);
}
