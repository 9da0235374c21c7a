#!/usr/bin/env bash
# Measures the sweep's cost model (docs/performance.md, "Sweeps"): Sobol sweeps of 100, 400 and
# 1600 variants (thigh, shank, trunk mass, toe position; workspace 30 000 samples + sizing) on 1
# and 2 threads, wall time and peak RSS of the whole command, and the merge of 4 shards of the
# largest. Run on an otherwise idle machine: tools/sweeps/scale.sh [BIN]
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-target/release/xtask}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| variants | threads | wall s (whole command) | variants/s | peak RSS MB |"
echo "|---|---|---|---|---|"
for n in 100 400 1600; do
  cat > "$tmp/s$n.json" <<SPEC
{"name": "scale$n", "design": {"method": "sobol", "count": $n, "seed": 1},
 "parameters": [
   {"name": "thigh_length_m", "min": 0.26, "max": 0.39},
   {"name": "shank_length_m", "min": 0.24, "max": 0.36},
   {"name": "/segments/trunk/mass_kg", "min": 30, "max": 44},
   {"name": "/contact/toe_m/0", "min": 0.07, "max": 0.12}],
 "analyses": {"workspace": {"samples": 30000, "seed": 1, "voxel_m": 0.02}, "sizing": {}}}
SPEC
  for t in 1 2; do
    out="$tmp/o$n-$t"
    /usr/bin/time -f "%e %M" -o "$tmp/time" env RAYON_NUM_THREADS=$t "$BIN" sweep --spec "$tmp/s$n.json" --out "$out" > /dev/null
    read -r wall rss < "$tmp/time"
    echo "| $n | $t | $wall | $(awk -v n=$n -v w=$wall 'BEGIN{printf "%.0f", n/w}') | $(awk -v r=$rss 'BEGIN{printf "%.1f", r/1024}') |"
  done
done
for i in 0 1 2 3; do
  RAYON_NUM_THREADS=1 "$BIN" sweep --spec "$tmp/s1600.json" --out "$tmp/sh$i" --shard "$i/4" > /dev/null &
done
wait
/usr/bin/time -f "%e %M" -o "$tmp/time" "$BIN" sweep merge --out "$tmp/merged" "$tmp"/sh0 "$tmp"/sh1 "$tmp"/sh2 "$tmp"/sh3 > /dev/null
read -r wall rss < "$tmp/time"
cmp -s "$tmp/merged/results.csv" "$tmp/o1600-1/results.csv" && same=identical || same=DIFFERENT
echo
echo "merge of 4 shards of 1600 variants: $wall s, $(awk -v r=$rss 'BEGIN{printf "%.1f", r/1024}') MB; results.csv $same to the unsharded run"
