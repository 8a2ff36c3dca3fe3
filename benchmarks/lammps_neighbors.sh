#!/usr/bin/env bash
# LAMMPS reference for benchmarks/neighbor_build.cpp: the same N, volume fractions, radii, skin
# and periodic cube, neighbour list rebuilt on every step.
#
#   bash benchmarks/lammps_neighbors.sh [--max-n N] [--out DIR] [--lmp PATH] [--threads "1 2"]
#                                       [--repeat R] [--wait-idle S]
#
# Writes DIR/lammps_neighbors.csv (same columns as neighbor_build.csv, code=lammps) and keeps the
# LAMMPS inputs and logs in DIR/lammps/.
#
# Configuration (statistically identical to neighbor_build.cpp, not the same atoms):
#   units lj, atom_style sphere, box side L = (N 4/3 pi <r^3> / phi)^(1/3) with <r^3> = 1.01,
#   `create_atoms random` (uniform, overlaps allowed), diameters uniform in [1.8, 2.2] through an
#   atom-style variable (`set ... diameter v_d`), skin 0.2 (`neighbor 0.2 bin`),
#   `neigh_modify every 1 delay 0 check no`, pair gran/hooke (no history), fix nve/sphere and a
#   tiny time step so the configuration hardly changes.
#   sorted=1: LAMMPS's default spatial sort (done at setup, then every 1000 steps);
#   sorted=0: `atom_modify sort 0 0.0`, atoms stay in their random creation order.
#
# Figures: build_s = "Neigh" row (avg over ranks) / "Neighbor list builds"; traversal_s = "Pair"
# row (avg) / steps; each the median over R runs (default 3; one run for N = 1e6). gran/hooke
# computes more than the libclog traversal (relative velocity, damping, tangential force, torques),
# so traversal_s is an upper reference, not a like-for-like.
# --wait-idle S: before each configuration wait (at most S s) until the CPUs have been < 10 % busy
# for 2 s in a row (a shared machine otherwise distorts the figures).
# Threads: the Debian LAMMPS has no OPENMP package; then "threads" are MPI ranks (mpirun -np),
# with the ghost-atom overhead of domain decomposition included in Neigh.
set -euo pipefail

max_n=1000000
out="$(cd "$(dirname "$0")" && pwd)/results"
lmp=${LMP:-lmp}
threads="1 2"
repeat=3
wait_max=0
while (($#)); do
  case $1 in
    --max-n) max_n=$(awk -v x="$2" 'BEGIN { printf "%d", x }'); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --lmp) lmp=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --wait-idle) wait_max=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "lammps_neighbors.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

if ! command -v "$lmp" >/dev/null; then
  echo "lammps_neighbors.sh: '$lmp' not found (bash scripts/setup.sh --peers installs LAMMPS)" >&2
  exit 1
fi
mkdir -p "$out/lammps"
csv="$out/lammps_neighbors.csv"
src="$(cd "$(dirname "$0")/.." && pwd)"

help=$("$lmp" -h)
version=$(sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //p' <<<"$help" | head -1)
has_omp=0
sed -n '/^Installed packages/,/^List of individual/p' <<<"$help" | grep -qw OPENMP && has_omp=1
mpi_flags=()
if command -v mpirun >/dev/null; then
  mpirun --version 2>&1 | grep -q "Open MPI" && mpi_flags=(--bind-to core)
  [[ $(id -u) == 0 ]] && mpirun --version 2>&1 | grep -q "Open MPI" && mpi_flags+=(--allow-run-as-root)
fi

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
  echo "lammps_neighbors.sh: machine still busy after ${max}s, measuring anyway" >&2
}

# Median of its arguments (numbers).
median() {
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1]) }'
}

# Launcher for t threads: OpenMP styles if the package is there, else MPI ranks, else skip.
launcher() {
  local t=$1
  if ((t == 1)); then echo "$lmp"
  elif ((has_omp)); then echo "$lmp -sf omp -pk omp $t"
  elif command -v mpirun >/dev/null; then echo "mpirun ${mpi_flags[*]} -np $t $lmp"
  else return 1
  fi
}
parallel_mode=$( ((has_omp)) && echo "OpenMP threads" || echo "MPI ranks (no OPENMP package)")

host=$(uname -n)
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)
cores=$(nproc)
commit=$(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo unknown)
[[ $commit != unknown && -n $(git -C "$src" status --porcelain --untracked-files=no 2>/dev/null) ]] && commit+="+dirty"
{
  echo "# machine=$host $cpu ($cores cores), threads=${threads// /;} as $parallel_mode, commit=$commit, lammps=$version, load=$(cut -d' ' -f1 /proc/loadavg)"
  echo "code,n,phi,threads,sorted,build_s,traversal_s,pairs_per_particle"
} >"$csv"

printf '%8s %5s %3s %6s %10s %9s %10s %9s %8s\n' n phi thr sorted build_ms build_ns trav_ms trav_ns pairs/p
for n in 10000 100000 1000000; do
  ((n <= max_n)) || continue
  steps=$((n >= 1000000 ? 10 : 20))
  for phi in 0.01 0.3; do
    side=$(awk -v n="$n" -v phi="$phi" 'BEGIN { printf "%.10g", (n * 4.0 / 3.0 * atan2(0, -1) * 1.01 / phi) ^ (1.0 / 3.0) }')
    for sorted in 0 1; do
      for t in $threads; do
        if ! cmd=$(launcher "$t"); then
          echo "lammps_neighbors.sh: no OpenMP package and no mpirun: skipping $t threads" >&2
          continue
        fi
        tag="n${n}_phi${phi}_t${t}_s${sorted}"
        input="$out/lammps/in.$tag"
        {
          echo "# generated by benchmarks/lammps_neighbors.sh"
          echo "units lj"
          echo "atom_style sphere"
          echo "boundary p p p"
          echo "comm_modify vel yes"
          echo "region box block 0 $side 0 $side 0 $side"
          echo "create_box 1 box"
          echo "create_atoms 1 random $n $((1000 + n / 1000)) NULL"
          echo "variable d atom 1.8+0.4*random(0,1,$((4242 + n / 1000)))"
          echo "set group all diameter v_d"
          echo "set group all density 1.0"
          ((sorted)) || echo "atom_modify sort 0 0.0"
          echo "pair_style gran/hooke 1000.0 NULL 0.0 NULL 0.5 0"
          echo "pair_coeff * *"
          echo "neighbor 0.2 bin"
          echo "neigh_modify every 1 delay 0 check no"
          echo "fix 1 all nve/sphere"
          echo "timestep 1.0e-6"
          echo "thermo $steps"
          echo "run $steps"
        } >"$input"
        ((wait_max > 0)) && wait_idle "$wait_max"
        builds_s=() pairs_s=() nbrs=
        for ((rep = 1; rep <= (n >= 1000000 ? 1 : repeat); rep++)); do
          log="$out/lammps/log.${tag}_r$rep"
          # shellcheck disable=SC2086  # $cmd is a command line
          OMP_NUM_THREADS=1 $cmd -in "$input" -log "$log" -echo none -screen none
          # "Neigh | min | avg | max | %varavg | %total": field 3 is the average over ranks.
          neigh=$(awk -F'|' '$1 ~ /^Neigh / { gsub(/ /, "", $3); print $3 }' "$log")
          pair=$(awk -F'|' '$1 ~ /^Pair / { gsub(/ /, "", $3); print $3 }' "$log")
          builds=$(sed -n 's/^Neighbor list builds = //p' "$log")
          nbrs=$(sed -n 's/^Total # of neighbors = //p' "$log")
          if [[ -z $neigh || -z $pair || -z $builds || -z $nbrs || $builds == 0 ]]; then
            echo "lammps_neighbors.sh: could not parse $log" >&2
            exit 1
          fi
          builds_s+=("$(awk -v a="$neigh" -v b="$builds" 'BEGIN { printf "%.9g", a / b }')")
          pairs_s+=("$(awk -v a="$pair" -v b="$steps" 'BEGIN { printf "%.9g", a / b }')")
        done
        b=$(median "${builds_s[@]}")
        p=$(median "${pairs_s[@]}")
        awk -v n="$n" -v phi="$phi" -v t="$t" -v s="$sorted" -v b="$b" -v p="$p" -v nbrs="$nbrs" \
          -v csv="$csv" 'BEGIN {
            ppp = nbrs / n
            printf "lammps,%d,%s,%d,%d,%.6g,%.6g,%.6g\n", n, phi, t, s, b, p, ppp >> csv
            printf "%8d %5.2f %3d %6d %10.3f %9.1f %10.3f %9.1f %8.3f\n", n, phi, t, s,
              1e3 * b, 1e9 * b / n, 1e3 * p, 1e9 * p / n, ppp
          }'
      done
    done
  done
done
echo "wrote $csv"
