#!/usr/bin/env bash
# Smoke test of clog_clogging, run by ctest (examples/08_clogging/CMakeLists.txt): a tiny run of the
# full scene on a coarse gas grid, then a restart from its checkpoint. Checks that every output
# exists, that k/k0 is finite and ≈ 1 while only a few particles are in the pore, and that bad
# command-line input is refused with a message naming the option.
# A snapshot of the run's state (N_dep = 0) is measured by clog_capture (example 06) as the paper's
# capture efficiency on the run's own gas and deposit.
#   bash smoke_test.sh <path to clog_clogging> <scratch folder> <path to clog_capture>
set -euo pipefail
exe=$1
out=$2
capture=$3
rm -rf "$out"
mkdir -p "$out"
"$exe" --t-end 0.1 --grid-spacing 5 --fluid-step 0.05 --frames 2 --snapshots 0 --output "$out/run" --quiet > "$out/run.log"
for f in particles.pvd gas.pvd series.csv final.ckpt snapshot_ndep_0.gas snapshot_ndep_0_deposit.csv; do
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
grep -q "^time_s,.*,passed_constriction,passed_outlet," "$out/run/series.csv" || { echo "FAIL: series columns"; exit 1; }
# The capture efficiency on the run's own gas (a 3 x 2 release grid; the clean pore captures at
# most the seam row: eta in {0, 1/3}).
"$capture" --gas-state "$out/run/snapshot_ndep_0.gas" --deposit "$out/run/snapshot_ndep_0_deposit.csv" \
  --grid-spacing 5 --grid 3 2 --kappa 0 --threads 1 > "$out/capture.log"
grep -q "the run's own" "$out/capture.log" || { echo "FAIL: capture did not read the run's gas"; exit 1; }
awk '$1 == "0.000" { found = 1; if ($4 != "0.0000" && $4 != "0.3333") { print "FAIL: eta = " $4; exit 1 } }
     END { if (!found) { print "FAIL: no eta row"; exit 1 } }' "$out/capture.log"
# Restart from the checkpoint and continue: the series, its rows and the measurements are those of
# a straight run to the same end (bit for bit: the checkpoint holds everything the next step reads,
# the sub-stepped set and the particles at rest included, and both runs take fluid steps of 5e-6 s).
"$exe" --t-end 0.15 --grid-spacing 5 --fluid-step 0.05 --frames 2 --output "$out/run" --restart "$out/run/final.ckpt" --quiet \
  > "$out/restart.log"
grep -q "restarted from" "$out/restart.log" || { echo "FAIL: restart"; exit 1; }
"$exe" --t-end 0.15 --grid-spacing 5 --fluid-step 0.05 --frames 2 --output "$out/straight" --quiet > "$out/straight.log"
diff <(grep -v '^#' "$out/run/series.csv") <(grep -v '^#' "$out/straight/series.csv") > /dev/null ||
  { echo "FAIL: the restarted series differs from the straight run's"; exit 1; }
diff <(grep "injected" "$out/restart.log") <(grep "injected" "$out/straight.log") > /dev/null ||
  { echo "FAIL: the restarted summary differs from the straight run's"; exit 1; }
grep -c 'DataSet' "$out/run/gas.pvd" | grep -q '^[3-9]' || { echo "FAIL: the gas series did not continue"; exit 1; }
# A folder holding another run is refused, and replaced with --overwrite.
if "$exe" --t-end 0.1 --grid-spacing 5 --fluid-step 0.05 --seed 2 --output "$out/run" --quiet 2> "$out/err.txt" > /dev/null; then
  echo "FAIL: accepted a folder holding another run"; exit 1
fi
grep -q "holds another run" "$out/err.txt" || { echo "FAIL: message for another run's folder"; cat "$out/err.txt"; exit 1; }
"$exe" --t-end 0.1 --grid-spacing 5 --seed 2 --output "$out/run" --overwrite --quiet > /dev/null
grep -q "seed = 2" "$out/run/run.txt" || { echo "FAIL: --overwrite"; exit 1; }
# SIGINT: the run finishes its step, writes the checkpoint and says how to resume (exit 130); the
# resumed run completes.
# (A run far longer than the wait, so that the signal always finds it running.)
"$exe" --t-end 1000 --grid-spacing 5 --frames 2 --output "$out/stopped" --quiet > /dev/null 2> "$out/stop.txt" &
pid=$!
for _ in $(seq 100); do [[ -s "$out/stopped/series.csv" ]] && break; sleep 0.1; done
sleep 0.5
kill -INT $pid
rc=0; wait $pid || rc=$?
[[ $rc == 130 ]] || { echo "FAIL: SIGINT gave exit status $rc"; cat "$out/stop.txt"; exit 1; }
grep -q "resume with" "$out/stop.txt" && [[ -s "$out/stopped/final.ckpt" ]] || { echo "FAIL: no checkpoint on SIGINT"; exit 1; }
stopped_at=$(sed -n 's/.*at t~ = \([0-9.]*\).*/\1/p' "$out/stop.txt")
"$exe" --t-end "$(awk -v t="$stopped_at" 'BEGIN { print t + 0.1 }')" --grid-spacing 5 --frames 2 \
  --output "$out/stopped" --restart "$out/stopped/final.ckpt" --quiet > "$out/resumed.log"
grep -q "k/k0 = " "$out/resumed.log" || { echo "FAIL: the resumed run did not finish"; exit 1; }
# Bad input: refused, naming the option and the valid range.
for bad in "--t-end -1" "--grid-spacing 3" "--frames 0" "--kappa-q x" "--volume-fraction 0.5" "--snapshots 1,x" \
           "--clog-window 0" "--particle-radius 20" "--adhesion-parameter 0.5" "--stepping fast" "--fluid-step 5" \
           "--rest-speed 0" "--particle-step 0.5"; do
  if "$exe" $bad --output "$out/bad" 2> "$out/err.txt"; then echo "FAIL: accepted $bad"; exit 1; fi
  grep -q -- "${bad%% *}" "$out/err.txt" || { echo "FAIL: message for $bad does not name the option:"; cat "$out/err.txt"; exit 1; }
done
[[ ! -e "$out/bad" ]] || { echo "FAIL: a refused run wrote output"; exit 1; }
echo "clog_clogging smoke test passed"
