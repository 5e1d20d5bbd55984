#!/usr/bin/env bash
# Fetches the development corpus (../shared/CORPUS.md): twelve Debian data packages of
# artist-made game and simulator meshes, unpacked (not installed) into DIR
# (default .cache/corpus). Reused when already complete. Prints the corpus folder.
# `--second [DIR]`: the second corpus instead (default .cache/corpus2), six other packages that
# no code or threshold was tuned on: assimp's test models (~20 formats, many deliberately odd),
# Cube 2's IQM/MD5 characters, OpenSCAD's STL/AMF test data, two Minetest mods by other
# authors, and a pool game's models (docs/CORPUS2.md).
# `--third [DIR]`: a third one (default .cache/corpus3): TORCS's AC3D cars and tracks,
# OpenArena's MD3/ASE models and Trigger Rally's OBJ vehicles; the zip archives the last two
# ship (.pk3, data.zip) are unpacked beside them (docs/CORPUS2.md).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--second" ]; then
  shift
  DIR="${1:-.cache/corpus2}"
  PACKAGES=(assimp-testmodels cube2-data openscad-testing-data minetest-mod-3d-armor minetest-mod-mesecons
            foobillardplus-data)
elif [ "${1:-}" = "--third" ]; then
  shift
  DIR="${1:-.cache/corpus3}"
  PACKAGES=(torcs-data openarena-data trigger-rally-data)
else
  DIR="${1:-.cache/corpus}"
  PACKAGES=(opencity-data minetest-mod-homedecor minetest-mod-pipeworks minetest-data gl-117-data
            s3d-data stormbaancoureur-data crrcsim-data neverball-common bouncy brutalchess scorched3d-data)
fi

mkdir -p "$DIR/debs"
DIR="$(cd "$DIR" && pwd)"
for p in "${PACKAGES[@]}"; do
  [ -f "$DIR/$p/.complete" ] && continue
  ls "$DIR/debs/${p}"_*.deb >/dev/null 2>&1 || {
    (cd "$DIR/debs" && apt-get download "$p" >/dev/null 2>&1) || {
      # A fresh machine may have no package lists yet.
      SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
      $SUDO apt-get update -qq
      (cd "$DIR/debs" && apt-get download "$p" 2>&1 | grep -v -i "unsandboxed" >&2 || true)
    }
  }
  deb=$(ls "$DIR/debs/${p}"_*.deb | head -n 1)
  rm -rf "$DIR/$p"
  dpkg-deb -x "$deb" "$DIR/$p"
  find "$DIR/$p" -type f \( -name '*.pk3' -o -name '*.zip' \) -print0 |
    while IFS= read -r -d '' z; do unzip -q -o "$z" -d "$z.unpacked" && rm "$z"; done
  touch "$DIR/$p/.complete"
done
echo "$DIR"
