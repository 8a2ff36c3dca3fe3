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

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="$root/build"
out="$here/results"
sizes="10000 100000"
wait_idle=120
while (($#)); do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --n) sizes=$2; shift 2 ;;
    --wait-idle) wait_idle=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "run_contact.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCLOG_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" --target clog_bench_contact clog_bench_restitution -j "$(nproc)"

echo "== libclog cake (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
"$build/bin/clog_bench_contact" --n "${sizes// /,}" --out "$out" --wait-idle "$wait_idle"

if command -v "${LMP:-lmp}" >/dev/null; then
  echo "== LAMMPS cake (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
  bash "$here/lammps_contact.sh" --bench "$build/bin/clog_bench_contact" --n "$sizes" \
    --out "$out" --wait-idle "$wait_idle"
else
  echo "run_contact.sh: no LAMMPS (bash scripts/setup.sh --peers); skipping the reference" >&2
  rm -f "$out/lammps_contact.csv"
fi

echo "== restitution accuracy (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
"$build/bin/clog_bench_restitution" --out "$out" --wait-idle "$wait_idle"

# The first Python that has matplotlib (a pyenv python3 on the PATH may lack Debian's packages).
for py in python3 /usr/bin/python3; do
  if command -v "$py" >/dev/null && "$py" -c "import matplotlib" 2>/dev/null; then
    "$py" "$here/plot_contact.py" --out "$out"
    exit 0
  fi
done
echo "run_contact.sh: no python3 with matplotlib (bash scripts/setup.sh); no plot" >&2
