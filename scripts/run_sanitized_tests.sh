#!/usr/bin/env bash
# The sanitizer leg of CI: builds libclog, its tests and examples with AddressSanitizer and
# UndefinedBehaviorSanitizer (CLOG_SANITIZE, RelWithDebInfo) into build-asan/ and runs the tests
# under them. Any finding stops the program and fails its test. The suite runs 3-10x slower under
# the sanitizers, so the labels in CLOG_SANITIZE_LABELS (a ctest -L regular expression; default:
# every module) choose what runs; CLOG_SANITIZE_EXCLUDE (a ctest -E expression; default: the
# clean-pore grid-refinement sweep, 206 s under the sanitizers against 6 s for the rest of the fluid
# suite, on the same code; and the paper pipeline, thirteen short clog_clogging runs driven by
# Python, whose tools the example smoke tests already run under the sanitizers) drops the long
# tests that add no coverage.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLOG_SANITIZE=address,undefined \
  -DCLOG_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
labels=${CLOG_SANITIZE_LABELS:-.}
exclude=${CLOG_SANITIZE_EXCLUDE:-Clean-pore pressure drop converges under refinement|examples/paper_pipeline}
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L "$labels" -E "$exclude" --timeout 900
