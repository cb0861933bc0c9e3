//! The corpus replay the crates' `tests/fuzz_corpus.rs` share: every file of
//! `fuzz/seeds/<target>`, `fuzz/corpus/<target>` and `fuzz/regressions/<target>` fed to the
//! target's harness, which must not panic.
use std::path::PathBuf;

/// Feeds every input kept for `target` to `run`; fails naming the first that panics.
pub fn replay(target: &str, run: impl Fn(&[u8]) + std::panic::RefUnwindSafe) {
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
    assert!(!inputs.is_empty(), "no corpus for {target}");
    for (path, bytes) in &inputs {
        let result = std::panic::catch_unwind(|| run(bytes));
        assert!(result.is_ok(), "{} panicked", path.display());
    }
}
