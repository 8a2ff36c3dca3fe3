#!/usr/bin/env bash
# The paper's figures from one command (examples/10_paper/README.md): installs what is needed,
# builds the tools, runs every run the figures need (in parallel over the cores, resumable: a
# finished run is skipped, an interrupted one continues from its checkpoint; manifest.csv lists
# them all) and draws every figure as PNG with the CSV of what it shows.
#
#   bash scripts/reproduce_paper.sh [--only fig2,...] [--quick] [--jobs N] [--out DIR]
#
#   --only   the figures to make (default: all that exist; see examples/10_paper/paper.py)
#   --quick  fewer seeds and shorter windows: the whole pipeline in minutes
#   --jobs   runs at once, one core each (default: the number of cores)
#   --out    results folder (default docs/results/paper, docs/results/paper/quick with --quick)
# Stop it at any time (Ctrl-C): the running runs write their checkpoints; rerun the same command.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
args=()
while (($#)); do
  case $1 in
    --jobs) jobs=$2; shift 2 ;;
    --only|--out) args+=("$1" "$2"); shift 2 ;;
    --quick) args+=("$1"); shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "reproduce_paper.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bash scripts/setup.sh
CLOG_BUILD_TARGETS="clog_clogging clog_capture clog_voronoi" bash scripts/build.sh
exec "$(bash scripts/python.sh)" examples/10_paper/paper.py run --jobs "$jobs" "${args[@]}"
