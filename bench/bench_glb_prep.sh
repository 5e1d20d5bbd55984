#!/usr/bin/env bash
# What GLBs cost prep (issue 31), CPU time (user + sys, helpers included) of `prep --threads 2`,
# median and min/max of RUNS passes, the configurations alternating:
# 1. GLBs over max_input_faces: refused from the JSON's declared counts, against a full load
#    (the same files loaded, cleaned and quantized, then refused by max_faces). A folder of
#    1,000 GLBs: 900 hard links to a 99,458-triangle grid (assimp's GLB export) and 100
#    development-corpus OBJs converted to GLB.
# 2. Textured GLBs: the 100 converted corpus GLBs, and the same with a 1024^2 RGB PNG of noise
#    (3 MB, incompressible) embedded as every primitive's base-colour texture. prep never needs
#    a texture: the ratio is what carrying them costs.
# Usage: bench/bench_glb_prep.sh [RUNS]   (after scripts/build.sh and scripts/fetch-corpus.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
CLI=$PWD/build/bin/edgebench
CORPUS=.cache/corpus
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/small" "$WORK/textured" "$WORK/mixed"

find "$CORPUS" -iname '*.obj' -size -200k | sort | head -100 | while read -r f; do
  assimp export "$f" "$WORK/small/$(echo "$f" | md5sum | cut -c1-12).glb" -fglb2 >/dev/null 2>&1 || true
done
/usr/bin/python3 - "$WORK" <<'PY'
import json, os, random, struct, sys, zlib
work = sys.argv[1]
n = 224  # the grid: 2 * 223^2 = 99,458 triangles
with open(os.path.join(work, "grid.obj"), "w") as f:
    for y in range(n):
        for x in range(n):
            f.write(f"v {x / n} {y / n} {((x * 7 + y * 3) % 11) / 200}\n")
    for y in range(n - 1):
        for x in range(n - 1):
            a = y * n + x + 1
            f.write(f"f {a} {a + 1} {a + n}\nf {a + 1} {a + n + 1} {a + n}\n")
random.seed(1)
def png(w, h):
    raw = b"".join(b"\0" + random.randbytes(3 * w) for _ in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 1)) + chunk(b"IEND", b""))
image = png(1024, 1024)
for name in sorted(os.listdir(os.path.join(work, "small"))):
    data = open(os.path.join(work, "small", name), "rb").read()
    jlen = struct.unpack("<I", data[12:16])[0]
    gltf = json.loads(data[20:20 + jlen])
    bin_ = data[28 + jlen:] if len(data) > 20 + jlen else b""
    bin_ += b"\0" * (-len(bin_) % 4)
    gltf.setdefault("bufferViews", []).append({"buffer": 0, "byteOffset": len(bin_), "byteLength": len(image)})
    bin_ += image + b"\0" * (-len(image) % 4)
    gltf["buffers"][0]["byteLength"] = len(bin_)
    gltf["images"] = [{"bufferView": len(gltf["bufferViews"]) - 1, "mimeType": "image/png"}]
    gltf["textures"] = [{"source": 0}]
    gltf["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    for mesh in gltf["meshes"]:
        for p in mesh["primitives"]:
            p["material"] = 0
    j = json.dumps(gltf).encode()
    j += b" " * (-len(j) % 4)
    out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(j) + 8 + len(bin_)) + struct.pack("<II", len(j), 0x4E4F534A) + j
    out += struct.pack("<II", len(bin_), 0x004E4942) + bin_
    open(os.path.join(work, "textured", name), "wb").write(out)
PY
assimp export "$WORK/grid.obj" "$WORK/grid.glb" -fglb2 >/dev/null
for i in $(seq -w 1 900); do ln "$WORK/grid.glb" "$WORK/mixed/large$i.glb"; done
cp "$WORK"/small/*.glb "$WORK/mixed/"
echo '{"max_input_faces": 50000, "points": 1024}' > "$WORK/declared.json"
echo '{"max_input_faces": 5000000, "max_faces": 4000, "points": 1024}' > "$WORK/loaded.json"
echo '{}' > "$WORK/default.json"

cpu() {  # config input -> CPU seconds of the whole run
  rm -rf "$WORK/out"
  /usr/bin/time -f "%U %S" -o "$WORK/time" "$CLI" prep --quiet --threads 2 --input "$2" --out "$WORK/out" --config "$1" >/dev/null
  awk '{print $1 + $2}' "$WORK/time"
}
for i in $(seq "$RUNS"); do
  echo "declared $(cpu "$WORK/declared.json" "$WORK/mixed")"
  echo "loaded $(cpu "$WORK/loaded.json" "$WORK/mixed")"
  echo "small $(cpu "$WORK/declared.json" "$WORK/small")"
  echo "plain $(cpu "$WORK/default.json" "$WORK/small")"
  echo "textured $(cpu "$WORK/default.json" "$WORK/textured")"
done > "$WORK/runs"
stats() { awk -v k="$1" '$1 == k {print $2}' "$WORK/runs" | sort -n | awk '{a[NR]=$1} END {printf "%.2f %.2f %.2f", a[int((NR+1)/2)], a[1], a[NR]}'; }
read -r d dmin dmax <<<"$(stats declared)"
read -r l lmin lmax <<<"$(stats loaded)"
read -r s smin smax <<<"$(stats small)"
read -r p pmin pmax <<<"$(stats plain)"
read -r t tmin tmax <<<"$(stats textured)"
echo "1. $(ls "$WORK/mixed" | wc -l) GLBs, 900 of 99,458 triangles, $(ls "$WORK/small" | wc -l) small"
echo "   refused from the declared counts: median $d s CPU (min $dmin, max $dmax)"
echo "   loaded, then refused by max_faces: median $l s CPU (min $lmin, max $lmax)"
echo "   the small ones alone: median $s s CPU (min $smin, max $smax)"
/usr/bin/python3 -c "
d, l, s = $d, $l, $s
print(f'   per large GLB: {1000 * (d - s) / 900:.2f} ms refused, {1000 * (l - s) / 900:.2f} ms loaded: {(d - s) / (l - s):.3f} of a full load')"
echo "2. $(ls "$WORK/small" | wc -l) GLBs; textured $(du -sm "$WORK/textured" | cut -f1) MB, plain $(du -sm "$WORK/small" | cut -f1) MB"
echo "   without images: median $p s CPU (min $pmin, max $pmax)"
echo "   with a 3 MB PNG each: median $t s CPU (min $tmin, max $tmax)"
/usr/bin/python3 -c "print(f'   textured / plain: {$t / $p:.3f}')"
