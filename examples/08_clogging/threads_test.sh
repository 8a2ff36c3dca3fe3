#!/usr/bin/env bash
# What is bit-reproducible in clog_clogging, run by ctest (examples/08_clogging/CMakeLists.txt;
# docs/architecture.md, "Reproducibility"). The scene's default grid (h = 2 r_p, 45 000 cells) is
# above the 32 768 unknowns from which the gas's loops and dot products run on several threads,
# so the thread-dependent sums are exercised:
#   1. two runs on one thread: every output byte for byte the same;
#   2. two runs on two threads: the same, byte for byte;
#   3. one against two threads: the same particle counts, and ΔP (k/k0) within 1e-8 relative;
#   4. a run to t~ = 0.2 restarted from its checkpoint to 0.4: the series byte for byte the
#      straight run's (the checkpoint holds the gas fractions, TwoWayCoupling::resume_deposit).
#   bash threads_test.sh <path to clog_clogging> <scratch folder>
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
export OMP_WAIT_POLICY=passive  # two threads on a shared 2-core machine: no spinning at barriers

# t~ = 0.4: eight fluid steps of 40 particle steps (0.0499 r_f/U0), particles entering from the
# first; the 1- and 2-thread series are equal after the first step and differ from the second on.
run() {
  local threads=$1 name=$2
  shift 2
  OMP_NUM_THREADS=$threads "$exe" --grid-spacing 2 --fluid-step 0.05 --gas-tolerance 1e-8 --frames 1 \
    --output "$out/$name" --quiet "$@" >> "$out/$name.log"
}
run 1 one_a --t-end 0.4
run 1 one_b --t-end 0.4
run 2 two_a --t-end 0.4
run 2 two_b --t-end 0.4
run 1 restarted --t-end 0.2
run 1 restarted --t-end 0.4 --restart "$out/restarted/final.ckpt"

# 1 and 2: the same thread count gives the same bytes: the series, the checkpoint (particles with
# their contact history, the gas, the measurements) and the last frames.
for f in series.csv final.ckpt particles_000001.vtp gas_000001.vti; do
  cmp -s "$out/one_a/$f" "$out/one_b/$f" || { echo "FAIL: two 1-thread runs differ in $f"; exit 1; }
  cmp -s "$out/two_a/$f" "$out/two_b/$f" || { echo "FAIL: two 2-thread runs differ in $f"; exit 1; }
done

# 3: one against two threads. The OpenMP reductions of the gas's conjugate-gradient dot products
# add per-thread partial sums, so the iterates round differently and each solve stops at a
# slightly different point inside its tolerance: the pressure and momentum solves stop at 1e-8
# relative residual (--gas-tolerance 1e-8 here; the scene's default is 1e-6), which bounds how far
# ΔP can move; measured: ≤ 5e-12 relative over this window, 6.5e-12 over t~ = 0-1 and 1.2e-11
# over t~ = 0-30 (seed 1). The particles feel the gas through the drag only, so over so short a
# window their counts are the same (measured: the same up to t~ = 79.5); over long windows the contacts of the cake amplify the difference
# until only the statistics agree (the clogging instant t~ = 100.7 against 96.7;
# docs/architecture.md, "Reproducibility").
if cmp -s "$out/one_a/final.ckpt" "$out/two_a/final.ckpt"; then
  echo "FAIL: 1 and 2 threads now give the same checkpoint bytes: say so in docs/architecture.md" \
       "(Reproducibility) and compare them byte for byte here"
  exit 1
fi
awk -F, -v rel=1e-8 -v abs_share=1e-8 '
  function fail(msg) { print "FAIL: 1 against 2 threads, row " FNR ": " msg; bad = 1 }
  /^#/ || $1 == "time_s" { next }
  FNR == NR { for (k = 1; k <= NF; ++k) one[FNR, k] = $k; rows++; next }
  {
    n2++
    # time, counts (deposited ... in_domain) and the fluid step: exactly equal
    for (k = 1; k <= 10; ++k)
      if (k != 3 && k != 4 && one[FNR, k] != $k) fail("column " k ": " one[FNR, k] " against " $k)
    # k/k0 and dP: within rel of each other
    for (k = 3; k <= 4; ++k) {
      d = one[FNR, k] - $k; if (d < 0) d = -d
      s = $k < 0 ? -$k : $k
      if (d > rel * s) fail("column " k ": " one[FNR, k] " against " $k " (more than " rel " apart)")
    }
    # drag shares (fractions of the total drag, near 0 for the free particles): within abs_share
    for (k = 11; k <= 13; ++k) {
      d = one[FNR, k] - $k; if (d < 0) d = -d
      if (d > abs_share) fail("column " k ": " one[FNR, k] " against " $k)
    }
  }
  END {
    if (n2 != rows || rows < 9) { print "FAIL: " rows " and " n2 " rows (9 expected)"; bad = 1 }
    exit bad
  }
' "$out/one_a/series.csv" "$out/two_a/series.csv"
# 4: the restart continues the straight run bit for bit (series rows come every fluid step, so both
# series have the same rows; the frames differ by design: the first run wrote one at t~ = 0.2).
cmp -s "$out/one_a/series.csv" "$out/restarted/series.csv" ||
  { echo "FAIL: the restarted run's series differs from the straight run's:";
    diff "$out/one_a/series.csv" "$out/restarted/series.csv" | head -6; exit 1; }
echo "clog_clogging thread reproducibility test passed"
