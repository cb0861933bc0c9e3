//! The fuzz corpus and every crash input the fuzzer found (`fuzz/`, docs/robustness.md),
//! fed again to the decoders they were found for: each returns a value or a typed error
//! and never panics.
use std::path::PathBuf;

/// Every file of `fuzz/seeds/<target>`, `fuzz/corpus/<target>` and `fuzz/regressions/<target>`.
fn inputs(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let fuzz = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut inputs = Vec::new();
    for dir in ["seeds", "corpus", "regressions"] {
        let Ok(entries) = std::fs::read_dir(fuzz.join(dir).join(target)) else {
            continue;
        };
        for entry in entries.flatten() {
            if let Ok(bytes) = std::fs::read(entry.path()) {
                inputs.push((entry.path(), bytes));
            }
        }
    }
    inputs.sort();
    inputs
}

#[path = "../../../fuzz/harness/ssl_message.rs"]
mod ssl_message;

#[test]
fn ssl_message_corpus_decodes_without_panic() {
    let inputs = inputs("ssl_message");
    assert!(!inputs.is_empty(), "no corpus for ssl_message");
    for (path, bytes) in &inputs {
        let result = std::panic::catch_unwind(|| ssl_message::run(bytes));
        assert!(result.is_ok(), "{} panicked", path.display());
    }
}

#[path = "../../../fuzz/harness/ssl_log.rs"]
mod ssl_log;

#[test]
fn ssl_log_corpus_decodes_without_panic() {
    let inputs = inputs("ssl_log");
    assert!(!inputs.is_empty(), "no corpus for ssl_log");
    for (path, bytes) in &inputs {
        let result = std::panic::catch_unwind(|| ssl_log::run(bytes));
        assert!(result.is_ok(), "{} panicked", path.display());
    }
}
