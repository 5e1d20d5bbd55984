#!/usr/bin/env bash
# A 1,000-pair eval of the development corpus (docs/BENCHMARKS.md): predictions are the token
# sequences of `prep --augment 1` samples, references the corpus files they came from.
# Usage: bench/bench_eval.sh [PRESET]   (after scripts/build.sh and scripts/fetch-corpus.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
PRESET=${1:-mav2}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
build/bin/edgebench prep --quiet --input .cache/corpus --out "$WORK/prep" --augment 1 --points 16 >/dev/null
mkdir -p "$WORK/pred" "$WORK/ref"
/usr/bin/python3 - "$WORK" <<'PY'
import io, json, os, sys, tarfile
work = sys.argv[1]
samples = [json.loads(l) for l in open(f"{work}/prep/samples.jsonl")][:1000]
wanted = {s["key"]: s for s in samples}
for shard in sorted({s["shard"] for s in samples}):
    with tarfile.open(f"{work}/prep/{shard}") as tar:
        for m in tar.getmembers():
            key, field = m.name.split(".", 1)
            if key in wanted and field == "tokens.npy":
                open(f"{work}/pred/{key}.npy", "wb").write(tar.extractfile(m).read())
for key, s in wanted.items():
    os.symlink(os.path.abspath(s["path"]), f"{work}/ref/{key}{os.path.splitext(s['path'])[1]}")
print(f"{len(wanted)} pairs", file=sys.stderr)
PY
/usr/bin/time -f "eval of 1,000 pairs (preset $PRESET): %e s wall, %M KB peak RSS" \
  build/bin/edgebench eval --pred "$WORK/pred" --ref "$WORK/ref" --out "$WORK/eval" --preset "$PRESET"
