#!/usr/bin/env bash
# The stereo filter studies of thesis Section 4.2.4 in one command, with their
# figures: Figure 4.13 (initial attitude sweep, 50 trials a level), Figure
# 4.14 (500 simulated trials) and, given the Starry Night dataset3.mat,
# Figure 4.15 (500 trials on the real log), into OUT/<study>/ (trials.csv,
# summary.md, shares.md, figure.png); the last two also with --own_errors
# (OUT/<study>_own/: each filter starts from the draw in its own error).
#   scripts/run_stereo_filter_studies.sh OUT [DATASET3.mat] [LIESLAM_BINARY] [THREADS]
set -euo pipefail
usage="usage: scripts/run_stereo_filter_studies.sh OUT [DATASET3.mat] [LIESLAM_BINARY] [THREADS]"
out=${1:?$usage}
mat=${2:-}
lieslam=${3:-build/lieslam}
threads=${4:-2}
here=$(cd "$(dirname "$0")" && pwd)
SECONDS=0
study() {
  local name=$1 title=$2
  shift 2
  "$lieslam" filter-study --threads="$threads" --out="$out/$name" "$@" | tail -1
  /usr/bin/python3 "$here/plot_stereo_filter_study.py" "$out/$name" \
    "$out/$name/figure.png" "$title"
}
study fig4.13 "Figure 4.13: simulation, initial attitude sweep" --sweep=stereo-attitude
study fig4.14 "Figure 4.14: simulation" --sweep=stereo
study fig4.14_own "Figure 4.14: simulation, own-error starts" --sweep=stereo --own_errors
if [[ -n $mat ]]; then
  mkdir -p "$out"
  /usr/bin/python3 "$here/convert_starry_night.py" "$mat" "$out/starry_night.log" > /dev/null
  study fig4.15 "Figure 4.15: Starry Night" --sweep=stereo-real --data="$out/starry_night.log"
  study fig4.15_own "Figure 4.15: Starry Night, own-error starts" --sweep=stereo-real \
    --data="$out/starry_night.log" --own_errors
fi
echo "stereo filter studies: ${SECONDS} s in total, into $out"
