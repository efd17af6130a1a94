#!/usr/bin/env bash
# scripts/slurm_montecarlo.sh without a cluster: the array variables Slurm
# sets are given by hand (scripts/check_sharding.sh runs it on a real one).
#   tests/scripts/slurm_montecarlo_test.sh LIESLAM_BINARY
set -euo pipefail
binary=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
script=$root/scripts/slurm_montecarlo.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
sweep=(--sweep=gyro --levels=0.05:0.05:0.05 --trials=2 --duration=1 --num_landmarks=4 --seed=7)
failures=0
check() {
  if [ "$1" = "$2" ]; then
    echo "ok: $3"
  else
    echo "FAILED: $3"
    echo "  expected: $2"
    echo "  got:      $1"
    failures=$((failures + 1))
  fi
}
# Runs the script as array task $1 of an array with minimum $2, maximum $3,
# $4 tasks and step $5, with the remaining arguments; prints the exit status
# and the first line of stderr.
task() {
  local id=$1 min=$2 max=$3 count=$4 step=$5
  shift 5
  local status=0
  env SLURM_ARRAY_TASK_ID="$id" SLURM_ARRAY_TASK_MIN="$min" SLURM_ARRAY_TASK_MAX="$max" \
    SLURM_ARRAY_TASK_COUNT="$count" SLURM_ARRAY_TASK_STEP="$step" \
    bash "$script" "$@" > out.txt 2> err.txt || status=$?
  echo "$status $(head -n 1 err.txt)"
}

usage="usage: sbatch --array=0-(N-1) $script [--shards=N] [--fresh] OUT [montecarlo flags...]"
# Task $1 of an array with minimum $2, maximum $3, $4 tasks and step $5 is
# refused for the array's shape; $6 names the case.
expect_shape_refused() {
  check "$(task "$1" "$2" "$3" "$4" "$5" mc "${sweep[@]}")" \
    "2 $script: the array must be 0-(N-1) with every index (got $2-$3, step $5, $4 tasks); to run some shards of N, pass --shards=N" \
    "$6"
}
expect_shape_refused 0 0 2 2 2 "a stepped array is refused"
expect_shape_refused 1 1 3 3 1 "an array that does not start at 0 is refused"
expect_shape_refused 2 0 2 2 1 "an array with a gap (0,2) is refused"
check "$(task 3 3 3 1 1 --shards=3 mc "${sweep[@]}")" \
  "2 $script: array task 3 is outside the 3 shards 0..2" \
  "a task outside --shards is refused"
check "$(task 0 0 0 1 1 --shards=x mc "${sweep[@]}")" \
  "2 $script: --shards must be a positive integer, got 'x'" \
  "--shards must be a number"
check "$(task 0 0 0 1 1 --bogus mc "${sweep[@]}")" \
  "2 $script: unknown option '--bogus'; $usage" \
  "an unknown option is refused"
check "$(LIESLAM=$work/none task 0 0 0 1 1 mc "${sweep[@]}")" \
  "2 $script: no lieslam binary at $work/none (build it: cmake --build build --target lieslam_cli; or set LIESLAM)" \
  "a missing binary is named"
status=0
env -u SLURM_ARRAY_TASK_ID bash "$script" mc 2> err.txt || status=$?
check "$status $(head -n 1 err.txt)" \
  "2 $script: not an array task; $usage" \
  "outside an array task"

# Shard 1 of 2 alone, then again: resumed with nothing to do; --fresh
# starts over.
export LIESLAM=$binary
check "$(task 1 1 1 1 1 --shards=2 mc "${sweep[@]}")" \
  "0 $script: job ? task 1: shard 1/2 into mc.shard1 (resuming) with $binary" "one shard rerun alone"
check "$(sed -n 2p err.txt)" "montecarlo: starting 1 trials in mc.shard1" "its start line"
task 1 1 1 1 1 --shards=2 mc "${sweep[@]}" > /dev/null
check "$(sed -n 2p err.txt)" "montecarlo: nothing left to do: all 1 trials complete in mc.shard1" \
  "a finished shard resumed"
check "$(task 1 1 1 1 1 --shards=2 --fresh mc "${sweep[@]}")" \
  "0 $script: job ? task 1: shard 1/2 into mc.shard1 with $binary" "--fresh does not resume"
check "$(sed -n 2p err.txt)" "montecarlo: starting 1 trials in mc.shard1" "--fresh starts over"
[ "$failures" = 0 ] || { echo "$failures failed"; exit 1; }
