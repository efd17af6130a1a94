#!/usr/bin/env bash
# One lieslam montecarlo shard per Slurm array task (docs/MONTE_CARLO.md,
# "On a Slurm cluster").
#   sbatch --array=0-15 scripts/slurm_montecarlo.sh OUT [montecarlo flags...]
# writes OUT.shard0 .. OUT.shard15 (and a log slurm-JOB_TASK.out each); when
# all tasks are done:
#   build/lieslam montecarlo-merge --out=OUT OUT.shard*
# Options, before OUT:
#   --shards=N  the run has N shards; the array may then be any subset of
#               0..N-1, e.g. to rerun shard 3 alone: sbatch --array=3 ...
#               --shards=16 OUT ... (without it the array must be 0-(N-1))
#   --fresh     start the shards over (by default a task keeps the complete
#               trials already in its shard directory: --resume, so that a
#               requeued or resubmitted task continues where it stopped)
# The lieslam binary: $LIESLAM if set, else build/lieslam beside this
# script's folder (found from the submitted script, not from the submit
# directory). With sbatch --export=NONE, pass it as --export=NONE,LIESLAM=PATH.
#
# CPUs: every trial solves on one thread and a task runs --threads trials at
# once, one per CPU it was given. One CPU per task (the default below) lets
# the scheduler start as many shards at once as there are free CPUs; ask for
# more (sbatch --cpus-per-task=K) to run fewer, wider tasks, e.g. where the
# site limits the jobs per user. The results do not depend on it.
#SBATCH --job-name=lieslam-montecarlo
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
# A requeued task appends to its log instead of truncating it.
#SBATCH --open-mode=append
set -euo pipefail

# Slurm runs a spooled copy of this script; name and locate the submitted
# one. Its path starts the job's Command, which is the path and the
# arguments joined by spaces (an array's first task id shows all the array's
# tasks, hence the first line).
script=$0
if [ -n "${SLURM_JOB_ID:-}" ] && command -v scontrol > /dev/null; then
  command_line=$(scontrol --oneliner show job "$SLURM_JOB_ID" 2> /dev/null |
    sed -n 's/.* Command=\(.*\) WorkDir=.*/\1/p' | head -n 1 || true)
  submitted=$command_line
  if [ $# -gt 0 ]; then submitted=${command_line%" $*"}; fi
  if [ -n "$submitted" ] && [ -f "$submitted" ]; then script=$submitted; fi
fi
fail() {
  echo "$script: $*" >&2
  exit 2
}
usage="usage: sbatch --array=0-(N-1) $script [--shards=N] [--fresh] OUT [montecarlo flags...]"

shards=
resume=--resume
while [ $# -gt 0 ]; do
  case $1 in
    --shards=*) shards=${1#--shards=} ;;
    --fresh) resume= ;;
    --) shift; break ;;
    *) break ;;
  esac
  shift
done
[ $# -ge 1 ] || fail "no OUT given; $usage"
case $1 in -*) fail "unknown option '$1'; $usage" ;; esac
out=$1
shift

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || fail "not an array task; $usage"
task=$SLURM_ARRAY_TASK_ID
if [ -n "$shards" ]; then
  case $shards in '' | *[!0-9]* | 0*) fail "--shards must be a positive integer, got '$shards'" ;; esac
  [ "$task" -lt "$shards" ] ||
    fail "array task $task is outside the $shards shards 0..$((shards - 1))"
else
  # Without --shards the array is the whole run: 0-(N-1), every index, so
  # that each task can take N from the array.
  min=${SLURM_ARRAY_TASK_MIN:-}
  max=${SLURM_ARRAY_TASK_MAX:-}
  count=${SLURM_ARRAY_TASK_COUNT:-}
  step=${SLURM_ARRAY_TASK_STEP:-1}
  if [ "$min" != 0 ] || [ "$step" != 1 ] || [ "$max" != $((count - 1)) ]; then
    fail "the array must be 0-(N-1) with every index (got ${min}-${max}, step $step, $count tasks); to run some shards of N, pass --shards=N"
  fi
  shards=$count
fi

if [ -n "${LIESLAM:-}" ]; then
  lieslam=$LIESLAM
else
  lieslam=$(cd "$(dirname "$script")/.." && pwd)/build/lieslam
fi
[ -x "$lieslam" ] ||
  fail "no lieslam binary at $lieslam (build it: cmake --build build --target lieslam_cli; or set LIESLAM)"

echo "$script: job ${SLURM_JOB_ID:-?} task $task: shard $task/$shards into ${out}.shard$task${resume:+ (resuming)} with $lieslam" >&2
exec "$lieslam" montecarlo \
  --shard="$task/$shards" \
  --threads="${SLURM_CPUS_PER_TASK:-1}" ${resume:+"$resume"} \
  --out="${out}.shard$task" "$@"
