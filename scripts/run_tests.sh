#!/usr/bin/env bash
# The whole test suite: installs what is needed, builds libclog (Release) and runs every test
# under ctest. Exits non-zero when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
