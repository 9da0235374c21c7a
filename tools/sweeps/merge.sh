#!/usr/bin/env bash
# Joins the shards of tools/sweeps/shard.sh into $OUT/merged (same SPEC, OUT, BIN).
# The merged table is byte-identical to an unsharded `sweep --spec $SPEC`.
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${OUT:-target/sweep-shards}
BIN=${BIN:-target/release/xtask}
exec "$BIN" sweep merge --out "$OUT/merged" "$OUT"/shard-*
