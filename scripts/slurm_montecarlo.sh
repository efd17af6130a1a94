#!/usr/bin/env bash
# One lieslam montecarlo shard per Slurm array task (docs/MONTE_CARLO.md).
#   sbatch --array=0-15 scripts/slurm_montecarlo.sh OUT [montecarlo flags...]
# writes OUT.shard0 .. OUT.shard15; when all tasks are done:
#   ./build/lieslam montecarlo-merge --out=OUT OUT.shard*
# --resume makes a requeued task continue where it stopped.
#SBATCH --job-name=lieslam-montecarlo
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 OUT [montecarlo flags...]" >&2
  exit 2
fi
out=$1
shift
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-(N-1)}"
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ]; then
  echo "$0: the array must start at 0 (--array=0-(N-1))" >&2
  exit 2
fi
exec "${LIESLAM:-./build/lieslam}" montecarlo \
  --shard="${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --threads="${SLURM_CPUS_PER_TASK:-1}" --resume \
  --out="${out}.shard${SLURM_ARRAY_TASK_ID}" "$@"
