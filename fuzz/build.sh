#!/bin/sh
# Builds the fuzz targets on stable Rust: the flags cargo-fuzz passes, without its
# nightly-only -Zsanitizer (Rust code is memory safe; what we hunt is panics, aborts,
# overflows, runaway allocation and hangs, which libFuzzer catches without ASan).
# --target keeps build scripts and proc macros uninstrumented.
set -e
cd "$(dirname "$0")"
export RUSTFLAGS="-Cpasses=sancov-module \
 -Cllvm-args=-sanitizer-coverage-level=4 \
 -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
 -Cllvm-args=-sanitizer-coverage-pc-table \
 -Cllvm-args=-sanitizer-coverage-trace-compares \
 -Cllvm-args=-sanitizer-coverage-stack-depth \
 --cfg fuzzing -Cdebug-assertions -Coverflow-checks"
exec cargo build --release --target x86_64-unknown-linux-gnu -j "${JOBS:-1}" "$@"
