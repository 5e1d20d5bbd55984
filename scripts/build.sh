#!/usr/bin/env bash
# Builds edgebench (Release) into build/; the CLI ends up at build/bin/edgebench.
# Usage: scripts/build.sh [--sanitize] [extra cmake -D options]
#   --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build into build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

BUILD_DIR=build
ARGS=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  BUILD_DIR=build-asan
  ARGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DEDGEBENCH_SANITIZE=ON -DEDGEBENCH_BENCH=OFF)
fi
# EDGEBENCH_WERROR=1 (CI): a compiler warning fails the build.
[ "${EDGEBENCH_WERROR:-0}" = 1 ] && ARGS+=(-DEDGEBENCH_WERROR=ON) || ARGS+=(-DEDGEBENCH_WERROR=OFF)
cmake -S . -B "$BUILD_DIR" -G Ninja -DPython3_EXECUTABLE=/usr/bin/python3 "${ARGS[@]}" "$@" >/dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)"
