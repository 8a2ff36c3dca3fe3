#!/usr/bin/env bash
# Installs every Debian package libclog needs to build, test, benchmark and plot.
# Idempotent: when everything is already installed it returns in well under a second
# without touching the network. Run as root (or with sudo available).
#
#   bash scripts/setup.sh            # build + test + plot dependencies
#   bash scripts/setup.sh --peers    # also the reference codes the benchmarks compare with (LAMMPS)
set -euo pipefail

packages=(
  build-essential cmake pkg-config   # toolchain (g++ >= 12 for C++20)
  libeigen3-dev                      # small dense linear algebra (Eigen 3.4)
  libfmt-dev                         # formatting of messages and tables (fmt 9)
  libsundials-dev                    # ARKODE/CVODE for test-particle trajectories
  libfftw3-dev                       # FFTs for particle-mesh Ewald
  voro++-dev                         # Voronoi/radical tessellation for local volume fraction
  catch2                             # unit tests (Catch2 v2)
  libbenchmark-dev                   # Google Benchmark for micro-benchmarks
  python3-matplotlib python3-numpy   # plots of examples and benchmarks
  python3-scipy                      # the paper's fits with their errors (scipy.optimize.curve_fit: examples/10_paper/fits.py)
)
if [[ ${1:-} == --peers ]]; then
  packages+=(lammps)                 # neighbour-list reference for benchmarks/neighbor_vs_lammps
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

SUDO=""
[[ $(id -u) == 0 ]] || SUDO="sudo"
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
