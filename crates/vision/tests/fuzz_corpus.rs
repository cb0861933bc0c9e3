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

#[path = "../../../fuzz/harness/vision_toml.rs"]
mod vision_toml;

#[test]
fn vision_toml_corpus_decodes_without_panic() {
    let inputs = inputs("vision_toml");
    assert!(!inputs.is_empty(), "no corpus for vision_toml");
    for (path, bytes) in &inputs {
        let result = std::panic::catch_unwind(|| vision_toml::run(bytes));
        assert!(result.is_ok(), "{} panicked", path.display());
    }
}
