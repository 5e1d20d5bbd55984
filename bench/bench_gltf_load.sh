#!/usr/bin/env bash
# Loading speed of GLB as the web ships it (issue 15): every 4th OBJ/AC/3DS file of the
# development corpus exported to GLB with `assimp export` (plain), and the same files re-packed
# by gltfpack (KHR_mesh_quantization) and gltfpack -c (EXT_meshopt_compression); each set loaded
# in this process by build/bin/bench_loader. With BASELINE=/path/to/an/older/bench_loader the
# plain set is also timed with it, in alternating runs, and the ratio printed (median of pairs).
# Usage: bench/bench_gltf_load.sh [PAIRS]   (default 6)
set -euo pipefail
cd "$(dirname "$0")/.."
PAIRS=${1:-6}
CORPUS=$(scripts/fetch-corpus.sh)
WORK=.cache/bench-gltf
mkdir -p "$WORK/plain" "$WORK/quantized" "$WORK/meshopt"
if [ -z "$(ls "$WORK/plain")" ]; then
  i=0
  for f in $(find "$CORPUS" \( -name '*.obj' -o -name '*.ac' -o -name '*.3ds' \) | sort | awk 'NR % 4 == 0' | head -150); do
    i=$((i + 1))
    assimp export "$f" "$WORK/plain/$i.glb" -fglb2 >/dev/null 2>&1 || continue
    gltfpack -i "$WORK/plain/$i.glb" -o "$WORK/quantized/$i.glb" >/dev/null 2>&1 || true
    gltfpack -c -i "$WORK/plain/$i.glb" -o "$WORK/meshopt/$i.glb" >/dev/null 2>&1 || true
  done
fi
ms() { EDGEBENCH_CORPUS="$2" "$1" --benchmark_filter=InProcess --benchmark_min_time=2 2>&1 | awk '/BM_/ {print $2}'; }
for set in plain quantized meshopt; do
  echo "$set: $(ls "$WORK/$set" | wc -l) files, $(ms build/bin/bench_loader "$WORK/$set") ms per pass"
done
if [ -n "${BASELINE:-}" ]; then
  for _ in $(seq "$PAIRS"); do
    b=$(ms "$BASELINE" "$WORK/plain"); a=$(ms build/bin/bench_loader "$WORK/plain"); echo "$a $b"
    a=$(ms build/bin/bench_loader "$WORK/plain"); b=$(ms "$BASELINE" "$WORK/plain"); echo "$a $b"
  done | /usr/bin/python3 -c "
import statistics, sys
pairs = [tuple(map(float, l.split())) for l in sys.stdin if l.strip()]
r = sorted(a / b for a, b in pairs)
print(f'plain GLB, this build / baseline: median {statistics.median(r):.3f} ({r[0]:.3f}-{r[-1]:.3f}) over {len(r)} pairs')"
fi
