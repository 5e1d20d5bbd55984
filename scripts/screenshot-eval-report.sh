#!/bin/sh
# Remakes docs/eval_report.png: an eval run on development-corpus meshes (scripts/eval_report_demo.py),
# its page (`edgebench report eval`), and a headless-Chromium screenshot of it.
# Usage: scripts/screenshot-eval-report.sh [CORPUS_DIR]   (after scripts/build.sh; needs chromium)
set -eu
cd "$(dirname "$0")/.."
corpus=${1:-.cache/corpus}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
PYTHONPATH=build/python /usr/bin/python3 scripts/eval_report_demo.py "$corpus" "$work"
build/bin/edgebench eval --pred "$work/pred" --ref "$work/ref" --out "$work/eval" --preset mav2 --partial > /dev/null
build/bin/edgebench report eval --eval "$work/eval" --out "$work/report" --previews 3 > /dev/null
chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars --window-size=1100,1500 \
  --screenshot="$PWD/docs/eval_report.png" "file://$work/report/index.html" > /dev/null 2>&1
echo "wrote docs/eval_report.png"
