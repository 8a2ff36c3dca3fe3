#!/usr/bin/env bash
# Smoke test of clog_frozen_capture, run by ctest (examples/01_frozen_capture/CMakeLists.txt): a
# run to t~ = 2, and a run to t~ = 1 restarted from its checkpoint to t~ = 2 in its own folder,
# must give the same series and the same final checkpoint, byte for byte (a second; on the coarsest
# grid, 5 r_p, whose steady gas takes a tenth of the time of the default's: under the sanitizers
# the gas solves at 2 r_p made this test 155 s, the last to finish in CI).
#   bash smoke_test.sh <path to clog_frozen_capture> <scratch dir>
set -euo pipefail
exe=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir"
# The output interval is t_end / frames: one frame per unit of t~ in every run.
common=(--quiet --grid-spacing 5 --seed 3)
"$exe" "${common[@]}" --t-end 2 --frames 2 --output "$dir/straight" > "$dir/straight.log" 2>&1
"$exe" "${common[@]}" --t-end 1 --frames 1 --output "$dir/restarted" > "$dir/first.log" 2>&1
"$exe" "${common[@]}" --t-end 2 --frames 2 --output "$dir/restarted" --restart "$dir/restarted/final.ckpt" \
  > "$dir/second.log" 2>&1
# The summary's step count times the step is the window (within one step): "t_end = 2 r_f/U0 =
# <s> s in <n> steps of <dt> s".
read -r t_end n dt < <(sed -n 's/.*r_f\/U0 = \([^ ]*\) s in \([0-9]*\) steps of \([^ ]*\) s.*/\1 \2 \3/p' "$dir/straight.log")
awk -v t="${t_end:-0}" -v n="${n:-0}" -v h="${dt:-0}" 'BEGIN { exit !(h > 0 && n >= 1 && (n * h - t) ^ 2 <= h * h) }' ||
  { echo "FAIL: the summary's steps do not make the window: $(grep 'steps of' "$dir/straight.log")"; exit 1; }
rows=$(grep -vc '^#' "$dir/straight/series.csv")
(( rows > 3 )) || { echo "FAIL: the straight run's series has only $rows lines"; exit 1; }
cmp "$dir/straight/series.csv" "$dir/restarted/series.csv" ||
  { echo "FAIL: the restarted series differs:"; diff "$dir/straight/series.csv" "$dir/restarted/series.csv" | head; exit 1; }
cmp "$dir/straight/final.ckpt" "$dir/restarted/final.ckpt" || { echo "FAIL: the final checkpoints differ"; exit 1; }
echo "clog_frozen_capture smoke test passed ($rows series lines, restart bit-identical)"
