#!/usr/bin/env bash
# Every tool as a new user would try it, with bad and extreme input (issue 15, items 1, 2, 5, 6,
# 8, 9, 13-18): each bad command must exit non-zero, quickly, with a message that names the
# option (or file, line and column) and the valid range; --help must work everywhere.
# Run by ctest (examples/CMakeLists.txt):  bash input_errors_test.sh <bin dir> <scratch dir>
set -uo pipefail
bin=$1
dir=$2
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# refuse "<text the message must hold>" tool args...: exit code 1, the text on stderr, < 10 s.
refuse() {
  local want=$1 tool=$2
  shift 2
  local start=$SECONDS
  if timeout 10 "$bin/$tool" "$@" > out.txt 2> err.txt; then
    fail "$tool $* was accepted"
  elif ! grep -qF -- "$want" err.txt; then
    fail "$tool $*: the message does not say '$want':"; cat err.txt
  fi
  (( SECONDS - start < 10 )) || fail "$tool $* took $((SECONDS - start)) s to refuse"
}
accept() {
  local tool=$1
  shift
  timeout 60 "$bin/$tool" "$@" > out.txt 2> err.txt || { fail "$tool $* was refused:"; cat err.txt; }
}

# --- every tool: --help exits 0 with the usage and its options -----------------------------------
for tool in clog_frozen_capture clog_collision clog_field clog_drag clog_voronoi clog_capture \
            clog_cylinder_array clog_clogging clog_fixed_bed; do
  "$bin/$tool" --help > out.txt 2> err.txt || fail "$tool --help exited non-zero"
  grep -q "usage: $tool" out.txt || fail "$tool --help prints no usage line"
  refuse "unknown option '--no-such-option'" "$tool" --no-such-option
done

# The benchmarks, where they are built, read the same command line.
for bench in "$bin"/clog_bench_*; do
  [[ -x $bench ]] || continue
  "$bench" --help > out.txt 2> err.txt || fail "$(basename "$bench") --help exited non-zero"
  "$bench" --no-such-option > out.txt 2> err.txt && fail "$(basename "$bench") accepted an unknown option"
  grep -qF "unknown option '--no-such-option'" err.txt || fail "$(basename "$bench"): no clear message for an unknown option"
done

# --- clog_field: CSV cells, columns, finiteness, ranges, accuracy, cost --------------------------
printf 'x,y,z,q\n0,0,0,1e-15\n1e-6,0,0,-1e-15\n' > ok.csv
printf ' x , y ,z,q\r\n0,0,0,1e-15\r\n1e-6,0,0,-1e-15\r\n' > crlf.csv
printf 'x,y,z,q\n0,0,0,1e-15x\n' > junk.csv
printf 'x,y,z,q\n0,nan,0,1e-15\n' > nan.csv
printf 'x,y,z,q\n1e300,0,0,1e-15\n0,0,0,1e-15\n' > huge.csv
printf 'x,y,z,q,w\n0,0,0,1e-15,3\n' > extra.csv
printf 'x,y,z,q,q\n0,0,0,1e-15,1e-15\n' > twice.csv
printf 'x,y,z,q,r\n0,0,0,1e-15,-1e-6\n' > negative.csv
printf 'x,y,z,q\n0,0,abc,1e-15\n' > word.csv
accept clog_field --input ok.csv --output f.csv
accept clog_field --input crlf.csv --output g.csv
cmp -s f.csv g.csv || fail "clog_field: a CRLF, space-padded header gives another result"
refuse "junk.csv' line 2 (data row 1), column 4 'q': '1e-15x' is not a finite number" clog_field --input junk.csv --output o.csv
refuse "column 2 'y': 'nan' is not a finite number" clog_field --input nan.csv --output o.csv
refuse "column 2 'y': 'nan' is not a finite number" clog_field --input nan.csv --output o.csv --method pme --periodic xyz --box 1e-4 1e-4 1e-4
refuse "charge 0 has position x = 1e+300" clog_field --input huge.csv --output o.csv
refuse "unknown column 'w'" clog_field --input extra.csv --output o.csv
refuse "names column 'q' twice" clog_field --input twice.csv --output o.csv
refuse "column 5 'r': -1e-6 is out of range" clog_field --input negative.csv --output o.csv
refuse "column 3 'z': 'abc' is not a finite number" clog_field --input word.csv --output o.csv
refuse "option --box: needs 3 values" clog_field --input ok.csv --output o.csv --box 1 2
refuse "option --accuracy: 'abc' is not a number" clog_field --input ok.csv --output o.csv --accuracy abc
for a in 2 nan -1 1e-20; do
  for m in direct auto fmm; do refuse "option --accuracy" clog_field --input ok.csv --output o.csv --method $m --accuracy $a; done
done
refuse "needs --box" clog_field --input ok.csv --output o.csv --periodic xyz
# 4e5 charges: the direct sum would take over a minute; refused with the estimate, before any work.
awk 'BEGIN { print "x,y,z,q"; srand(1); for (i = 0; i < 400000; i++) printf "%.9g,%.9g,%.9g,1e-15\n", rand(), rand(), rand() }' > many.csv
refuse "would take about" clog_field --input many.csv --output o.csv --method direct
grep -qF -- "--allow-long" err.txt || fail "clog_field: the cost refusal does not name --allow-long"
[[ -e o.csv ]] && fail "a refused clog_field run left o.csv"

# --- clog_voronoi: coincident centres, a NaN fiber, a sphere larger than the box, bounds --------
printf 'x,y,z,r\r\n2e-6,5e-6,5e-6,1e-6\r\n7e-6,5e-6,5e-6,1e-6\r\n' > spheres.csv
printf 'x,y,z,r\n2e-6,5e-6,5e-6,1e-6\n7e-6,5e-6,5e-6,1e-6\n2e-6,5e-6,5e-6,1e-6\n' > twins.csv
printf 'x,y,z,r,q\n5e-6,5e-6,5e-6,6e-6,0\n' > big_sphere.csv
accept clog_voronoi --input spheres.csv --output phi.csv --box 0 1e-5 0 1e-5 0 1e-5
refuse "particles 0 and 2 have the same centre" clog_voronoi --input twins.csv --output phi.csv --box 0 1e-5 0 1e-5 0 1e-5
refuse "option --fiber: 'nan' is not a finite number" clog_voronoi --input spheres.csv --output phi.csv --fiber nan 0 1e-6
refuse "shortest edge" clog_voronoi --input big_sphere.csv --output phi.csv --box 0 1e-5 0 1e-5 0 1e-5
refuse "option --quadrature: 100000 is out of range (valid: an integer in [4, 256])" clog_voronoi --input spheres.csv --output phi.csv --quadrature 100000
refuse "option --quadrature: 'nan' is not a number" clog_voronoi --input spheres.csv --output phi.csv --quadrature nan
awk 'BEGIN { print "x,y,z,r"; for (i = 0; i < 20000; i++) printf "%.9g,%.9g,%.9g,1e-7\n", 1e-5 * (i % 100) / 100 + 5e-8, 1e-5 * int(i / 100) / 200 + 5e-8, 5e-6 }' > layer.csv
refuse "would take about" clog_voronoi --input layer.csv --output phi.csv --box 0 1e-5 0 1e-5 0 1e-5 --fiber 5e-6 5e-6 1e-6 --quadrature 256
refuse "option --box: axis x has max" clog_voronoi --input spheres.csv --output phi.csv --box 1 0 0 1 0 1

# --- clog_capture: threads, grid, deposit file; all before the 45 s gas solve --------------------
refuse "option --threads: 100000 is out of range" clog_capture --threads 100000
refuse "option --threads: -4 is out of range" clog_capture --threads -4
refuse "option --grid: 50000 is out of range" clog_capture --grid 50000 50000
refuse "option --grid: 'nan' is not a finite number" clog_capture --grid nan 3
refuse "option --grid: 2.7 is out of range" clog_capture --grid 2.7 3
refuse "junk.csv': the header has no column 'r'" clog_capture --deposit junk.csv
printf 'x,y,z,r\n1e-4,1e-5,1e-5,1e-6x\n' > bad_deposit.csv
refuse "bad_deposit.csv' line 2 (data row 1), column 4 'r'" clog_capture --deposit bad_deposit.csv
refuse "would take about" clog_capture --grid 1000 1000

# --- clog_collision: integers, sweeps, velocities ------------------------------------------------
refuse "option --sweep: N = 2.7 is out of range" clog_collision --sweep 0.1 1 2.7
refuse "option --sweep: 'nan' is not a finite number" clog_collision --sweep 0.1 1 nan
for v in 0 -1 nan; do refuse "option --velocity" clog_collision --velocity $v; done
refuse "give --velocity V" clog_collision --radius 1e-6

# --- clog_drag: nothing is silently 0 -------------------------------------------------------------
refuse "give --solid-fraction PHI and --reynolds RE" clog_drag
refuse "give --solid-fraction PHI and --reynolds RE" clog_drag --solid-fraction 0.1
refuse "option --closure: 'ergun' is not a valid choice" clog_drag --closure ergun --solid-fraction 0.1 --reynolds 1
accept clog_drag --solid-fraction 0.1 --reynolds 0.1

# --- examples 01, 07, 08: every option checked before the first expensive step -------------------
refuse "option --volume-fraction: -1 is out of range" clog_frozen_capture --volume-fraction -1 --output run01
[[ -e run01 ]] && fail "a refused clog_frozen_capture run left its folder"
refuse "option --frames: 'nan' is not a number" clog_frozen_capture --frames nan
refuse "option --cells-per-diameter: is required" clog_cylinder_array --solid-fraction 0.1
refuse "option --seed: '2.5' is not an integer" clog_clogging --seed 2.5 --output run08
refuse "option --snapshots: 'x' is not a number" clog_clogging --snapshots 500,x --output run08
refuse "option --t-end: given twice" clog_clogging --t-end 1 --t-end 2 --output run08
[[ -e run08 ]] && fail "a refused clog_clogging run left its folder"

(( failures == 0 )) || { echo "$failures failures"; exit 1; }
echo "input errors test passed"
