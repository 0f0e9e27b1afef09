#!/bin/bash
#SBATCH --array=1-16 --cpus-per-task=8
# One batch as a Slurm job array, one shard per task (README, "Batches on a cluster"):
#   sbatch examples/slurm/batch_array.sbatch
#   hoverguard merge results/shard_* --out results/all      (once every task is done)
# A task that is killed or preempted resumes where it stopped when resubmitted (--resume).
# The variables below set the batch; sbatch passes the submitting shell's environment.
set -euo pipefail
MISSION=${MISSION:-worlds/missions/forest.yaml}
RUNS=${RUNS:-10000}
SEED=${SEED:-7}
OUT=${OUT:-results}
HOVERGUARD=${HOVERGUARD:-hoverguard}
"$HOVERGUARD" batch "$MISSION" --runs "$RUNS" --seed "$SEED" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out "$OUT/shard_$SLURM_ARRAY_TASK_ID" --resume
