#!/usr/bin/env bash
# GNU parallel: N shards on this machine (or on several with --sshloginfile), then the merge.
#   N=4 tools/sweeps/parallel.sh
# Each job gets its share of the cores (RAYON_NUM_THREADS); --resume makes a re-run of
# this script continue the shards that were stopped.
set -euo pipefail
cd "$(dirname "$0")/../.."
N=${N:-4}
export RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-$(( ($(nproc) + N - 1) / N ))}
parallel --halt now,fail=1 -j "$N" tools/sweeps/shard.sh {} "$N" ::: $(seq 0 $((N - 1)))
tools/sweeps/merge.sh
