#!/usr/bin/env bash
# What a GLB that exceeds max_input_faces costs prep: refused from its JSON's declared counts
# (today) against a full load (the same files, loaded, cleaned and quantized, then refused by
# max_faces). A folder of 1,000 GLBs: 900 copies of a 100k-triangle grid (assimp's GLB export)
# and 100 development-corpus meshes converted to GLB. CPU time (user + sys, helpers included)
# of `prep --threads 2`, median and min/max of RUNS passes, the two configurations alternating.
# Usage: bench/bench_glb_reject.sh [RUNS]   (after scripts/build.sh and scripts/fetch-corpus.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
CLI=$PWD/build/bin/edgebench
CORPUS=.cache/corpus
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

mkdir -p "$WORK/in" "$WORK/small"
/usr/bin/python3 - "$WORK/grid.obj" <<'PY'
import sys
n = 224  # 2 * 223^2 = 99,458 triangles
with open(sys.argv[1], "w") as f:
    for y in range(n):
        for x in range(n):
            f.write(f"v {x / n} {y / n} {((x * 7 + y * 3) % 11) / 200}\n")
    for y in range(n - 1):
        for x in range(n - 1):
            a = y * n + x + 1
            f.write(f"f {a} {a + 1} {a + n}\nf {a + 1} {a + n + 1} {a + n}\n")
PY
assimp export "$WORK/grid.obj" "$WORK/grid.glb" -fglb2 >/dev/null
for i in $(seq -w 1 900); do ln "$WORK/grid.glb" "$WORK/in/large$i.glb"; done
find "$CORPUS" -iname '*.obj' -size -200k | sort | head -100 | while read -r f; do
  assimp export "$f" "$WORK/small/$(echo "$f" | md5sum | cut -c1-12).glb" -fglb2 >/dev/null 2>&1 || true
done
cp "$WORK"/small/*.glb "$WORK/in/"
echo '{"max_input_faces": 50000, "points": 1024}' > "$WORK/declared.json"
echo '{"max_input_faces": 5000000, "max_faces": 4000, "points": 1024}' > "$WORK/loaded.json"

cpu() {  # config input -> CPU seconds of the whole run
  rm -rf "$WORK/out"
  /usr/bin/time -f "%U %S" -o "$WORK/time" "$CLI" prep --quiet --threads 2 --input "$2" --out "$WORK/out" --config "$1" >/dev/null
  awk '{print $1 + $2}' "$WORK/time"
}
for i in $(seq "$RUNS"); do
  echo "declared $(cpu "$WORK/declared.json" "$WORK/in")"
  echo "loaded $(cpu "$WORK/loaded.json" "$WORK/in")"
  echo "small $(cpu "$WORK/declared.json" "$WORK/small")"
done > "$WORK/runs"
stats() { awk -v k="$1" '$1 == k {print $2}' "$WORK/runs" | sort -n | awk '{a[NR]=$1} END {printf "%.2f %.2f %.2f", a[int((NR+1)/2)], a[1], a[NR]}'; }
read -r d dmin dmax <<<"$(stats declared)"
read -r l lmin lmax <<<"$(stats loaded)"
read -r s smin smax <<<"$(stats small)"
echo "inputs: $(ls "$WORK/in" | wc -l) GLBs, 900 of 99,458 triangles, $(ls "$WORK/small" | wc -l) small"
echo "refused from the declared counts: median $d s CPU (min $dmin, max $dmax)"
echo "loaded, then refused by max_faces: median $l s CPU (min $lmin, max $lmax)"
echo "the small ones alone: median $s s CPU (min $smin, max $smax)"
/usr/bin/python3 -c "
d, l, s = $d, $l, $s
print(f'per large GLB: {1000 * (d - s) / 900:.2f} ms refused, {1000 * (l - s) / 900:.2f} ms loaded: {(d - s) / (l - s):.3f} of a full load')"
