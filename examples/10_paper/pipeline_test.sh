#!/usr/bin/env bash
# The campaign pipeline end to end on windows of t~ = 0.3, run by ctest (examples/CMakeLists.txt):
# the runs, the manifest, the summaries and the figures' files; then a second call, which must
# find every run finished and only redraw.   bash pipeline_test.sh <build dir> <scratch dir>
set -euo pipefail
build=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
py=$(bash "$here/../../scripts/python.sh")
rm -rf "$out"
"$py" "$here/paper.py" run --only fig2 --quick --window 0.3 --jobs 2 --build "$build" --out "$out" > "$out.log" 2>&1 ||
  { cat "$out.log"; exit 1; }
for f in fig2a.png fig2a.csv fig2c.png fig2c.csv fig2_numbers.csv manifest.csv; do
  [[ -s $out/quick/$f ]] || { echo "FAIL: no $f"; cat "$out.log"; exit 1; }
done
[[ $(grep -c ',done,' "$out/quick/manifest.csv") == 3 ]] || { echo "FAIL: manifest"; cat "$out/quick/manifest.csv"; exit 1; }
for run in "$out"/quick/runs/*/; do
  [[ -s $run/summary.json && -s $run/series.csv && -s $run/final_particles.csv ]] || { echo "FAIL: $run"; exit 1; }
  [[ -e $run/final.ckpt ]] && { echo "FAIL: $run kept its checkpoint"; exit 1; }
done
"$py" "$here/paper.py" run --only fig2 --quick --window 0.3 --jobs 2 --build "$build" --out "$out" > "$out.log" 2>&1
grep -q "3 runs, 3 finished already, 0 to run" "$out.log" || { echo "FAIL: the rerun did not skip"; cat "$out.log"; exit 1; }
echo "paper pipeline test passed"
