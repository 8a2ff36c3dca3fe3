#!/usr/bin/env bash
# Electrostatics benchmarks: time of one field evaluation against N (direct sum and FMM, open;
# PME, periodic; slab PME, periodic yz; 1 and 2 threads), the price of accuracy (FMM against the
# direct sum; Ewald and PME against a 1e-13 Ewald reference; slab Ewald/PME against a 1e-12 slab
# Ewald) and the gain of reusing the deposited cake's field (with the FMM, and in the clogged,
# yz-periodic pore with the image sum). Builds (Release), runs, plots.
#
#   bash benchmarks/run_field.sh [--build-dir DIR] [--out DIR] [--max-n N] [--max-seconds S]
#                                [--wait-idle S]
#
#   --build-dir    CMake build directory (default: build/ in the repository)
#   --out          results directory (default: benchmarks/results/, git-ignored)
#   --max-n        largest N of the scaling runs (default 1000000)
#   --max-seconds  skip a scaling point predicted (N² from the previous size) to take longer than
#                  S s per evaluation (default 40)
#   --wait-idle    before each configuration wait up to S s for idle CPUs (default 120; 0: never)
#
# About 12 minutes on a 2-core machine with idle CPUs. The machine should be otherwise idle (hence
# --wait-idle; the CSV headers record the load).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
max_n=1000000
max_seconds=40
wait_idle=120
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --max-n) max_n=$2; shift 2 ;;
    --max-seconds) max_seconds=$2; shift 2 ;;
    --wait-idle) wait_idle=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
mkdir -p "$out"

build_benchmarks "$build" clog_bench_field clog_bench_field_reuse

heading "electrostatic field methods"
"$build/bin/clog_bench_field" --out "$out" --max-n "$max_n" --max-seconds "$max_seconds" \
  --wait-idle "$wait_idle"

heading "reuse of the deposited cake's field"
"$build/bin/clog_bench_field_reuse" --out "$out"

plot_with_python "$bench_dir/plot_field.py" --out "$out"
