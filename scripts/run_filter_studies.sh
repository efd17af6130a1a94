#!/usr/bin/env bash
# The Chapter 4 simulation studies of the SE(3) filters in one command:
# Table 4.1, the four noise sweeps of Table 4.2 (Figures 4.4 to 4.11), the
# initial-attitude sweep (Figure 4.12) and the four bias sweeps (Figures 4.16
# to 4.19), 50 trials each, into OUT/<study>/ (trials.csv, summary.md).
#   scripts/run_filter_studies.sh OUT [LIESLAM_BINARY] [THREADS]
set -euo pipefail
out=${1:?usage: scripts/run_filter_studies.sh OUT [LIESLAM_BINARY] [THREADS]}
lieslam=${2:-build/lieslam}
threads=${3:-2}
SECONDS=0
run() {
  local name=$1
  shift
  "$lieslam" filter-study --threads="$threads" --out="$out/$name" "$@" | tail -1
}
run table4.1
for sweep in gyro velocity measurement all; do
  run "$sweep" --sweep="$sweep"
  run "bias_$sweep" --sweep="$sweep" --bias
done
run attitude --sweep=attitude
echo "filter studies: ${SECONDS} s in total, into $out"
