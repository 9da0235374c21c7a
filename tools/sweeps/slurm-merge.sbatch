#!/usr/bin/env bash
# SLURM: the merge after the array (sbatch --dependency=afterok:<jobid> …).
#SBATCH --job-name=biped-sweep-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=target/sweep-merge-%j.log
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
exec tools/sweeps/merge.sh
