# shellcheck shell=bash disable=SC2034,SC2154  # sets variables for, and reads $lmp of, its caller
# Functions shared by the benchmark scripts (run_*.sh, lammps_*.sh); sourced, not run:
#   source "$(dirname "$0")/common.sh"
# Sets bench_dir (benchmarks/), src_dir (the repository) and prog (the script's name, used in
# messages). The LAMMPS helpers read $lmp (the LAMMPS executable).

bench_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src_dir="$(cd "$bench_dir/.." && pwd)"
prog=${0##*/}

# Prints the script's leading comment block (its --help) and exits.
print_help() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"
  exit 0
}

# Rejects the command-line argument $1 (exit status 2).
unknown_argument() {
  echo "$prog: unknown argument $1" >&2
  exit 2
}

# Waits until the CPUs have been < 10 % busy for 2 consecutive seconds, at most $1 seconds.
wait_idle() {
  local max=$1 quiet=0 s a b
  for ((s = 0; s < max; s++)); do
    read -r _ a1 a2 a3 a4 a5 a6 a7 _ </proc/stat
    sleep 1
    read -r _ b1 b2 b3 b4 b5 b6 b7 _ </proc/stat
    a=$(((b1 + b2 + b3 + b6 + b7) - (a1 + a2 + a3 + a6 + a7)))         # busy
    b=$((a + (b4 + b5) - (a4 + a5)))                                  # total
    if ((b > 0 && 10 * a < b)); then ((++quiet >= 2)) && return 0; else quiet=0; fi
  done
  echo "$prog: machine still busy after ${max}s, measuring anyway" >&2
}

# Prints "host CPU-model (N cores)", as the C++ benchmarks write it in their CSV headers.
machine_description() {
  echo "$(uname -n) $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1) ($(nproc) cores)"
}

# Prints the repository's short commit, with "+dirty" if tracked files are modified ("unknown"
# without git).
commit_id() {
  local commit
  commit=$(git -C "$src_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)
  if [[ $commit != unknown && -n $(git -C "$src_dir" status --porcelain --untracked-files=no 2>/dev/null) ]]; then
    commit+="+dirty"
  fi
  echo "$commit"
}

# Prints the load averages: the first $1 fields of /proc/loadavg (default 1).
load_average() {
  cut -d' ' -f"1-${1:-1}" /proc/loadavg
}

# Prints "== $1 (load average: ...)", the heading of one benchmark in the run_*.sh scripts.
heading() {
  echo "== $1 (load average: $(load_average 3))"
}

# Configures $1 (a CMake build directory) in Release with the benchmarks, tuned for this machine
# as scripts/build.sh is (CLOG_NATIVE=OFF: portable), and builds targets $2...
build_benchmarks() {
  local build=$1
  shift
  cmake -S "$src_dir" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCLOG_NATIVE="${CLOG_NATIVE:-ON}" -DCLOG_BUILD_BENCHMARKS=ON >/dev/null
  cmake --build "$build" --target "$@" -j "$(nproc)"
}

# Runs benchmarks/lammps_$1.sh with arguments $4... if LAMMPS is on the PATH (heading $2); else
# says so and removes a stale $3/lammps_$1.csv ($3: the results directory).
lammps_reference() {
  local name=$1 title=$2 out=$3
  shift 3
  if command -v "${LMP:-lmp}" >/dev/null; then
    heading "$title"
    bash "$bench_dir/lammps_$name.sh" "$@"
  else
    echo "$prog: no LAMMPS (bash scripts/setup.sh --peers); skipping the reference" >&2
    rm -f "$out/lammps_$name.csv"
  fi
}

# Runs the plot script $1 with arguments $2... under the Python that has matplotlib
# (scripts/python.sh picks it); without one, says so.
plot_with_python() {
  local py
  if py=$(bash "$src_dir/scripts/python.sh" 2>/dev/null); then
    "$py" "$@"
  else
    echo "$prog: no python3 with matplotlib (bash scripts/setup.sh); no plot" >&2
  fi
}

# Checks that $lmp runs and probes it: sets lammps_version, has_omp (1 if it has the OPENMP
# package), mpi_flags (for mpirun) and parallel_mode (what "threads" means, for the CSV header).
probe_lammps() {
  if ! command -v "$lmp" >/dev/null; then
    echo "$prog: '$lmp' not found (bash scripts/setup.sh --peers installs LAMMPS)" >&2
    exit 1
  fi
  local help
  help=$("$lmp" -h)
  lammps_version=$(sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' <<<"$help" | head -1)
  has_omp=0
  if sed -n '/^Installed packages/,/^List of individual/p' <<<"$help" | grep -qw OPENMP; then
    has_omp=1
  fi
  mpi_flags=()
  if command -v mpirun >/dev/null && mpirun --version 2>&1 | grep -q "Open MPI"; then
    mpi_flags=(--bind-to core)
    [[ $(id -u) == 0 ]] && mpi_flags+=(--allow-run-as-root)
  fi
  parallel_mode=$( ((has_omp)) && echo "OpenMP threads" || echo "MPI ranks (no OPENMP package)")
}

# Prints the LAMMPS command line for $1 threads: OpenMP styles if the package is there, else MPI
# ranks; fails (with a message) when neither is available.
launcher() {
  local t=$1
  if ((t == 1)); then echo "$lmp"
  elif ((has_omp)); then echo "$lmp -sf omp -pk omp $t"
  elif command -v mpirun >/dev/null; then echo "mpirun ${mpi_flags[*]} -np $t $lmp"
  else
    echo "$prog: no OpenMP package and no mpirun: skipping $t threads" >&2
    return 1
  fi
}
