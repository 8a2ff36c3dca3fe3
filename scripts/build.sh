#!/usr/bin/env bash
# Configures and builds libclog into build/ (Release by default; pass extra CMake options).
# CLOG_BUILD_TARGETS="a b" builds only those targets (and what they need); default: everything.
# The build is tuned for this machine (-DCLOG_NATIVE=ON: AVX2/FMA where the CPU has them; on the
# default scene ~20 % less time than the portable x86-64 build: docs/architecture.md, "Vector
# width"); CLOG_NATIVE=OFF gives the portable build that runs on any x86-64.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE="${CLOG_BUILD_TYPE:-Release}" -DCLOG_NATIVE="${CLOG_NATIVE:-ON}" "$@" >/dev/null
targets=()
for t in ${CLOG_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
