#!/usr/bin/env bash
# The main job on the built-in default input, the development corpus (../shared/CORPUS.md):
#   1. fetch it into .cache/corpus;
#   2. prepare training shards from it into out/prep (edgebench prep, default config);
#   3. print the tokenizer statistics table (paper Table 1 measures) into out/stats.json;
#   4. render the 40 conditioning views of the first 8 meshes of a manifest (out/render, with a
#      contact sheet of previews in out/render/sheet.png).
# Usage: scripts/run.sh [extra `edgebench prep` options]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
CORPUS=$(scripts/fetch-corpus.sh)
mkdir -p out
rm -rf out/prep
build/bin/edgebench prep --input "$CORPUS" --out out/prep "$@"
build/bin/edgebench stats --tokenizer amt,edgerunner,meto,naive,edgerunner-opt,bpt,deepmesh,edgerunner-compact --input "$CORPUS" --json out/stats.json
find "$(cd "$CORPUS" && pwd)" -iname '*.obj' | sort | head -8 > out/render-inputs.txt  # absolute: manifest paths are relative to the manifest
rm -rf out/render
build/bin/edgebench render --input out/render-inputs.txt --out out/render --contact-sheet out/render/sheet.png
echo "wrote out/prep (shards, index.json, failures.jsonl, status.jsonl), out/stats.json and out/render (views, sheet.png)"
