#!/usr/bin/env bash
# Side by side: edgebench's meto-mode encoder and its EdgeRunner decoder vs the public EdgeRunner
# release's C++ engine (meto, Engine_LR_ABSCO), one process, one thread, the same prepared
# meshes (bench/bench_tokenizer_release.cpp), after 300 generated meshes with equal face centroids
# are checked against the release. The release is compiled from a checkout you give;
# nothing is downloaded.
# Usage: bench/bench_tokenizer_release.sh CHECKOUT [CORPUS_DIR] [PASSES]
#   CHECKOUT: a clone of github.com/NVlabs/EdgeRunner (or EDGERUNNER_CHECKOUT=...)
# Skips (exit 0) without a checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
CHECKOUT=${1:-${EDGERUNNER_CHECKOUT:-}}
if [ -z "$CHECKOUT" ] || [ ! -f "$CHECKOUT/meto/include/meto/engine_lr_absco.h" ]; then
  echo "bench_tokenizer_release: no EdgeRunner checkout given (bench/bench_tokenizer_release.sh PATH); skipped"
  exit 0
fi
CHECKOUT=$(cd "$CHECKOUT" && pwd)
shift || true
cmake -S . -B build -DEDGEBENCH_METO_RELEASE="$CHECKOUT" >/dev/null
cmake --build build --target bench_tokenizer_release >/dev/null
build/bin/bench_tokenizer_release --ties 300  # meto's order among equal centroids, against the release
exec build/bin/bench_tokenizer_release "$@"
