#!/usr/bin/env bash
# SE-Sync (https://github.com/david-m-rosen/SE-Sync, commit 9b631b6), timed
# beside `lieslam pgo --certify` on the shared g2o files: both solve SE-Sync's
# semidefinite relaxation by the Riemannian staircase from the chordal start
# and certify the result, so their whole-process times compare. lieslam's
# process does more: it also refines the rounded poses under pgo's own
# objective. A file whose information matrices are positive definite only
# blockwise (cubicle) has no such objective with its own matrices: lieslam
# refuses it, and the script then times it with --information=isotropic,
# pgo's objective in SE-Sync's weights.
#
# SE-Sync itself is not built here: the repository carries no recipe that
# builds a third-party snapshot. The script expects SE-Sync's example driver
# (C++/examples/main.cpp, built in Release with the project's other CMake
# options at their defaults) under SESYNC_BINARY; /work/peers/build_sesync.sh
# is the recipe used, outside the repository. The driver takes only a file:
# chordal start, Simplified formulation, 4 threads, verbose.
#
# For each file, RUNS rounds, each of: lieslam, SE-Sync as built, SE-Sync held
# to one thread. Interleaved, so that load from elsewhere on the machine falls
# on all three alike. Wall and CPU (user + system) time of the whole process,
# by bash's time keyword; medians over the rounds.
#
# The one-thread column is not SE-Sync's default: its driver asks for 4
# OpenMP threads, and its problem construction runs with OpenMP's default
# (one per core) and OpenBLAS's threads. On a machine whose cores are busy
# those threads wait for each other; OMP_THREAD_LIMIT=1 (which also caps the
# driver's omp_set_num_threads(4)) and OPENBLAS_NUM_THREADS=1 show what that
# costs, and match lieslam's default of one thread.
#
# SE-Sync's driver prints with std::cout's 6 significant digits. If
# SESYNC_DIGITS is built, it is run once per file, untimed, for the values
# at 17 digits (the same options; it prints only the result fields).
#
# Environment:
#   LIESLAM_PEERS_DIR  where peers live (default /work/peers if that exists,
#                      else $HOME/peers)
#   SESYNC_BINARY      SE-Sync's driver (default
#                      $LIESLAM_PEERS_DIR/sesync-build/bin/SE-Sync)
#   SESYNC_DIGITS      the 17-digit driver (default
#                      $LIESLAM_PEERS_DIR/sesync-digits/build/SE-Sync-digits)
#   LIESLAM_BINARY     lieslam's command-line tool (default build/lieslam)
#   LIESLAM_DATA       the shared data folder, holding g2o/*.g2o (default
#                      ../shared/data beside the project root)
#   RUNS               rounds per file (default 5)
set -euo pipefail

source "$(dirname "$0")/peers.sh"
sesync_bin=${SESYNC_BINARY:-$peers/sesync-build/bin/SE-Sync}
sesync_digits=${SESYNC_DIGITS:-$peers/sesync-digits/build/SE-Sync-digits}
lieslam_bin=${LIESLAM_BINARY:-$root/build/lieslam}
data=${LIESLAM_DATA:-$root/../shared/data}
runs=${RUNS:-5}

require -x "$sesync_bin" "no SE-Sync driver at $sesync_bin (set SESYNC_BINARY):\
 build SE-Sync there first (Release, C++/examples' SE-Sync target)"
require -x "$lieslam_bin" "no lieslam at $lieslam_bin (set LIESLAM_BINARY)"
files=("$data"/g2o/*.g2o)
if [[ ! -f "${files[0]}" ]]; then
  echo "no g2o files under $data/g2o (set LIESLAM_DATA)" >&2
  exit 1
fi

# Everything the programs write goes to a scratch folder, which is also the
# working directory: nothing lands in the repository.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

echo "SE-Sync: $sesync_bin"
if [[ -f "$peers/sesync-src/SOURCES" ]]; then
  echo "  commits of the sources the recipe built ($peers/sesync-src/SOURCES):"
  sed 's/^/    /' "$peers/sesync-src/SOURCES"
fi
# lieslam's build folder may be rebuilt while a long run goes on (a shared
# machine); a copy keeps every round on one binary, which links only system
# libraries.
cp "$lieslam_bin" "$tmp/lieslam"
echo "lieslam: $lieslam_bin ($("$tmp/lieslam" --version 2>&1 | head -1)," \
     "built $(date -r "$lieslam_bin" '+%F %T')," \
     "sha256 $(sha256sum "$tmp/lieslam" | cut -c1-16))"
echo "data: $data/g2o; $runs rounds per file; $(nproc) cores," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo

# Runs "$@" once with its stdout and stderr in the file $out; prints
# "WALL CPU EXIT" (seconds, seconds, exit status).
time_once() {
  local TIMEFORMAT='%3R %3U %3S' t rc=0
  t=$({ time "$@" >"$out" 2>&1; } 2>&1) || rc=$?
  awk -v rc="$rc" '{printf "%.3f %.3f %d\n", $1, $2 + $3, rc}' <<<"$t"
}

# The median of its arguments.
median() {
  printf '%s\n' "$@" | sort -g |
    awk '{x[NR] = $1}
         END {m = (NR % 2) ? x[(NR + 1) / 2] : (x[NR / 2] + x[NR / 2 + 1]) / 2
              printf "%.3f", m}'
}

# From a verbose SE-Sync output: the status line, the printed F(Y) and F(x),
# the trust-region iterations of each staircase level ("Iter:" lines; the
# last is the stopping test when the gradient tolerance stops the level), the
# truncated-CG iterations over all levels, and SE-Sync's own times.
sesync_summary() {
  awk '
    /^Constructing SE-Sync problem instance/ {construct = $(NF - 1)}
    /SE-Sync initialization finished; elapsed time:/ {init = $(NF - 1)}
    /RIEMANNIAN STAIRCASE \(level r = / {
      level = $0; sub(/.*r = /, "", level); sub(/\).*/, "", level)
      levels = levels (levels == "" ? "" : ",") "r" level ":"
      iters[level] = 0; order[++n] = level
    }
    /^Iter:/ {
      ++iters[level]
      if (match($0, /inner iters: *[0-9]+/)) {
        s = substr($0, RSTART, RLENGTH); sub(/.*: */, "", s); tcg += s
      }
    }
    /^Found first-order critical point with value/ {
      t = $0; sub(/.*Elapsed computation time: /, "", t); tr += t + 0
    }
    /^(Found second-order critical point|Saddle point detected)/ {
      t = $0; sub(/.*Elapsed computation time: /, "", t); verify += t + 0
    }
    /^Value of dual SDP solution F\(Y\):/ {FY = $NF}
    /^Value of rounded pose estimates F\(x\):/ {Fx = $NF}
    /^Total elapsed computation time:/ {total = $(NF - 1)}
    /^(Found global optimum!|WARNING)/ {status = $0}
    END {
      its = ""
      for (i = 1; i <= n; ++i)
        its = its (i > 1 ? "," : "") "r" order[i] ":" iters[order[i]]
      printf "status=%s\nFY=%s\nFx=%s\niters=%s\ntcg=%d\nstaircase=%.3f\n", \
             status, FY, Fx, its, tcg, tr + verify
      printf "times=construct %s s, chordal %s s, staircase %.3f s " \
             "(trust region %.3f s, verification %.3f s), total %s s\n", \
             construct, init, tr + verify, tr, verify, total
    }' "$1"
}

out="$tmp/out"
rows=()
details=()
for file in "${files[@]}"; do
  name=$(basename "$file" .g2o)
  lw=() lc=() sw=() sc=() ow=() oc=()
  information=()
  if ! "$tmp/lieslam" pgo "$file" --max_iterations=0 \
       --output="$tmp/lieslam.g2o" >/dev/null 2>"$tmp/refusal" &&
     grep -q -- '--information=isotropic' "$tmp/refusal"; then
    information=(--information=isotropic)
  fi
  for ((i = 0; i < runs; ++i)); do
    read -r w c rc < <(time_once "$tmp/lieslam" pgo "$file" --certify \
                                 "${information[@]}" --output="$tmp/lieslam.g2o")
    # Exit 4: not certified, 5: the staircase's rank or time limit; both
    # still solved, so timed. Any other failure is a refusal of the file,
    # whose reason is the last line printed.
    case $rc in
      0) lieslam_status="ok${information:+, ${information[*]}}" ;;
      4) lieslam_status="not certified (exit 4)" ;;
      5) lieslam_status="staircase limit (exit 5)" ;;
      *) lieslam_status="refused (exit $rc: $(tail -1 "$out"))" ;;
    esac
    lw+=("$w") lc+=("$c")
    lieslam_lines=$(grep -E '^(certified|F|F_SDP|relative gap|rank|times):' "$out" || true)
    certified=$(sed -n 's/^certified: //p' "$out")

    read -r w c rc < <(time_once "$sesync_bin" "$file")
    sesync_rc=$rc
    sw+=("$w") sc+=("$c")
    cp "$out" "$tmp/sesync.out"

    read -r w c rc < <(OMP_THREAD_LIMIT=1 OPENBLAS_NUM_THREADS=1 \
                         time_once "$sesync_bin" "$file")
    ow+=("$w") oc+=("$c")
  done

  if [[ $lieslam_status == refused* ]]; then
    lmed=refused certified=-
  else
    lmed=$(median "${lw[@]}")
  fi
  smed=$(median "${sw[@]}")
  omed=$(median "${ow[@]}")
  declare -A s=()
  while IFS='=' read -r k v; do s[$k]=$v; done < <(sesync_summary "$tmp/sesync.out")
  if ((sesync_rc != 0)) || [[ -z "${s[FY]}" ]]; then
    smed="failed (exit $sesync_rc)"
  fi
  ratio=- ratio1=-
  if [[ $lmed != refused && $smed != failed* ]]; then
    ratio=$(awk -v a="$lmed" -v b="$smed" 'BEGIN {printf "%.2f", a / b}')
    ratio1=$(awk -v a="$lmed" -v b="$omed" 'BEGIN {printf "%.2f", a / b}')
  fi
  rows+=("$name | $lmed | ${certified:-?} | $smed | $ratio | $omed | $ratio1 | ${s[FY]} | ${s[iters]} | ${s[staircase]}")

  detail="$name:"$'\n'"  lieslam ($lieslam_status): wall ${lw[*]} s, CPU median $(median "${lc[@]}") s"
  if [[ -n $lieslam_lines ]]; then
    detail+=$'\n'"    ${lieslam_lines//$'\n'/$'\n'    }"
  fi
  detail+=$'\n'"  SE-Sync: wall ${sw[*]} s, CPU median $(median "${sc[@]}") s; one thread: wall ${ow[*]} s, CPU median $(median "${oc[@]}") s"
  detail+=$'\n'"    ${s[status]} F(Y) ${s[FY]}, F(x) ${s[Fx]} (as printed)"
  detail+=$'\n'"    trust-region iterations ${s[iters]}, truncated-CG iterations ${s[tcg]}"
  detail+=$'\n'"    ${s[times]} (SE-Sync's own clocks, last round)"
  if [[ -x "$sesync_digits" ]]; then
    "$sesync_digits" "$file" >"$out" 2>&1 || true
    detail+=$'\n'"    17 digits: $(grep -E '^(F\(Y\)|tr\(Lambda\)|F\(x\)) ' "$out" | paste -sd';' | sed 's/;/; /g')"
  fi
  details+=("$detail")
  unset s
done

echo "whole-process wall time, median of $runs (seconds):"
echo "file | lieslam | lieslam certified | SE-Sync | lieslam/SE-Sync |" \
     "SE-Sync one thread | lieslam/SE-Sync one thread |" \
     "SE-Sync F(Y) as printed | SE-Sync trust-region iterations per level |" \
     "SE-Sync staircase s (its own clock, last round)"
printf '%s\n' "${rows[@]}"
echo
printf '%s\n' "${details[@]}"
