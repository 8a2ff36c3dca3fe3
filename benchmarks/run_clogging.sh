#!/usr/bin/env bash
# The coupled clogging scene (examples/08_clogging) timed per stage, under several stepping
# schemes and seeds: the wall time, the timing table, the particle counts and the k/k0 they give.
# Issue 12's measurement: does the fast scheme reproduce the single-rate reference within the
# seed-to-seed scatter, and at what cost?
#
#   bash benchmarks/run_clogging.sh [--build-dir DIR] [--out DIR] [--t-end T] [--seeds "1 2 3"]
#                                   [--threads N] [--config "NAME=OPTIONS" ...]
#
#   --build-dir  CMake build directory (default: build/ in the repository)
#   --out        results directory (default: benchmarks/results/, git-ignored)
#   --t-end      window of each run in r_f/U0 (default 12)
#   --seeds      inlet seeds (default "1 2 3")
#   --threads    OMP_NUM_THREADS of each run (default 1)
#   --config     a scheme: a name and the options of clog_clogging (repeatable; default the five
#                below: the single-rate reference at the gas's Courant step, multi-rate stepping
#                with the fixed collision step at three fluid steps, and the example's default)
#
# Resumable: a (config, seed) pair that already has its row in clogging.csv is skipped, so the
# script can be stopped and rerun. Each run keeps its folder (clogging_runs/NAME_sSEED/, with its
# log) for inspection. Writes clogging.csv (one row per run: wall time, per-stage seconds, counts,
# the k/k0 means), clogging.png, and clogging_window.{png,csv} (k/k0, N_dep and N* against t~ of
# every kept run; plot_clogging_window.py). With the defaults about 17 minutes on one core.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

build="$src_dir/build"
out="$bench_dir/results"
t_end=12
seeds="1 2 3"
threads=1
configs=()
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --t-end) t_end=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --config) configs+=("$2"); shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done
if ((${#configs[@]} == 0)); then
  configs=("single-rate=--stepping single-rate --fluid-step 0"
           "multi-rate=--fluid-step 0 --collision-step fixed"
           "multi-rate-dtf0.05=--fluid-step 0.05 --collision-step fixed"
           "multi-rate-dtf0.1=--fluid-step 0.1 --collision-step fixed"
           "default=")
fi
mkdir -p "$out/clogging_runs"
build_benchmarks "$build" clog_clogging
py=$(bash "$src_dir/scripts/python.sh")
csv="$out/clogging.csv"
if [[ ! -s $csv ]]; then
  echo "# machine=$(machine_description), threads=$threads, commit=$(commit_id), t_end=$t_end" >"$csv"
  "$py" "$bench_dir/clogging_results.py" header >>"$csv"
fi

for config in "${configs[@]}"; do
  name=${config%%=*}
  options=${config#*=}
  for seed in $seeds; do
    if grep -q "^$name,$seed," "$csv"; then
      echo "$prog: $name seed $seed already measured"
      continue
    fi
    folder="$out/clogging_runs/${name}_s$seed"
    heading "$name, seed $seed ($options)"
    start=$(date +%s.%N)
    # shellcheck disable=SC2086  # the options are words
    OMP_NUM_THREADS=$threads "$build/bin/clog_clogging" --t-end "$t_end" --seed "$seed" --output "$folder" \
      --overwrite --quiet --frames 1 $options >"$folder.log" 2>&1
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
    "$py" "$bench_dir/clogging_results.py" row "$name" "$seed" "$wall" "$(load_average)" "$folder.log" \
      "$folder/series.csv" >>"$csv"
    tail -n 1 "$csv"
  done
done
plot_with_python "$bench_dir/clogging_results.py" plot --out "$out"
plot_with_python "$bench_dir/plot_clogging_window.py" --runs "$out/clogging_runs" --out "$out"
