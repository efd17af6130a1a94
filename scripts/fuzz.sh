#!/usr/bin/env bash
# Fuzzes the readers: builds the libFuzzer targets of tests/fuzz (clang-14,
# ASan + UBSan, LIESLAM_FUZZ=ON) in build-fuzz and runs each for SECONDS
# seconds, one after the other (all of them, or the TARGETs named: g2o,
# imu_log, filter_log, known_inliers, trials_csv), starting from the seeds
# in data/ (small fixtures) and the hostile corpus in tests/corpus. New
# inputs go to build-fuzz/corpus, findings to build-fuzz/findings. Exits
# non-zero on any crash, leak, timeout, out-of-memory or sanitizer report.
#   scripts/fuzz.sh 300
#   scripts/fuzz.sh 300 filter_log
set -euo pipefail
seconds=${1:?usage: scripts/fuzz.sh SECONDS [TARGET...]}
shift
# Each target, in the order they run, with the folder of data/ and of
# tests/corpus/ its seeds come from.
fuzzers=(g2o:g2o imu_log:log filter_log:log known_inliers:known_inliers
  trials_csv:montecarlo recorded:recorded)
for target in "$@"; do
  if [[ " ${fuzzers[*]} " != *" $target:"* ]]; then
    echo "fuzz.sh: unknown target '$target' (${fuzzers[*]%%:*})" >&2
    exit 2
  fi
done
selected=()
for pair in "${fuzzers[@]}"; do
  if [ "$#" -eq 0 ] || [[ " $* " == *" ${pair%%:*} "* ]]; then
    selected+=("$pair")
  fi
done
targets=("${selected[@]%%:*}")
cd "$(dirname "$0")/.."
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DLIESLAM_FUZZ=ON -DLIESLAM_BUILD_TESTS=OFF \
  "${launcher[@]}" > /dev/null
cmake --build build-fuzz -j2 --target "${targets[@]/%/_fuzz}"
status=0
for pair in "${selected[@]}"; do
  target=${pair%%:*}
  corpus_dir=${pair#*:}
  mkdir -p "build-fuzz/corpus/$target" build-fuzz/findings
  log=build-fuzz/$target.log
  # -malloc_limit_mb: a reader must never allocate what a header claims
  # (docs: limits in the error messages); -timeout: nor hang on one input.
  if ! UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "build-fuzz/tests/fuzz/${target}_fuzz" -max_total_time="$seconds" \
      -max_len=8192 -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=256 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$target-" \
      "build-fuzz/corpus/$target" "data/$corpus_dir" \
      "tests/corpus/$corpus_dir" > "$log" 2>&1; then
    status=1
  fi
  if grep -q -e 'ERROR: ' -e 'runtime error' -e 'SUMMARY: ' "$log"; then
    status=1
  fi
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  echo "$target: ${executions:-?} executions in $seconds s (log $log)"
done
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: findings; see build-fuzz/*.log and build-fuzz/findings/" >&2
fi
exit "$status"
