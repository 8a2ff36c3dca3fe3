#!/usr/bin/env bash
# The price of one accuracy knob of the coupled clogging scene (examples/08_clogging): one run of
# the default scene to --t-start, then that state continued for --window at each value of the
# knob. Every continuation starts from the same checkpoint, so k/k0, N_dep and N* differ between
# them only through the knob (and what the particles make of it within the window); the first
# value is the reference.
#
#   bash benchmarks/run_knob.sh [--option --gas-tolerance] [--values "1e-10 1e-8 1e-6 1e-5 1e-4"]
#                               [--build-dir DIR] [--out DIR] [--t-start T] [--window W] [--wait-idle S]
#
#   --option      the clog_clogging option swept (default --gas-tolerance; e.g. --rest-speed,
#                 --rest-force, --coulomb-refresh; not --particle-step, which a checkpoint holds:
#                 sweep that from t = 0 with run_clogging.sh --config)
#   --values      its values, the reference first (default for --gas-tolerance: 1e-10 … 1e-4)
#   --build-dir   CMake build directory (default: build/ in the repository)
#   --out         results directory (default: benchmarks/results/, git-ignored)
#   --t-start     the shared state's time in r_f/U0 (default 60)
#   --window      the continuation in r_f/U0 (default 2: 40 fluid steps)
#   --wait-idle   wait up to so many seconds for idle cores before each continuation (default 0)
#
# Resumable: the shared state and every continuation with its log are kept under
# knob_runs/ and skipped when present. Writes knob_<option>.csv (one row per value: the wall
# time of the continuation and of its gas steps and contacts, the gas solves' iterations, the
# largest and mean |k/k0 - reference| / reference over the window, N_dep and N* at its end) and
# knob_<option>.png. One thread; a few minutes for the shared state and about a minute per
# continuation.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
option=--gas-tolerance
values=""
t_start=60
window=2
idle=0
while (($#)); do
  case $1 in
    --option) option=$2; shift 2 ;;
    --values) values=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --t-start) t_start=$2; shift 2 ;;
    --window) window=$2; shift 2 ;;
    --wait-idle) idle=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
if [[ -z $values ]]; then
  [[ $option == --gas-tolerance ]] || { echo "$prog: --values is required with $option" >&2; exit 2; }
  values="1e-10 1e-8 1e-6 1e-5 1e-4"
fi
name=${option#--}
build_benchmarks "$build" clog_clogging
exe="$build/bin/clog_clogging"
runs="$out/knob_runs"
mkdir -p "$runs"
machine=$(machine_description)  # before OMP_NUM_THREADS=1, which nproc obeys
export OMP_NUM_THREADS=1

base="$runs/state_t$t_start"
if [[ ! -s $base/final.ckpt || ! -e $base/done ]]; then
  heading "shared state: the default scene to t~ = $t_start"
  "$exe" --t-end "$t_start" --output "$base" --overwrite --quiet --frames 1 >"$base.log" 2>&1
  touch "$base/done"
fi
t_end=$(awk -v a="$t_start" -v b="$window" 'BEGIN { print a + b }')
for value in $values; do
  run="$runs/${name}_$value"
  [[ -e $run/done ]] && continue
  rm -rf "$run"
  cp -r "$base" "$run"
  rm -f "$run/run.txt" "$run/done"  # a continuation with another value is another run
  ((idle > 0)) && wait_idle "$idle"
  heading "continuation t~ = $t_start ... $t_end at $option $value"
  "$exe" --restart "$run/final.ckpt" --t-end "$t_end" "$option" "$value" --output "$run" --quiet \
    --frames 1 >"$run.log" 2>&1 || { grep -m1 "^error" "$run.log" >&2; exit 1; }
  touch "$run/done"
done
py=$(bash "$src_dir/scripts/python.sh")
"$py" "$bench_dir/plot_knob.py" --runs "$runs" --option "$name" --t-start "$t_start" --state "$base" --values "$values" \
  --header "machine=$machine, threads=1, commit=$(commit_id), load=$(load_average 3)" \
  --csv "$out/knob_$name.csv" --png "$out/knob_$name.png"
cat "$out/knob_$name.csv"
