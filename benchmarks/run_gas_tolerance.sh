#!/usr/bin/env bash
# The price of the gas solves' accuracy in the coupled clogging scene (examples/08_clogging,
# --gas-tolerance): one run of the default scene to --t-start (a cake on the fiber, particles in
# flight), then the same state continued for --window at each tolerance. Every continuation starts
# from the same checkpoint, so k/k0 differs between them only through the solves (and what the
# particles make of it within the window); the tightest tolerance is the reference.
#
#   bash benchmarks/run_gas_tolerance.sh [--build-dir DIR] [--out DIR] [--t-start T] [--window W]
#                                        [--tolerances "1e-10 1e-8 1e-6 1e-5 1e-4"] [--wait-idle S]
#
#   --build-dir   CMake build directory (default: build/ in the repository)
#   --out         results directory (default: benchmarks/results/, git-ignored)
#   --t-start     the shared state's time in r_f/U0 (default 60)
#   --window      the continuation in r_f/U0 (default 2: 40 fluid steps)
#   --tolerances  relative residuals of every linear solve of a gas step (the first is the reference)
#   --wait-idle   wait up to so many seconds for idle cores before each continuation (default 0)
#
# Resumable: the shared state and every continuation with its log are kept under
# gas_tolerance_runs/ and skipped when present. Writes gas_tolerance.csv (one row per tolerance:
# gas step wall time, MGPCG iterations per step, the largest and mean |k/k0 - reference| / reference
# over the window, N_dep and N* at its end) and gas_tolerance.png. One thread; about 4 minutes for
# the shared state and 1 minute per continuation.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
t_start=60
window=2
tolerances="1e-10 1e-8 1e-6 1e-5 1e-4"
idle=0
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --t-start) t_start=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --tolerances) tolerances=$2; shift 2 ;;
    --wait-idle) idle=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
build_benchmarks "$build" clog_clogging
exe="$build/bin/clog_clogging"
runs="$out/gas_tolerance_runs"
mkdir -p "$runs"
machine=$(machine_description)  # before OMP_NUM_THREADS=1, which nproc obeys
export OMP_NUM_THREADS=1

base="$runs/state_t$t_start"
if [[ ! -s $base/final.ckpt || ! -s $base/done ]]; then
  heading "shared state: the default scene to t~ = $t_start"
  "$exe" --t-end "$t_start" --output "$base" --overwrite --quiet --frames 1 >"$base.log" 2>&1
  touch "$base/done"
fi
t_end=$(awk -v a="$t_start" -v b="$window" 'BEGIN { print a + b }')
for tol in $tolerances; do
  run="$runs/tol_$tol"
  [[ -s $run/done ]] && continue
  rm -rf "$run"
  cp -r "$base" "$run"
  rm -f "$run/run.txt" "$run/done"  # a continuation at another tolerance is another run
  ((idle > 0)) && wait_idle "$idle"
  heading "continuation t~ = $t_start ... $t_end at --gas-tolerance $tol"
  "$exe" --restart "$run/final.ckpt" --t-end "$t_end" --gas-tolerance "$tol" --output "$run" --quiet \
    --frames 1 >"$run.log" 2>&1
  touch "$run/done"
done
py=$(bash "$src_dir/scripts/python.sh")
csv="$out/gas_tolerance.csv"
"$py" "$bench_dir/plot_gas_tolerance.py" --runs "$runs" --t-start "$t_start" --tolerances "$tolerances" \
  --header "machine=$machine, threads=1, commit=$(commit_id), load=$(load_average 3)" \
  --csv "$csv" --png "$out/gas_tolerance.png"
cat "$csv"
