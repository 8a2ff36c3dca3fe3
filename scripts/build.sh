#!/usr/bin/env bash
# Configures and builds libclog into build/ (Release by default; pass extra CMake options).
# CLOG_BUILD_TARGETS="a b" builds only those targets (and what they need); default: everything.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE="${CLOG_BUILD_TYPE:-Release}" "$@" >/dev/null
targets=()
for t in ${CLOG_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
