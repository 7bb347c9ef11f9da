#!/usr/bin/env bash
# RUSTC_WRAPPER for stable Rust: adds the SanitizerCoverage instrumentation `cargo fuzz` adds
# (what libFuzzer needs for coverage guidance), only to artifacts built for the target (cargo
# passes `--target` to rustc for those alone when `cargo build --target` is given), never to build
# scripts and proc macros, which run on the host without libFuzzer's runtime. No AddressSanitizer:
# `-Zsanitizer` is nightly-only, and safe Rust does not need it to find panics and overflows.
rustc="$1"
shift
# Host artifacts (build scripts, proc macros) get no extra flags. (The fuzz crate builds vkhair
# without its `renderer` feature, so vkhair's build script compiles no shaders and links no
# shaderc here.)
# Under `cargo fuzz` (which instruments target artifacts itself) nothing is added:
#   RUSTC_BOOTSTRAP=1 RUSTC_WRAPPER=$PWD/rustc-sancov.sh cargo fuzz run <target>
for arg in "$@"; do
  case "$arg" in *sancov*) exec "$rustc" "$@" ;; esac
done
for arg in "$@"; do
  if [ "$arg" = "--target" ]; then
    exec "$rustc" "$@" \
      -Cpasses=sancov-module \
      -Cllvm-args=-sanitizer-coverage-level=4 \
      -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
      -Cllvm-args=-sanitizer-coverage-pc-table \
      -Cllvm-args=-sanitizer-coverage-trace-compares \
      -Cllvm-args=-sanitizer-coverage-stack-depth \
      --cfg fuzzing
  fi
done
exec "$rustc" "$@"
