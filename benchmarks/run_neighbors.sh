#!/usr/bin/env bash
# Neighbour-list benchmark, libclog vs LAMMPS: build (Release), run both, plot.
#
#   bash benchmarks/run_neighbors.sh [--build-dir DIR] [--out DIR] [--max-n N] [--wait-idle S]
#
#   --build-dir  CMake build directory (default: build/ in the repository)
#   --out        results directory (default: benchmarks/results/, git-ignored)
#   --max-n      largest N of {1e4, 1e5, 1e6} (default 1e6)
#   --wait-idle  before each configuration wait up to S s for idle CPUs (default 120; 0: never)
#
# LAMMPS is optional: without `lmp` on the PATH (bash scripts/setup.sh --peers installs it) only
# libclog is measured. The machine should be otherwise idle: both codes share its cores (hence
# --wait-idle; the CSV headers record the load average).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
max_n=1000000
wait_idle=120
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --max-n) max_n=$2; shift 2 ;;
    --wait-idle) wait_idle=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
mkdir -p "$out"

build_benchmarks "$build" clog_bench_neighbors

heading "libclog"
"$build/bin/clog_bench_neighbors" --max-n "$max_n" --out "$out" --wait-idle "$wait_idle"

lammps_reference neighbors "LAMMPS" "$out" --max-n "$max_n" --out "$out" \
  --wait-idle "$wait_idle"

plot_with_python "$bench_dir/plot_neighbors.py" --out "$out"
