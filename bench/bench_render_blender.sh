#!/usr/bin/env bash
# Side by side: edgebench render and Blender (Debian's `blender`) on the same cameras, 512 x 512.
#
# bench/bench_render_blender.sh [MESH]
#   flat shading (the default) on one mesh, 40 views, colour + depth + normal (+ albedo); wall
#   seconds and ratios (whole processes: start-up, loading and writing included on both sides):
#   edgebench 4 spp (default)  vs Blender Workbench at its default 16 AA samples
#   edgebench 16 spp           vs Cycles at 16 samples (no denoising), factory light paths and
#                                 direct light only
#   (default mesh: the corpus's brutalchess pawn, 3,024 faces)
#
# bench/bench_render_blender.sh --studio [--spp N] [MESH...]
#   `--shading studio` against the same scene in Cycles (bench/blender_views.py STUDIO) at equal
#   samples (default 16) on each mesh, 40 views: per mesh three paired runs (edgebench, then
#   Blender), the speed ratio Blender / edgebench of each pair and their median, and the PSNR of
#   the views on the pixels both cover fully (bench/render_psnr.py, on the first pair's images).
#   Default meshes: five of the three corpora, two of them textured (docs/RENDER.md).
#
# Skips (exit 0) without blender or without a mesh. BLENDER=path picks another binary. Needs
# python3-opencv for the PSNR.
set -euo pipefail
cd "$(dirname "$0")/.."
BLENDER=${BLENDER:-blender}
EB=build/bin/edgebench
command -v "$BLENDER" >/dev/null || { echo "bench_render_blender: no blender (apt-get install blender); skipped"; exit 0; }
[ -x "$EB" ] || { echo "bench_render_blender: build first (scripts/build.sh)"; exit 1; }
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT

seconds() {  # wall seconds of a command, its output kept in $T/log
  local start end; start=$(date +%s.%N)
  "$@" > "$T/log" 2>&1 || { cat "$T/log"; echo "failed: $*"; exit 1; }
  end=$(date +%s.%N); awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }'
}
median3() { printf '%s\n' "$@" | sort -n | sed -n 2p; }

if [ "${1:-}" = "--studio" ]; then
  shift
  SPP=16
  if [ "${1:-}" = "--spp" ]; then SPP=$2; shift 2; fi
  MESHES=("$@")
  [ ${#MESHES[@]} -gt 0 ] || MESHES=(
    .cache/corpus/brutalchess/usr/share/games/brutalchess/models/pawn.obj
    .cache/corpus/neverball-common/usr/share/games/neverball/ball/rift/rift.obj
    .cache/corpus2/assimp-testmodels/usr/share/assimp/models/OBJ/regr01.obj
    .cache/corpus3/trigger-rally-data/usr/share/games/trigger-rally/data.zip.unpacked/vehicles/fox_wrc/fox_wrc.obj
    .cache/corpus3/trigger-rally-data/usr/share/games/trigger-rally/data.zip.unpacked/vehicles/cordo_wrc/cordo_wrc.obj)
  /usr/bin/python3 -c "import cv2, numpy" 2>/dev/null || { echo "bench_render_blender: no python3-opencv; skipped"; exit 0; }
  echo "studio shading vs Cycles, 40 views 512 x 512, $SPP samples per pixel on both sides, $(nproc) cores"
  printf '%-22s %9s %9s %7s  %s\n' mesh edgebench blender ratio "PSNR (pooled, median view, worst view)"
  for MESH in "${MESHES[@]}"; do
    [ -f "$MESH" ] || { echo "bench_render_blender: no $MESH (scripts/fetch-corpus.sh); skipped"; continue; }
    eb=(); bl=(); ratios=()
    for i in 1 2 3; do
      rm -rf "$T/eb" "$T/bl"
      e=$(seconds "$EB" render --quiet --shading studio --spp "$SPP" --input "$MESH" --out "$T/eb")
      CAMS=$(dirname "$(ls "$T"/eb/*/00000.json | head -1)")
      b=$(seconds "$BLENDER" -b --factory-startup -noaudio -P bench/blender_views.py -- "$MESH" "$CAMS" "$T/bl" STUDIO "$SPP")
      [ "$(ls "$T/bl"/*.exr | wc -l)" -eq 40 ] || { echo "blender did not write 40 views of $MESH"; exit 1; }
      eb+=("$e"); bl+=("$b"); ratios+=("$(awk -v a="$b" -v b="$e" 'BEGIN { printf "%.1f", a / b }')")
      if [ "$i" = 1 ]; then
        psnr=$(/usr/bin/python3 bench/render_psnr.py "$CAMS" "$T/bl" | tail -1 | sed 's/.*PSNR pooled //')
      fi
    done
    printf '%-22s %8ss %8ss %6sx  %s  (ratios %s)\n' "$(basename "$MESH")" "$(median3 "${eb[@]}")" "$(median3 "${bl[@]}")" \
      "$(median3 "${ratios[@]}")" "$psnr" "${ratios[*]}"
  done
  exit 0
fi

MESH=${1:-.cache/corpus/brutalchess/usr/share/games/brutalchess/models/pawn.obj}
[ -f "$MESH" ] || { echo "bench_render_blender: no $MESH (scripts/fetch-corpus.sh); skipped"; exit 0; }

eb4=(); eb16=()
for i in 1 2 3; do
  rm -rf "$T/eb4" "$T/eb16"
  eb4+=("$(seconds "$EB" render --quiet --input "$MESH" --out "$T/eb4")")
  eb16+=("$(seconds "$EB" render --quiet --spp 16 --input "$MESH" --out "$T/eb16")")
done
CAMS=$(dirname "$(ls "$T"/eb4/*/00000.json | head -1)")
wb=$(seconds "$BLENDER" -b --factory-startup -noaudio -P bench/blender_views.py -- "$MESH" "$CAMS" "$T/wb" WORKBENCH 16)
cy=$(seconds "$BLENDER" -b --factory-startup -noaudio -P bench/blender_views.py -- "$MESH" "$CAMS" "$T/cy" CYCLES 16)
cd1=$(seconds "$BLENDER" -b --factory-startup -noaudio -P bench/blender_views.py -- "$MESH" "$CAMS" "$T/cd" CYCLES_DIRECT 16)
for d in wb cy cd; do [ "$(ls "$T/$d"/*.exr | wc -l)" -eq 40 ] || { echo "blender did not write 40 views ($d)"; exit 1; }; done
e4=$(median3 "${eb4[@]}"); e16=$(median3 "${eb16[@]}")
echo "mesh: $MESH, 40 views 512 x 512, $(nproc) cores"
printf '%-34s %8.2f s  (runs: %s)\n' "edgebench 4 spp (median of 3)" "$e4" "${eb4[*]}"
printf '%-34s %8.2f s  (runs: %s)\n' "edgebench 16 spp (median of 3)" "$e16" "${eb16[*]}"
printf '%-34s %8.2f s  = %5.1f x edgebench 4 spp\n' "Blender Workbench, 16 AA" "$wb" "$(awk -v a="$wb" -v b="$e4" 'BEGIN { print a / b }')"
printf '%-34s %8.2f s  = %5.1f x edgebench 16 spp\n' "Blender Cycles, 16 spp" "$cy" "$(awk -v a="$cy" -v b="$e16" 'BEGIN { print a / b }')"
printf '%-34s %8.2f s  = %5.1f x edgebench 16 spp\n' "Blender Cycles, 16 spp, direct only" "$cd1" "$(awk -v a="$cd1" -v b="$e16" 'BEGIN { print a / b }')"
