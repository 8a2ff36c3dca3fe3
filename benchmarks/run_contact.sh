#!/usr/bin/env bash
# Contact benchmarks: the dense adhesive cake, libclog vs LAMMPS, and the price of accuracy of the
# restitution coefficient. Builds (Release), runs all three, plots.
#
#   bash benchmarks/run_contact.sh [--build-dir DIR] [--out DIR] [--n "10000 100000"]
#                                  [--wait-idle S]
#
#   --build-dir  CMake build directory (default: build/ in the repository)
#   --out        results directory (default: benchmarks/results/, git-ignored)
#   --n          cake sizes (default "10000 100000")
#   --wait-idle  before each configuration wait up to S s for idle CPUs (default 120; 0: never)
#
# About 2 minutes on a 2-core machine with idle CPUs. LAMMPS is optional: without `lmp` on the
# PATH (bash scripts/setup.sh --peers installs it) only libclog is measured. The machine should be
# otherwise idle: both codes share its cores (hence --wait-idle; the CSV headers record the load).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
sizes="10000 100000"
wait_idle=120
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --n) sizes=$2; shift 2 ;;
    --wait-idle) wait_idle=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
mkdir -p "$out"

build_benchmarks "$build" clog_bench_contact clog_bench_restitution

heading "libclog cake"
"$build/bin/clog_bench_contact" --n "${sizes// /,}" --out "$out" --wait-idle "$wait_idle"

lammps_reference contact "LAMMPS cake" "$out" --bench "$build/bin/clog_bench_contact" \
  --n "$sizes" --out "$out" --wait-idle "$wait_idle"

heading "restitution accuracy"
"$build/bin/clog_bench_restitution" --out "$out" --wait-idle "$wait_idle"

plot_with_python "$bench_dir/plot_contact.py" --out "$out"
