#!/usr/bin/env bash
# The campaign pipeline end to end on windows of t~ = 2, run by ctest (examples/CMakeLists.txt):
# every figure's quick runs (13), the manifest, the summaries, the capture measurements on the
# clean-pore snapshots (N_dep = 0: within t~ = 2 nothing deposits, so the Voronoi and Fig. 5
# measurements wait, as they do for an unfinished run) and every figure's files; then a second
# call, which must find every run and measurement done and only redraw.
#   bash pipeline_test.sh <build dir> <scratch dir>
set -euo pipefail
build=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
py=$(bash "$here/../../scripts/python.sh")
rm -rf "$out"
"$py" "$here/paper.py" run --quick --window 2 --jobs 2 --build "$build" --out "$out" > "$out.log" 2>&1 ||
  { cat "$out.log"; exit 1; }
for f in fig2a.png fig2a.csv fig2c.png fig2c.csv fig2_numbers.csv fig2c_rp2.5.png fig3a.png fig3a.csv fig3b.png \
         fig3_numbers.csv fig4.png fig4.csv fig6.png fig6.csv fig9a.png fig9a.csv table3.csv fig8.png adhesion.png manifest.csv; do
  [[ -s $out/quick/$f ]] || { echo "FAIL: no $f"; cat "$out.log"; exit 1; }
done
[[ $(grep -c ',done,' "$out/quick/manifest.csv") == 13 ]] || { echo "FAIL: manifest"; cat "$out/quick/manifest.csv"; exit 1; }
# Series 1 on the clean pore: the header and the five kappa_q x 300 release points
[[ $(grep -c ',' "$out/quick/measurements/series1_ndep_0_map.csv") == 1501 ]] ||
  { echo "FAIL: series 1 map"; head "$out/quick/measurements/series1_ndep_0_map.csv"; exit 1; }
for run in "$out"/quick/runs/*/; do
  [[ -s $run/summary.json && -s $run/series.csv && -s $run/final_particles.csv ]] || { echo "FAIL: $run"; exit 1; }
  [[ -e $run/final.ckpt ]] && { echo "FAIL: $run kept its checkpoint"; exit 1; }
done
"$py" "$here/paper.py" run --quick --window 2 --jobs 2 --build "$build" --out "$out" > "$out.log" 2>&1
grep -q "13 runs, 13 finished already, 0 to run" "$out.log" || { echo "FAIL: the rerun did not skip"; cat "$out.log"; exit 1; }
grep -q "made already, 0 made now" "$out.log" || { echo "FAIL: the rerun measured again"; cat "$out.log"; exit 1; }
echo "paper pipeline test passed"
