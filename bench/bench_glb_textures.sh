#!/usr/bin/env bash
# prep's time per textured GLB against the same GLB with its images removed: 100
# development-corpus OBJs converted to GLB by `assimp export`, each also with a 1024^2 RGB PNG
# of noise (3 MB, incompressible) embedded in its BIN chunk as the base-colour texture of every
# primitive. CPU time (user + sys, helpers included) of `prep --threads 2`, median and min/max
# of RUNS passes, the two folders alternating. prep never needs a texture: the ratio says what
# carrying them costs (reading the bytes; nothing is decoded).
# Usage: bench/bench_glb_textures.sh [RUNS]   (after scripts/build.sh and scripts/fetch-corpus.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-5}
CLI=$PWD/build/bin/edgebench
CORPUS=.cache/corpus
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/plain" "$WORK/textured"
find "$CORPUS" -iname '*.obj' -size -200k | sort | head -100 | while read -r f; do
  assimp export "$f" "$WORK/plain/$(echo "$f" | md5sum | cut -c1-12).glb" -fglb2 >/dev/null 2>&1 || true
done
/usr/bin/python3 - "$WORK/plain" "$WORK/textured" <<'PY'
import json, os, random, struct, sys, zlib
random.seed(1)
def png(w, h):
    raw = b"".join(b"\0" + random.randbytes(3 * w) for _ in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw, 1)) + chunk(b"IEND", b"")
image = png(1024, 1024)
for name in sorted(os.listdir(sys.argv[1])):
    data = open(os.path.join(sys.argv[1], name), "rb").read()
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
    open(os.path.join(sys.argv[2], name), "wb").write(out)
PY
cpu() {
  rm -rf "$WORK/out"
  /usr/bin/time -f "%U %S" -o "$WORK/time" "$CLI" prep --quiet --threads 2 --input "$1" --out "$WORK/out" >/dev/null
  awk '{print $1 + $2}' "$WORK/time"
}
for i in $(seq "$RUNS"); do
  echo "plain $(cpu "$WORK/plain")"
  echo "textured $(cpu "$WORK/textured")"
done > "$WORK/runs"
stats() { awk -v k="$1" '$1 == k {print $2}' "$WORK/runs" | sort -n | awk '{a[NR]=$1} END {printf "%.2f %.2f %.2f", a[int((NR+1)/2)], a[1], a[NR]}'; }
read -r p pmin pmax <<<"$(stats plain)"
read -r t tmin tmax <<<"$(stats textured)"
echo "inputs: $(ls "$WORK/plain" | wc -l) GLBs; textured ones $(du -sm "$WORK/textured" | cut -f1) MB, plain $(du -sm "$WORK/plain" | cut -f1) MB"
echo "without images: median $p s CPU (min $pmin, max $pmax)"
echo "with a 3 MB PNG each: median $t s CPU (min $tmin, max $tmax)"
/usr/bin/python3 -c "print(f'textured / plain: {$t / $p:.3f}')"
