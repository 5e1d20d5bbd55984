#!/usr/bin/env bash
# Builds everything and runs the whole test suite (unit, property, golden, corpus, CLI tests).
# Usage: scripts/test.sh [--sanitize]   (--sanitize: the same suite under ASan + UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh "$@"
scripts/fetch-corpus.sh >/dev/null
BUILD_DIR=build
[ "${1:-}" = "--sanitize" ] && BUILD_DIR=build-asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)"
