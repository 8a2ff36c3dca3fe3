#!/usr/bin/env bash
# The sanitizer leg of CI: builds libclog, its tests and examples with AddressSanitizer and
# UndefinedBehaviorSanitizer (CLOG_SANITIZE, RelWithDebInfo) into build-asan/ and runs the tests
# under them. Any finding stops the program and fails its test. The suite runs 3-10x slower under
# the sanitizers, so the labels in CLOG_SANITIZE_LABELS (a ctest -L regular expression; default:
# every module) choose what runs; CLOG_SANITIZE_EXCLUDE (a ctest -E expression; default: the
# clean-pore grid-refinement sweep, 206 s under the sanitizers against 6 s for the rest of the fluid
# suite, on the same code; the paper pipeline, thirteen short clog_clogging runs driven by Python,
# whose tools the example smoke tests already run under the sanitizers; the two-level sub-steps'
# convergence sweep, 83 s there, whose code the clogging smoke test runs on its default two-level
# stepping; the cylinder-array refinement sweep, 28 s, whose solver the single-resolution
# Sangani-Acrivos test runs; and the extruded slab's comparison with the 3-D steady state, 55 s,
# whose slab solve and extrusion the clogging smoke test runs) drops the long tests that add no
# coverage.
# The build is -O1 -g1 (line tables: the sanitizers' reports keep file and line): on 2 cores its
# compile time is 0.52-0.62x that of RelWithDebInfo's -O2 -g (three of the heaviest files, measured
# 2026-12-21), which took 17-19 of CI's 30 minutes; ASan's own documentation recommends -O1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCLOG_SANITIZE=address,undefined -DCLOG_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
labels=${CLOG_SANITIZE_LABELS:-.}
exclude=${CLOG_SANITIZE_EXCLUDE:-Clean-pore pressure drop converges under refinement|examples/paper_pipeline|two-level sub-steps converge|Cylinder-array drag converges under refinement|extruded slab steady state is the direct 3-D}
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -L "$labels" -E "$exclude" --timeout 900
