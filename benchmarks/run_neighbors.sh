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

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="$root/build"
out="$here/results"
max_n=1000000
wait_idle=120
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --max-n) max_n=$2; shift 2 ;;
    --wait-idle) wait_idle=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "run_neighbors.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCLOG_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target clog_bench_neighbors -j "$(nproc)"

echo "== libclog (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
"$build/bin/clog_bench_neighbors" --max-n "$max_n" --out "$out" --wait-idle "$wait_idle"

if command -v "${LMP:-lmp}" >/dev/null; then
  echo "== LAMMPS (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
  bash "$here/lammps_neighbors.sh" --max-n "$max_n" --out "$out" --wait-idle "$wait_idle"
else
  echo "run_neighbors.sh: no LAMMPS (bash scripts/setup.sh --peers); skipping the reference" >&2
  rm -f "$out/lammps_neighbors.csv"
fi

# The first Python that has matplotlib (a pyenv python3 on the PATH may lack Debian's packages).
for py in python3 /usr/bin/python3; do
  if command -v "$py" >/dev/null && "$py" -c "import matplotlib" 2>/dev/null; then
    "$py" "$here/plot_neighbors.py" --out "$out"
    exit 0
  fi
done
echo "run_neighbors.sh: no python3 with matplotlib (bash scripts/setup.sh); no plot" >&2
