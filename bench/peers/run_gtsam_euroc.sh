#!/usr/bin/env bash
# The GTSAM peer of the EuRoC keyframe benchmark, timed beside lieslam on the
# same sequences and the same synthetic position fixes (drawn from the ground
# truth: shared/data/README.md, "euroc/*/fixes/").
#
# GTSAM itself is not built here: the repository carries no recipe that
# builds a third-party snapshot. The script expects an installed GTSAM 4.3a
# (one with lib/cmake/GTSAM/GTSAMConfig.cmake) under GTSAM_PREFIX, builds the
# driver bench/peers/gtsam_euroc.cc against it outside the repository, and
# runs it on the three sequences and the MH_04 outage file, each RUNS times,
# timing the whole process; it prints the driver's line and the best and
# median wall times.
#
# Environment:
#   LIESLAM_PEERS_DIR  where peers live and the driver is built (default
#                      /work/peers if that exists, else $HOME/peers)
#   GTSAM_PREFIX       installed GTSAM (default
#                      $LIESLAM_PEERS_DIR/gtsam-build/install)
#   LIESLAM_EUROC      the EuRoC folder (default ../shared/data/euroc beside
#                      the project root)
#   LIESLAM_BIN        lieslam's command-line tool (default build/lieslam)
#   RUNS               runs per case (default 3)
set -euo pipefail

source "$(dirname "$0")/peers.sh"
gtsam_prefix=${GTSAM_PREFIX:-$peers/gtsam-build/install}
euroc=${LIESLAM_EUROC:-$root/../shared/data/euroc}
lieslam_bin=${LIESLAM_BIN:-$root/build/lieslam}
runs=${RUNS:-3}

require -f "$gtsam_prefix/lib/cmake/GTSAM/GTSAMConfig.cmake" \
  "no installed GTSAM under $gtsam_prefix (set GTSAM_PREFIX): install GTSAM 4.3a\
 there first (Release, no Boost features, system Eigen)"
require -d "$euroc" "no EuRoC data at $euroc (set LIESLAM_EUROC)"

# The driver, built outside the repository; nice and two jobs so a build
# never takes the machine from someone else's.
driver_build="$peers/gtsam_euroc-build"
nice -n 19 cmake -S "$root/bench/peers" -B "$driver_build" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$gtsam_prefix" >/dev/null
nice -n 19 cmake --build "$driver_build" -j2 >/dev/null
driver="$driver_build/gtsam_euroc"

# Runs "$@" once with its output in the file $out; prints its wall time and
# its CPU time (user + system), in seconds. The CPU time says how much of a
# wall time on a busy machine is waiting for a core.
time_once() {
  local TIMEFORMAT='%R %U %S' t
  t=$({ time "$@" >"$out" 2>&1; } 2>&1) || true
  awk '{printf "%.3f %.3f\n", $1, $2 + $3}' <<<"$t"
}

# Runs "$@" $runs times; prints the best and median wall times and the
# median CPU time, in seconds, and leaves the last run's output in $out.
time_runs() {
  local i
  for ((i = 0; i < runs; ++i)); do time_once "$@"; done |
    awk '{w[NR] = $1; c[NR] = $2}
         function median(x, n,   i, j, t) {
           for (i = 2; i <= n; ++i)
             for (j = i; j > 1 && x[j - 1] > x[j]; --j) {
               t = x[j]; x[j] = x[j - 1]; x[j - 1] = t
             }
           return (n % 2) ? x[(n + 1) / 2] : (x[n / 2] + x[n / 2 + 1]) / 2
         }
         END {m = median(w, NR); printf "%.3f %.3f %.3f\n", w[1], m, median(c, NR)}'
}

# ---- lieslam beside the peer ---------------------------------------------
# lieslam's keyframe batch on the same sequence and fixes, timed the same way
# right after the peer. Until the tool takes a EuRoC folder and a fix file
# (slam --fixes), only the peer is timed.
lieslam_command() {  # SEQ_DIR FIXES_FILE; sets the array lieslam_cmd
  # The smoother with its start and marginals, as the peer's whole program;
  # the baselines (forward filter, dead reckoning) left out, as the peer has
  # none. The outage needs keyframes in the gap (dt:0.1), as the peer's.
  local keyframes=measurements
  [[ "$2" == *outage* ]] && keyframes=dt:0.1
  lieslam_cmd=("$lieslam_bin" slam --data="$1" --fixes="$2"
               --keyframes="$keyframes" --solver=gauss_newton
               --imu_noise_scale=10 --baselines=false)
}
lieslam_available() {
  local help
  [[ -x "$lieslam_bin" ]] || return 1
  help=$("$lieslam_bin" slam --help 2>&1 || true)
  grep -q -- '--fixes' <<<"$help"
}
# ---------------------------------------------------------------------------

if lieslam_available; then
  with_lieslam=1
else
  with_lieslam=0
  echo "lieslam: '$lieslam_bin slam --data=SEQ --fixes=FIXES" \
       "--keyframes=measurements' is not available yet; timing the peer only"
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT
fixes=fixes/position_10hz_sigma0.02.csv
cases=(
  "MH_04_difficult|$fixes|"
  "V1_02_medium|$fixes|"
  "V2_01_easy|$fixes|"
  "MH_04_difficult|fixes/position_10hz_sigma0.02_outage44-54s.csv|--gap=44,54"
)
summary=()
for c in "${cases[@]}"; do
  IFS='|' read -r seq fix extra <<<"$c"
  dir="$euroc/$seq"
  label=$seq
  [[ -n "$extra" ]] && label="$seq+outage"
  # shellcheck disable=SC2086  # $extra is one flag or none
  read -r best median cpu < <(time_runs "$driver" "$dir" "$dir/$fix" \
                                  --label="$label" $extra)
  if ! line=$(grep -E '^[^ ]+ fixes=' "$out"); then
    echo "gtsam_euroc failed on $label:" >&2
    cat "$out" >&2
    exit 1
  fi
  echo "$line"
  row="$label | gtsam ${best} / ${median} s (CPU ${cpu} s)"
  if ((with_lieslam)); then
    lieslam_command "$dir" "$dir/$fix"
    read -r lbest lmedian lcpu < <(time_runs "${lieslam_cmd[@]}")
    echo "lieslam on $label:"
    sed 's/^/  /' "$out"
    row="$row | lieslam ${lbest} / ${lmedian} s (CPU ${lcpu} s)"
  fi
  summary+=("$row")
done
echo
echo "whole-process wall time, best / median of $runs (median CPU time):"
printf '  %s\n' "${summary[@]}"
