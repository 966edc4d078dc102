#!/usr/bin/env bash
# docs/explore/slurm-explore.sh under a real Slurm (issue 28), on a one-node cluster on localhost
# (sim/slurm-cluster.sh). Called by .ci/run; under a minute on 2 cores.
#
#   sim/check_slurm.sh [SPACE.toml]      (default sim/slurm-space.toml, 512 designs)
#
# 1. The space as an array job of 4 shards and the merge as a job with --dependency=afterok;
#    the merged folder must equal a single run's (`xtask explore SPACE`) byte for byte.
# 2. The same again, with shard 2 cancelled (scancel) once its journal holds records and
#    requeued (scontrol requeue, then StartTime=now: a requeued job otherwise waits ~2 minutes;
#    the merge, whose dependency the cancel left unsatisfiable, submitted again after each
#    task); the requeued task
#    must resume from its journal, the resumed shard equal the first run's shard 2 byte for
#    byte, and the merge the single run's.
# Each wait is bounded (WAIT_S); the daemons are stopped on any exit.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
start=$(date +%s)
space="${1:-sim/slurm-space.toml}"
WAIT_S="${WAIT_S:-90}"
if [ -n "${XTASK:-}" ]; then
  xtask="$XTASK"
else
  cargo build --quiet --profile test -p xtask
  xtask="${CARGO_TARGET_DIR:-$root/target}/debug/xtask"
fi
export XTASK="$xtask"
mkdir -p "$root/target/tmp"
scratch="$(mktemp -d "$root/target/tmp/slurm-check.XXXXXX")"
# shellcheck source=sim/slurm-cluster.sh
source "$root/sim/slurm-cluster.sh"
finish() {
  local rc=$?
  cluster_stop
  if [ "$rc" = 0 ]; then rm -rf "$scratch"; else echo "slurm check: kept $scratch for inspection" >&2; fi
}
trap finish EXIT
cluster_start "$scratch/cluster"
echo "slurm: one-node cluster up ($(sinfo -h -o '%c CPUs') on localhost; $(sbatch --version))"

# The job's state while the controller remembers it (MinJobAge), empty once forgotten.
state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | paste -sd,; }
# Waits until no job of the list is pending or running.
wait_done() {
  local what="$1"; shift
  if ! wait_for "[ -z \"\$(squeue -h -j $(IFS=,; echo "$*"))\" ]" "$WAIT_S"; then
    echo "FAIL: $what not finished after $WAIT_S s:" >&2; squeue >&2; return 1
  fi
}
# Submits the array and the dependent merge into result folder $1; prints "ARRAY MERGE".
submit() {
  local result="$1" array merge
  mkdir -p "$result"
  # Two one-CPU tasks at a time; the script's own #SBATCH defaults (4 CPUs, logs in the working
  # directory) are overridden on the command line, as a user on a small cluster would.
  array=$(sbatch --parsable --array=1-4 --cpus-per-task=1 --output="$result/explore-%A_%a.log" \
    docs/explore/slurm-explore.sh "$space" "$result")
  merge=$(MERGE=1 sbatch --parsable --dependency="afterok:$array" --cpus-per-task=1 \
    --output="$result/merge-%j.log" docs/explore/slurm-explore.sh "$space" "$result")
  echo "$array $merge"
}
check_merge() {
  local result="$1" merge="$2"
  local s; s="$(state "$merge")"
  [ "$s" = COMPLETED ] || { echo "FAIL: merge job $merge is ${s:-gone}" >&2; cat "$result"/*.log >&2; return 1; }
  if ! diff -r "$scratch/single" "$result/merged" >/dev/null; then
    echo "FAIL: $result/merged differs from the single run" >&2; diff -r "$scratch/single" "$result/merged" | head >&2
    return 1
  fi
}

t0=$(date +%s)
RAYON_NUM_THREADS=1 "$xtask" explore "$space" --out "$scratch/single" 2>/dev/null
echo "slurm: single run $(( $(date +%s) - t0 )) s ($(ls "$scratch/single" | paste -sd' '))"

# 1. Array and dependent merge.
t0=$(date +%s)
read -r array merge < <(submit "$scratch/run1")
wait_done "array $array and merge $merge" "$array" "$merge"
check_merge "$scratch/run1" "$merge"
echo "slurm: array $array (4 shards) + merge $merge (afterok) in $(( $(date +%s) - t0 )) s: merged = single run, byte for byte ok"

# 2. Cancel shard 2 mid-run, requeue it.
t0=$(date +%s)
read -r array merge < <(submit "$scratch/run2")
journal="$scratch/run2/shard-2-of-4.partial/records.jsonl"
# Mid-run: the journal holds its header, the paper's design and a first batch (polled every
# 20 ms; the shard's 128 designs take a few hundred ms more), the shard is not done.
deadline=$(( $(date +%s) + WAIT_S ))
until [ "$( { wc -l < "$journal"; } 2>/dev/null || echo 0)" -ge 3 ]; do
  if [ -d "$scratch/run2/shard-2-of-4" ] || [ "$(date +%s)" -ge "$deadline" ]; then
    echo "FAIL: shard 2 never seen mid-run (state $(state "${array}_2"))" >&2; exit 1
  fi
  sleep 0.02
done
scancel "${array}_2"
wait_for "[ \"\$(state ${array}_2)\" = CANCELLED ]" 30 ||
  { echo "FAIL: ${array}_2 not cancelled: $(state "${array}_2")" >&2; exit 1; }
[ ! -d "$scratch/run2/shard-2-of-4" ] || { echo "FAIL: shard 2 finished before the cancel" >&2; exit 1; }
kept=$(( $(wc -l < "$journal") - 1 ))
scontrol requeue "${array}_2"
scontrol update jobid="${array}_2" StartTime=now
# The cancel left the merge's afterok on the array unsatisfiable (DependencyNeverSatisfied, and
# so it stays): cancel that merge and submit it again, after each task (the requeued one
# pending again).
scancel "$merge"
merge=$(MERGE=1 sbatch --parsable --dependency="afterok:${array}_1:${array}_2:${array}_3:${array}_4" \
  --cpus-per-task=1 --output="$scratch/run2/merge-%j.log" docs/explore/slurm-explore.sh "$space" "$scratch/run2")
wait_done "the requeued array $array and merge $merge" "$array" "$merge"
grep -q "resuming from" "$scratch/run2/explore-${array}_2.log" ||
  { echo "FAIL: the requeued shard 2 did not resume from its journal" >&2; exit 1; }
diff -r "$scratch/run1/shard-2-of-4" "$scratch/run2/shard-2-of-4" >/dev/null ||
  { echo "FAIL: the resumed shard 2 differs from the uninterrupted one" >&2; exit 1; }
check_merge "$scratch/run2" "$merge"
echo "slurm: shard ${array}_2 cancelled with $kept record(s) journalled, requeued, resumed in $(( $(date +%s) - t0 )) s: shard = uninterrupted shard, merged = single run, byte for byte ok"
echo "slurm check took $(( $(date +%s) - start )) s"
