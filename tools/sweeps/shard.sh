#!/usr/bin/env bash
# One shard of a biped sweep: tools/sweeps/shard.sh INDEX COUNT
# (0 <= INDEX < COUNT). Every engine below calls this with its own index variable.
#   SPEC  the sweep spec            (default fixtures/sweeps/legs.json)
#   OUT   the directory of shards   (default target/sweep-shards); shard I writes $OUT/shard-I
#   BIN   the biped command         (default target/release/xtask; build: cargo build --release -p xtask)
# --resume makes a re-queued or pre-empted shard continue where it stopped.
set -euo pipefail
cd "$(dirname "$0")/../.."
index=${1:?usage: shard.sh INDEX COUNT}
count=${2:?usage: shard.sh INDEX COUNT}
SPEC=${SPEC:-fixtures/sweeps/legs.json}
OUT=${OUT:-target/sweep-shards}
BIN=${BIN:-target/release/xtask}
exec "$BIN" sweep --spec "$SPEC" --out "$OUT/shard-$index" --shard "$index/$count" --resume
