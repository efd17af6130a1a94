#!/usr/bin/env bash
# Sharded Monte Carlo runs end to end, as a user runs them
# (docs/MONTE_CARLO.md): the README's GNU parallel line, and
# scripts/slurm_montecarlo.sh on a one-node Slurm cluster on localhost
# started here (munge, slurmctld, slurmd; no cgroups, no accounting) and
# stopped by the process ids it started. Every merged run must equal the
# unsharded one apart from the wall-time columns.
#   scripts/check_sharding.sh [--install] [--binary=PATH] [--keep]
# --install  apt-get installs GNU parallel and Slurm (slurmctld, slurmd,
#            slurm-client, munge) when missing (root only)
# --binary   the lieslam binary (default: build/lieslam of this clone)
# --keep     keep the work folder (its path is printed)
# A stage the machine cannot run (no parallel; for Slurm: not root, no Slurm,
# or daemons that do not come up) is skipped with a line "SKIP: <stage>:
# <reason>", not failed; any other failure exits non-zero.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
binary=$root/build/lieslam
install=false
keep=false
for arg in "$@"; do
  case $arg in
    --install) install=true ;;
    --binary=*) binary=${arg#--binary=} ;;
    --keep) keep=true ;;
    *) echo "$0: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done
[ -x "$binary" ] || { echo "$0: no lieslam binary at $binary" >&2; exit 2; }
binary=$(cd "$(dirname "$binary")" && pwd)/$(basename "$binary")

work=$(mktemp -d "${TMPDIR:-/tmp}/lieslam-sharding.XXXXXX")
daemons=()
cleanup() {
  local status=$?
  if [ ${#daemons[@]} -gt 0 ]; then
    scancel --user="$(id -un)" 2> /dev/null || true
    kill "${daemons[@]}" 2> /dev/null || true
    wait "${daemons[@]}" 2> /dev/null || true
  fi
  if $keep || [ $status != 0 ]; then
    echo "check_sharding: work folder kept: $work"
  else
    rm -rf "$work"
  fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
pass() { echo "PASS: $* (${SECONDS} s)"; }

# 2 levels x 2 trials: 4 trials of 12 solves each, about 1 s in Release.
sweep=(--sweep=gyro --levels=0.05:0.05:0.1 --trials=2 --duration=1
  --num_landmarks=4 --seed=7)

# CSV file A without the named column, as lines.
without_column() {
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) drop = i
    if (!drop) { print "no column " name > "/dev/stderr"; exit 1 } }
  { line = ""; for (i = 1; i <= NF; ++i) if (i != drop) line = line $i ","; print line }' "$1"
}
# Succeeds when run folders A and B hold the same results: iterations.csv
# and run.json byte for byte, trials.csv and summary.csv apart from their
# wall-time columns.
same_results() {
  cmp -s "$1/iterations.csv" "$2/iterations.csv" &&
    cmp -s "$1/run.json" "$2/run.json" &&
    cmp -s <(without_column "$1/trials.csv" time_s) \
      <(without_column "$2/trials.csv" time_s) &&
    cmp -s <(without_column "$1/summary.csv" mean_time_s) \
      <(without_column "$2/summary.csv" mean_time_s)
}
expect_same() {
  same_results "$1" "$2" || fail "$3: $2 differs from $1"
  pass "$3"
}

cd "$work"
"$binary" montecarlo "${sweep[@]}" --out=reference 2> reference.log ||
  fail "the unsharded run: $(tail -1 reference.log)"
"$binary" montecarlo "${sweep[@]}" --threads=2 --out=again 2> /dev/null
expect_same reference again "a second unsharded run gives the same files"
# The comparison itself must see a changed result (one more digit in a final
# cost) and must not count a changed wall time.
# trials.csv of run A with the named column of its first row edited.
edit_first_row() {
  awk -F, -v OFS=, -v name="$2" -v edit="$3" '
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i }
    NR == 2 { $c = edit == "append" ? $c "1" : edit } { print }' "$1/trials.csv"
}
cp -r again changed
edit_first_row again final_cost append > changed/trials.csv
! same_results reference changed || fail "the comparison missed a changed final cost"
edit_first_row again time_s 12345 > changed/trials.csv
same_results reference changed || fail "the comparison counted a wall time"
pass "the comparison sees a changed result and ignores wall times"

# ---------------------------------------------------------------- parallel
install_packages() {
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$@" \
    > "$work/apt.log" 2>&1
}
if ! command -v parallel > /dev/null && $install && [ "$(id -u)" = 0 ]; then
  install_packages parallel || true
fi
if command -v parallel > /dev/null; then
  mkdir parallel
  # The README's line, on the small sweep, from a folder of its own.
  (cd parallel &&
    parallel "$binary" montecarlo --shard={}/4 --out=mc.shard{} "${sweep[@]}" ::: 0 1 2 3 \
      2> parallel.log &&
    "$binary" montecarlo-merge --out=mc mc.shard0 mc.shard1 mc.shard2 mc.shard3) ||
    fail "GNU parallel: $(tail -3 parallel/parallel.log)"
  expect_same reference parallel/mc "GNU parallel: 4 shards merged equal the unsharded run"
else
  echo "SKIP: parallel: GNU parallel is not installed (--install installs it)"
fi

# ------------------------------------------------------------------- Slurm
skip_slurm() {
  echo "SKIP: slurm: $*"
  exit 0
}
slurm_commands=(munged mungekey slurmctld slurmd sbatch scontrol squeue sinfo)
missing() {
  for c in "${slurm_commands[@]}"; do command -v "$c" > /dev/null || return 0; done
  return 1
}
[ "$(id -u)" = 0 ] || skip_slurm "the daemons need root (running as $(id -un))"
if missing && $install; then
  install_packages slurmctld slurmd slurm-client munge ||
    skip_slurm "apt-get could not install Slurm: $(tail -1 "$work/apt.log")"
fi
missing && skip_slurm "Slurm is not installed (--install installs it)"

cluster=$work/cluster
mkdir -m 0700 "$cluster" "$cluster/state" "$cluster/spool"
chmod 0755 "$cluster"
mungekey --create --keyfile="$cluster/munge.key"
munged --foreground --force --socket="$cluster/munge.socket" \
  --key-file="$cluster/munge.key" --log-file="$cluster/munged.log" \
  --pid-file="$cluster/munged.pid" --seed-file="$cluster/munged.seed" \
  > "$cluster/munged.out" 2>&1 &
daemons+=($!)
node=$(hostname -s)
cat > "$cluster/slurm.conf" << EOF
ClusterName=lieslam-check
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$cluster/munge.socket,cred_expire=10
CredType=cred/munge
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool/slurmd
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/slurmctld.log
SlurmdLogFile=$cluster/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=check Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$cluster/slurm.conf
sleep 1
slurmctld -D -f "$SLURM_CONF" > "$cluster/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" > "$cluster/slurmd.out" 2>&1 &
daemons+=($!)
up=false
for _ in $(seq 60); do
  if [ "$(sinfo -h -o %t 2> /dev/null)" = idle ]; then up=true; break; fi
  sleep 0.5
done
$up || skip_slurm "the one-node cluster did not come up in 30 s: $(tail -1 "$cluster/slurmctld.log" 2> /dev/null)"
pass "slurm: one-node cluster up (slurmctld, slurmd, munged: ${daemons[*]})"

script=$root/scripts/slurm_montecarlo.sh
mkdir slurm
cd slurm
# Submitted from a folder that is not the project root, without the
# submitter's environment: the script finds build/lieslam beside its own
# folder, or takes LIESLAM passed the documented way.
if [ "$binary" = "$root/build/lieslam" ]; then
  export_none=NONE
else
  export_none=NONE,LIESLAM=$binary
fi
sbatch() { command sbatch --quiet --export="$export_none" "$@"; }
sbatch --wait --array=0-1 "$script" mc "${sweep[@]}" ||
  fail "slurm: the 2-task array failed: $(cat slurm-*.out)"
"$binary" montecarlo-merge --out=mc mc.shard0 mc.shard1
expect_same ../reference mc "slurm: a 2-task array (--export=NONE) merged equals the unsharded run"
grep -q "^$script: job .* task 0: shard 0/2 .* with $binary\$" slurm-*_0.out ||
  fail "slurm: the log does not name the script and the binary beside it: $(head -1 slurm-*_0.out)"
pass "slurm: the log names the submitted script and the binary found beside it"

# A second submission of the finished run: each task says so.
rm -f slurm-*.out
sbatch --wait --array=0-1 "$script" mc "${sweep[@]}"
for t in 0 1; do
  grep -q "^montecarlo: nothing left to do: all 2 trials complete in mc.shard$t\$" slurm-*_$t.out ||
    fail "slurm: a finished shard's log: $(cat slurm-*_$t.out)"
done
pass "slurm: resubmitting a finished run logs 'nothing left to do' and keeps it"

# A stepped array is refused by every task, naming the script, before any
# shard starts.
rm -f slurm-*.out
if sbatch --wait --array=0-2:2 "$script" stepped "${sweep[@]}"; then
  fail "slurm: the stepped array --array=0-2:2 was accepted"
fi
for t in 0 2; do
  grep -q "^$script: the array must be 0-(N-1) with every index (got 0-2, step 2, 2 tasks)" \
    slurm-*_$t.out || fail "slurm: the stepped array's message: $(cat slurm-*_$t.out)"
done
! ls -d stepped.shard* > /dev/null 2>&1 || fail "slurm: the stepped array started a shard"
pass "slurm: --array=0-2:2 refused up front by every task, naming the script"

# One shard rerun alone, from scratch.
rm -rf mc.shard1 mc slurm-*.out
sbatch --wait --array=1 "$script" --shards=2 --fresh mc "${sweep[@]}"
grep -q "^montecarlo: starting 2 trials in mc.shard1\$" slurm-*_1.out ||
  fail "slurm: the rerun shard's log: $(cat slurm-*_1.out)"
"$binary" montecarlo-merge --out=mc mc.shard0 mc.shard1
expect_same ../reference mc "slurm: shard 1 rerun alone (--array=1 --shards=2 --fresh), merged equals the unsharded run"

# A task requeued while it runs resumes where it stopped, appending to its
# log. 1 level x 16 trials of 2 s: a few seconds per shard, long enough to
# requeue it in the middle.
cd "$work"
long=(--sweep=gyro --levels=0.05:0.05:0.05 --trials=16 --duration=2
  --num_landmarks=4 --seed=7)
"$binary" montecarlo "${long[@]}" --out=long_reference 2> /dev/null
cd slurm
job=$(command sbatch --parsable --export="$export_none" --array=0-1 "$script" long "${long[@]}")
job=${job%%;*}
[ -n "$job" ] || fail "slurm: sbatch --parsable printed no job id"
requeued=false
for _ in $(seq 600); do
  rows=0
  [ ! -f long.shard0/trials.csv ] || rows=$(wc -l < long.shard0/trials.csv)
  state=$(squeue -h -j "${job}_0" -o %T 2> /dev/null || true)
  # One trial (12 rows and the header) on disk and the task still running.
  if [ "$rows" -gt 13 ] && [ "$state" = RUNNING ]; then
    # It starts again once the credential of its first run has expired:
    # cred_expire (10 s in this cluster's slurm.conf, 120 s by default).
    # Sooner, slurmd refuses the revoked credential and the task fails.
    scontrol requeue "${job}_0"
    requeued=true
    break
  fi
  # Pending array tasks are listed as JOB_[0-1], so ask for the array.
  [ -n "$(squeue -h -j "$job" 2> /dev/null)" ] || break
  sleep 0.1
done
$requeued || fail "slurm: task 0 finished before it could be requeued ($rows rows)"
# Done when the array has left the queue and task 0 has started twice (for a
# moment after the requeue the task is listed nowhere while it is being
# completed).
log=slurm-"${job}"_0.out
starts=0
for _ in $(seq 1200); do
  starts=$(grep -c "^$script: job .* task 0: shard 0/2" "$log" 2> /dev/null || true)
  [ -n "$(squeue -h -j "$job" 2> /dev/null)" ] || [ "$starts" != 2 ] || break
  sleep 0.1
done
[ -z "$(squeue -h -j "$job")" ] || fail "slurm: the requeued array did not finish in 120 s"
[ "$starts" = 2 ] ||
  fail "slurm: the requeued task's log does not hold both starts: $(cat "$log")"
grep -q "^montecarlo: starting 8 trials in long.shard0\$" "$log" ||
  fail "slurm: the first start is missing from the requeued log (truncated?): $(cat "$log")"
grep -q "^montecarlo: resumed at trial [2-8] of 8 in long.shard0 " "$log" ||
  fail "slurm: the requeued task did not resume: $(cat "$log")"
"$binary" montecarlo-merge --out=long long.shard0 long.shard1
expect_same ../long_reference long "slurm: a task requeued mid-run resumes ($(grep -o 'resumed at trial [0-9]* of 8' "$log")), log appended, merged equals the unsharded run"
echo "check_sharding: all checks passed"
