#!/usr/bin/env bash
# Full prep (load -> write, no augmentation, default config) of the development corpus:
# meshes/s with 1 and 2 threads (median of RUNS runs), and peak RSS for 1x and 10x inputs.
# Loading runs in helper processes (the default); EXTRA="--no-isolation" measures in-process loading.
# Usage: bench/bench_prep.sh [RUNS]   (after scripts/build.sh and scripts/fetch-corpus.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
CLI=build/bin/edgebench
CORPUS=.cache/corpus
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

run() {  # threads input -> "seconds maxrss_kb"
  rm -rf "$WORK/out"
  /usr/bin/time -f "%e %M" -o "$WORK/time" "$CLI" prep --quiet --input "$2" --out "$WORK/out" --threads "$1" ${EXTRA:-} >/dev/null
  cat "$WORK/time"
}
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

run 1 "$CORPUS" >/dev/null
n=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['inputs'])" "$WORK/out/index.json")
# 1- and 2-thread runs alternate, so a slow phase of a shared machine hits both alike.
for i in $(seq "$RUNS"); do
  for t in 1 2; do echo "$t $(run "$t" "$CORPUS" | cut -d' ' -f1)"; done
done > "$WORK/runs"
for t in 1 2; do
  s=$(awk -v t="$t" '$1 == t {print $2}' "$WORK/runs" | median)
  echo "threads $t: median $s s for $n inputs = $(/usr/bin/python3 -c "print(round($n/$s))") meshes/s"
  eval "median_$t=$s"
done
echo "2 threads / 1 thread: $(/usr/bin/python3 -c "print(round($median_1/$median_2, 2))") x"
# 10x input: a manifest naming every corpus mesh ten times under different uids.
find "$(cd "$CORPUS" && pwd)" -type f \( -iname '*.obj' -o -iname '*.ac' -o -iname '*.3ds' -o -iname '*.b3d' -o -iname '*.ase' \) | sort > "$WORK/x1.txt"
for k in $(seq 10); do awk -v k="$k" '{print $0 "\tcopy" k "/" $0}' "$WORK/x1.txt"; done > "$WORK/x10.txt"
echo "peak RSS, 2 threads: 1x input $(run 2 "$WORK/x1.txt" | cut -d' ' -f2) KB ($(wc -l < "$WORK/x1.txt") inputs), 10x input $(run 2 "$WORK/x10.txt" | cut -d' ' -f2) KB ($(wc -l < "$WORK/x10.txt") inputs)"
