#!/usr/bin/env bash
# Configures and builds libclog into build/ (Release by default; pass extra CMake options).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE="${CLOG_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build build -j "$(nproc)"
