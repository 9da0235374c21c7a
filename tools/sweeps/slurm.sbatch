#!/usr/bin/env bash
# SLURM job array: four shards of the sweep, one array task each.
#   sbatch tools/sweeps/slurm.sbatch                 (from the repository root)
#   sbatch --dependency=afterok:<jobid> tools/sweeps/slurm-merge.sbatch
# Change --array=0-(N-1) for N shards; SLURM_ARRAY_TASK_COUNT follows.
#SBATCH --job-name=biped-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=target/sweep-%A_%a.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}
exec tools/sweeps/shard.sh "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT"
