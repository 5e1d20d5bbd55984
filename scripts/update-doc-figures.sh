#!/usr/bin/env bash
# Rebuilds, then rewrites the figures README.md and docs/PREP.md take from the main job's run on
# the development corpus (scripts/update-doc-figures.py; `--check` compares without writing).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
CORPUS=$(scripts/fetch-corpus.sh)
exec /usr/bin/python3 scripts/update-doc-figures.py --cli build/bin/edgebench --corpus "$CORPUS" "$@"
