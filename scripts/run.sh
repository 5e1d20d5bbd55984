#!/usr/bin/env bash
# The main job on the built-in default input: fetch the development corpus (../shared/CORPUS.md)
# into .cache/corpus, then print the tokenizer statistics table (paper Table 1 measures) for it.
# Writes out/stats.json. Usage: scripts/run.sh [extra `edgebench stats` options]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
CORPUS=$(scripts/fetch-corpus.sh)
mkdir -p out
build/bin/edgebench stats --tokenizer amt,edgerunner,meto,naive --input "$CORPUS" --json out/stats.json "$@"
echo "wrote out/stats.json"
