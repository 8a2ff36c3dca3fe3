#!/usr/bin/env bash
# The main job: installs what is needed, builds libclog (Release) and runs the paper's clogging
# scene (example 08: JKR contact, Coulomb repulsion and the two-way coupled gas) on its default
# settings, writing ParaView files and plots (examples/08_clogging/README.md). One thread by
# default (OMP_NUM_THREADS overrides it): on a shared 2-core machine a second thread slows it down.
# Output: out/08_clogging/{particles.pvd, particles_*.vtp, gas.pvd, gas_*.vti, series.csv,
#         final.ckpt, permeability.png, side_view.png}
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} ./build/bin/clog_clogging "$@"
"$(bash scripts/python.sh)" examples/08_clogging/plot_clogging.py out/08_clogging
