#!/usr/bin/env bash
# Smoke test of clog_clogging, run by ctest (examples/08_clogging/CMakeLists.txt): a tiny run of the
# full scene on a coarse gas grid, then a restart from its checkpoint. Checks that every output
# exists, that k/k0 is finite and ≈ 1 while only a few particles are in the pore, and that bad
# command-line input is refused with a message naming the option.
#   bash smoke_test.sh <path to clog_clogging> <scratch folder>
set -euo pipefail
exe=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
"$exe" --t-end 0.05 --grid-spacing 5 --frames 2 --output "$out/run" --quiet > "$out/run.log"
for f in particles.pvd gas.pvd series.csv final.ckpt; do
  [[ -s "$out/run/$f" ]] || { echo "FAIL: missing $out/run/$f"; exit 1; }
done
ls "$out"/run/particles_*.vtp "$out"/run/gas_*.vti > /dev/null
# k/k0 within 3% of 1: with a handful of particles in the pore the pressure drop can move only by
# their drag and the inlet's gas-flux change (each < 1% here); the unbalanced volume source of
# injected particles moved it by +80%/-70% for a step (tests/coupling, "Particles entering ...").
awk -F, '/^#/ || $1 == "time_s" { next }
         { n++; k = $3; if (k != k + 0 || k < 0.97 || k > 1.03) { print "FAIL: k/k0 = " k " at t~ = " $2; bad = 1 } }
         END { if (n < 2) { print "FAIL: " n " rows in series.csv"; bad = 1 }; exit bad }' "$out/run/series.csv"
grep -q "k/k0 = " "$out/run.log" || { echo "FAIL: no summary line"; exit 1; }
# Restart from the checkpoint and continue.
"$exe" --t-end 0.08 --grid-spacing 5 --frames 2 --output "$out/run" --restart "$out/run/final.ckpt" --quiet \
  > "$out/restart.log"
grep -q "restarted from" "$out/restart.log" || { echo "FAIL: restart"; exit 1; }
# Bad input: refused, naming the option and the valid range.
for bad in "--t-end -1" "--grid-spacing 3" "--frames 0" "--kappa-q x" "--volume-fraction 0.5"; do
  if "$exe" $bad --output "$out/bad" 2> "$out/err.txt"; then echo "FAIL: accepted $bad"; exit 1; fi
  grep -q -- "${bad%% *}" "$out/err.txt" || { echo "FAIL: message for $bad does not name the option:"; cat "$out/err.txt"; exit 1; }
done
[[ ! -e "$out/bad" ]] || { echo "FAIL: a refused run wrote output"; exit 1; }
echo "clog_clogging smoke test passed"
