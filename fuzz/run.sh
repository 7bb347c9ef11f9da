#!/usr/bin/env bash
# Builds the fuzz targets on stable Rust and runs each for a while:
#   fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]      (default 600 s; targets hair tfx usc_data usda usdc usdz obj)
# FUZZ_PROFILE=smoke builds with fuzz/Cargo.toml's `smoke` profile (less optimisation, no debug
# info: a shorter build for the few-second CI smoke; the default `release` is for long runs).
# e.g. `fuzz/run.sh 5` is the CI smoke, `nice -n 19 fuzz/run.sh 600` the maintained 10-minute run.
# libFuzzer (from the libfuzzer-sys crate) guides the search by coverage; `rustc-sancov.sh` adds
# the instrumentation that `cargo fuzz` would add, so no nightly toolchain is needed. With
# cargo-fuzz installed, `RUSTC_BOOTSTRAP=1 RUSTC_WRAPPER=$PWD/rustc-sancov.sh cargo fuzz run <target>`
# in fuzz/ works too (with AddressSanitizer).
# The corpus grows in fuzz/corpus/<target> (kept between runs, not committed) from the seeds in
# fuzz/seeds/<target> (committed; `VKHAIR_UPDATE_SEEDS=1 cargo test --test fuzz_seeds` rewrites them). A crash, a panic, an
# allocation beyond the bound or a multi-line error stops the run, saves the input under
# fuzz/artifacts/<target>/ and makes the exit status 1 (copy it to fuzz/regressions/<target>/ once
# fixed: every run replays those first). One summary line per target is printed:
#   fuzz <target>: <seconds> s, <executions> executions, <corpus entries> corpus entries, <crashes> crashes
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-600}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(hair tfx usc_data usda usdc usdz obj)
triple=$(rustc -vV | sed -n 's/^host: //p')

profile=${FUZZ_PROFILE:-release}
# Its own target folder whatever CARGO_TARGET_DIR says: the instrumented artifacts must not mix
# with the main build's, and `$bin` below is looked up here.
RUSTC_WRAPPER="$PWD/rustc-sancov.sh" cargo build --profile "$profile" --target "$triple" --bins \
  --target-dir target
bin="target/$triple/$profile"

status=0
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t" "artifacts/$t"
  log="artifacts/$t/last-run.log"
  set +e
  # Past crashes first: libFuzzer runs the given files once each.
  if [ -d "regressions/$t" ]; then
    if ! "$bin/$t" regressions/$t/* > "$log" 2>&1; then
      echo "fuzz $t: a past crash in regressions/$t is back; see $log" >&2
      status=1
      continue
    fi
  fi
  # -rss_limit_mb and -malloc_limit_mb back up the per-input bound the targets assert.
  "$bin/$t" "corpus/$t" "seeds/$t" -max_total_time="$seconds" -max_len=65536 \
    -rss_limit_mb=2048 -malloc_limit_mb=512 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="artifacts/$t/" > "$log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  entries=$(find "corpus/$t" -type f | wc -l)
  crashes=$(find "artifacts/$t" -type f \( -name 'crash-*' -o -name 'oom-*' -o -name 'timeout-*' -o -name 'leak-*' \) | wc -l)
  echo "fuzz $t: $seconds s, ${runs:-?} executions, $entries corpus entries, $crashes crashes"
  if [ $rc -ne 0 ] || [ "$crashes" -ne 0 ]; then
    echo "fuzz $t failed (exit $rc); the last lines of $log:" >&2
    tail -n 30 "$log" >&2
    status=1
  fi
done
exit $status
