#!/bin/bash
# corral compare as a Slurm job array: each task runs one shard of the
# seeds; `corral merge shards/* --out results` then writes what one
# unsharded run writes, byte for byte. Size it with the array range, the
# cpus and, through the environment, TRIALS and SHARDS (SHARDS must match
# the array's size); `sbatch --array=3,17 ...` re-runs just tasks 3 and 17.
#SBATCH --job-name=corral-compare
#SBATCH --array=0-99
#SBATCH --cpus-per-task=4
set -euo pipefail
TRIALS=${TRIALS:-10000}
SHARDS=${SHARDS:-100}
WORLD=${WORLD:-worlds/paper.toml}
OUT=${OUT:-shards}
corral compare "$WORLD" --trials "$TRIALS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" --out "${OUT}/${SLURM_ARRAY_TASK_ID}"
