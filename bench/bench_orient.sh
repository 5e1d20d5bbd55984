#!/usr/bin/env bash
# prep's cost of orient = "outward" against orient = "keep" (docs/BENCHMARKS.md), whole prep at
# 2 threads, CPU time (user + system) of each run by /usr/bin/time; the two configs alternate
# (outward, keep, outward, keep, ...) so a slow phase of a shared machine hits both alike, and
# the ratio is taken pair by pair. Both configs measure the outside visibility prep reports;
# outward also acts on it.
# Usage: bench/bench_orient.sh [CORPUS_DIR] [PAIRS]   (default .cache/corpus, 7 pairs)
set -euo pipefail
cd "$(dirname "$0")/.."
CORPUS=${1:-.cache/corpus}
PAIRS=${2:-7}
CLI=build/bin/edgebench
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
echo 'orient = "outward"' > "$WORK/outward.toml"
echo 'orient = "keep"' > "$WORK/keep.toml"
run() {  # config -> CPU seconds
  rm -rf "$WORK/out"
  /usr/bin/time -f "%U %S" -o "$WORK/time" "$CLI" prep --quiet --threads 2 --input "$CORPUS" --out "$WORK/out" \
    --config "$WORK/$1.toml" >/dev/null
  awk '{print $1 + $2}' "$WORK/time"
}
run keep >/dev/null  # warm the page cache and the helper binaries
for i in $(seq "$PAIRS"); do echo "$(run outward) $(run keep)"; done > "$WORK/pairs"
/usr/bin/python3 - "$WORK/pairs" "$CORPUS" <<'PY'
import statistics, sys
pairs = [tuple(map(float, l.split())) for l in open(sys.argv[1])]
def line(name, xs): return f"{name}: median {statistics.median(xs):.3f} (min {min(xs):.3f}, max {max(xs):.3f})"
print(f"{sys.argv[2]}, {len(pairs)} pairs, prep CPU seconds at 2 threads")
print(line("outward CPU s", [a for a, _ in pairs]))
print(line("keep CPU s", [b for _, b in pairs]))
print(line("outward / keep", [a / b for a, b in pairs]))
PY
