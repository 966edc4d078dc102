#!/usr/bin/env bash
# Run a design exploration as a Slurm array job, one shard per task, then merge.
#
#   sbatch --array=1-16 docs/explore/slurm-explore.sh docs/designs/lenarcic-space.toml /scratch/$USER/lenarcic
#   # when every task has finished (or chain it: sbatch --dependency=afterok:JOBID ...):
#   MERGE=1 sbatch docs/explore/slurm-explore.sh docs/designs/lenarcic-space.toml /scratch/$USER/lenarcic
#
# Each task writes RESULT/shard-I-of-N (atomically: RESULT/shard-I-of-N.partial is renamed when
# complete). A task killed by the scheduler (time limit, preemption) resumes from the designs
# already in its journal when it is started again: `scontrol requeue JOBID_I` (and
# `scontrol update jobid=JOBID_I StartTime=now`, or it waits out the requeue delay), or rerun
# sbatch with --array=I. A merge chained with afterok on the array never starts once a task has
# failed or was cancelled: submit it again after the requeued task (afterok:JOBID_1:...:JOBID_N).
# The merge writes RESULT/merged, byte for byte what a single run writes. sim/check_slurm.sh runs
# all of this on a one-node cluster on localhost.
#
#SBATCH --job-name=explore
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=explore-%A_%a.log
#SBATCH --requeue
set -euo pipefail

space=${1:?usage: slurm-explore.sh SPACE.toml RESULT_DIR}
result=${2:?usage: slurm-explore.sh SPACE.toml RESULT_DIR}
# The tool, built once beforehand on a shared file system: cargo build --release -p xtask
xtask=${XTASK:-target/release/xtask}
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

if [[ ${MERGE:-0} == 1 ]]; then
    shopt -s nullglob
    shards=()
    for d in "$result"/shard-*-of-*; do
        [[ $d == *.partial || $d == *.old ]] || shards+=("$d")
    done
    [[ ${#shards[@]} -gt 0 ]] || { echo "no shard folders in $result" >&2; exit 1; }
    exec "$xtask" explore --merge "${shards[@]}" --out "$result/merged"
fi

n=${SLURM_ARRAY_TASK_COUNT:?run as an array job: sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=1-N}
# Slurm numbers tasks from the --array range; shards are 1..N.
min=${SLURM_ARRAY_TASK_MIN:-1}
shard=$((i - min + 1))
exec "$xtask" explore "$space" --shard "$shard/$n" --out "$result/shard-$shard-of-$n"
