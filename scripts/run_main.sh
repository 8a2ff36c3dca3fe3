#!/usr/bin/env bash
# The main job: installs what is needed, builds libclog (Release) and runs the paper's clogging
# scene (example 08: JKR contact, Coulomb repulsion and the two-way coupled gas) on its default
# settings, the window t~ = 0...120 of the paper's Fig. 2, writing ParaView files and plots
# (examples/08_clogging/README.md); arguments go to clog_clogging (e.g. --t-end 12). One thread per
# core by default (OMP_NUM_THREADS overrides it): on the 2-core machine two threads run the window
# in about 4 1/2 minutes (examples/08_clogging/README.md, "Expected output").
# Output: out/08_clogging/{particles.pvd, particles_*.vtp, gas.pvd, gas_*.vti, series.csv,
#         final.ckpt, permeability.png, side_view.png}
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
CLOG_BUILD_TARGETS=clog_clogging bash scripts/build.sh  # the library and the example only
OMP_NUM_THREADS=${OMP_NUM_THREADS:-$(nproc)} ./build/bin/clog_clogging "$@"
"$(bash scripts/python.sh)" examples/08_clogging/plot_clogging.py out/08_clogging
