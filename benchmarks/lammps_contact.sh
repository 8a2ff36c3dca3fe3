#!/usr/bin/env bash
# LAMMPS reference for benchmarks/contact_cake.cpp: the same dense adhesive cake (identical atoms,
# read from the data file that clog_bench_contact --write-data writes), time step, skin and box,
# with `pair_style granular` set up as the closest equivalent of libclog's contact laws.
#
#   bash benchmarks/lammps_contact.sh [--bench PATH] [--n "10000 100000"] [--out DIR] [--lmp PATH]
#                                     [--threads "1 2"] [--wait-idle S]
#
#   --bench  clog_bench_contact, used to write the data files (default: build/bin/ in the repo)
# Writes DIR/lammps_contact.csv (same columns as contact_cake.csv, code=lammps) and keeps the
# LAMMPS inputs, data files and logs in DIR/lammps/.
#
# Steps: the same as libclog's (warm-up max(10, S/5), then S = max(100, 2 floor(2e6/N)) steps in
# 5 runs of S/5); the rate is N x steps / "Loop time" of a run, the median over the 5 runs
# (LAMMPS's loop time excludes the setup of each run, as libclog's timing excludes set-up).
# contact_share = the "Pair" row (avg over ranks) / loop time; contacts_per_particle from
# `compute contact/atom` (overlapping pairs, i.e. it misses JKR necks stretched to delta < 0).
#
# Mapping of libclog's ContactLaws/Material (Table I) onto pair granular (LAMMPS 29 Sep 2021):
#   pair_coeff * * jkr E e' nu gamma damping tsuji tangential mindlin NULL 1.0 mu
#                  rolling sds k_roll 0.0 mu_roll twisting marshall
#   * jkr E = 2e8, nu = 0.33: LAMMPS mixes E* = E / (2 (1 - nu^2)), as libclog's combine();
#     gamma = 10e-3: the same JKR convention (pull-off 3 pi gamma R, delta_C break), so the normal
#     elastic force is the same (LAMMPS solves a(delta) in closed form, libclog by Newton).
#   * damping tsuji: LAMMPS eta_n = alpha(e) sqrt(m* k_n); libclog alpha(e) sqrt(2 m* k_n) (see
#     include/clog/contact/damping.hpp). Same eta_n with e' such that alpha(e') = sqrt(2) alpha(e):
#     e' = 0.6012 for e = 0.7 (computed below). Tangential dashpot eta_t = 1.0 x eta_n in both.
#   * tangential mindlin NULL: k_t = 8 G* a with 1/G* = 2 (2 - nu)(1 + nu)/E x 2, as libclog;
#     critical force mu |F_ne + 2 F_C| in both, mu = 0.3.
#   * rolling sds: libclog's rolling torque is 4 F_C a_hat^{3/2} (n x xi_R) with |xi_R| <= theta R
#     (no dashpot); LAMMPS's is R (n x k_roll xi) with |k_roll xi| <= mu_roll |F_ne + 2 F_C|.
#     At the JKR zero-load point (a_hat = 1, F_ne = 0): k_roll = 4 F_C / R = 12 pi gamma
#     = 0.377 N/m, gamma_roll = 0, mu_roll = 2 theta = 0.02. (LAMMPS's stiffness does not follow
#     a_hat^{3/2} and its limit is on the force, not on the displacement.)
#   * twisting marshall: the same k = k_t a^2 / 2, eta = eta_t a^2 / 2; the limit is
#     (2/3) a mu |F_ne + 2 F_C| in LAMMPS against (3 pi / 16) a mu |F_ne + 2 F_C| in libclog.
#   * torques act at r_i - delta/2 from the centre in LAMMPS, at r_i in libclog.
#   Everything else: fix nve/sphere (velocity Verlet), `neighbor <skin> bin` with the skin from
#   the data file (0.2 r), `neigh_modify every 1 delay 0 check yes`, newton on, LAMMPS's default
#   atom sort (every 1000 steps); `comm_modify vel yes`.
# --wait-idle S: before each configuration wait (at most S s) until the CPUs have been < 10 % busy
# for 2 s in a row. Threads: the Debian LAMMPS has no OPENMP package; then "threads" are MPI
# ranks (mpirun -np), domain decomposition with ghost atoms.
set -euo pipefail
# shellcheck source-path=SCRIPTDIR source=common.sh
source "$(dirname "$0")/common.sh"

bench="$src_dir/build/bin/clog_bench_contact"
sizes="10000 100000"
out="$bench_dir/results"
lmp=${LMP:-lmp}
threads="1 2"
wait_max=0
while (($#)); do
  case $1 in
    --bench) bench=$2; shift 2 ;;
    --n) sizes=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --lmp) lmp=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --wait-idle) wait_max=$2; shift 2 ;;
    -h|--help) print_help ;;
    *) unknown_argument "$1" ;;
  esac
done

probe_lammps
if [[ ! -x $bench ]]; then
  echo "lammps_contact.sh: $bench not built (cmake --build build --target clog_bench_contact)" >&2
  exit 1
fi
mkdir -p "$out/lammps"
csv="$out/lammps_contact.csv"

# Material (Table I, clog::contact::Material defaults) and the mapped coefficients.
E=2e8 nu=0.33 e=0.7 mu=0.3 gamma=10e-3 theta=0.01
# e' with alpha(e') = sqrt(2) alpha(e), alpha the Tsuji fit (decreasing on (0, 1]); bisection.
e_tsuji=$(awk -v e="$e" 'function alpha(x) {
    return 1.2728 - 4.2783*x + 11.087*x^2 - 22.348*x^3 + 27.467*x^4 - 18.022*x^5 + 4.8218*x^6 }
  BEGIN { t = sqrt(2) * alpha(e); lo = 1e-3; hi = e
    for (k = 0; k < 100; k++) { m = 0.5 * (lo + hi); if (alpha(m) > t) lo = m; else hi = m }
    printf "%.6f", 0.5 * (lo + hi) }')
k_roll=$(awk -v g="$gamma" 'BEGIN { printf "%.6g", 12 * atan2(0, -1) * g }')
mu_roll=$(awk -v t="$theta" 'BEGIN { printf "%.6g", 2 * t }')
pair_coeff="pair_coeff * * jkr $E $e_tsuji $nu $gamma damping tsuji tangential mindlin NULL 1.0 $mu rolling sds $k_roll 0.0 $mu_roll twisting marshall"

{
  echo "# machine=$(machine_description), threads=${threads// /;} as $parallel_mode, commit=$(commit_id), lammps=$lammps_version, load=$(load_average), $pair_coeff"
  echo "code,n,phi,threads,steps,seconds,particle_steps_per_s,contacts_per_particle,coordination,neighbor_builds,contact_share,kinetic_energy"
} >"$csv"

echo "$pair_coeff"
printf '%8s %3s %6s %10s %14s %9s %7s %7s %8s\n' n thr steps seconds particle-st/s ns/p-step cont/p builds contact%
for n in $sizes; do
  data="$out/lammps/cake_n$n.data"
  "$bench" --n "$n" --write-data "$data" --data-only >/dev/null
  dt=$(sed -n '1s/.* dt=\([^ ]*\).*/\1/p' "$data")
  skin=$(sed -n '1s/.* skin=\([^ ]*\).*/\1/p' "$data")
  phi=$(sed -n '1s/.* phi=\([^ ]*\).*/\1/p' "$data" | awk '{ printf "%g", $1 }')
  steps=$(awk -v n="$n" 'BEGIN { s = 2 * int(2e6 / n); print (s > 100 ? s : 100) }')
  warmup=$(awk -v s="$steps" 'BEGIN { w = int(s / 5); print (w > 10 ? w : 10) }')
  chunk=$((steps / 5))
  for t in $threads; do
    if ! cmd=$(launcher "$t"); then continue; fi
    tag="n${n}_t$t"
    input="$out/lammps/in.contact_$tag"
    {
      echo "# generated by benchmarks/lammps_contact.sh"
      echo "units si"
      echo "atom_style sphere"
      echo "boundary p p p"
      echo "comm_modify vel yes"
      echo "read_data $data"
      echo "pair_style granular"
      echo "$pair_coeff"
      echo "neighbor $skin bin"
      echo "neigh_modify every 1 delay 0 check yes"
      echo "fix 1 all nve/sphere"
      echo "timestep $dt"
      echo "compute contacts all contact/atom"
      echo "compute ncontacts all reduce sum c_contacts"
      echo "thermo_style custom step ke c_ncontacts"
      echo "thermo 0"
      echo "run $warmup"
      for ((c = 0; c < 5; c++)); do echo "run $chunk"; done
    } >"$input"
    ((wait_max > 0)) && wait_idle "$wait_max"
    log="$out/lammps/log.contact_$tag"
    # shellcheck disable=SC2086  # $cmd is a command line
    OMP_NUM_THREADS=1 $cmd -in "$input" -log "$log" -echo none -screen none
    # Per run: loop time, Pair avg (field 3 of "Pair | min | avg | ..."), neighbour builds; the
    # first run is the warm-up. Then the last thermo line: step, ke, 2 x contacts.
    awk -v n="$n" -v t="$t" -v phi="$phi" -v steps="$chunk" -v csv="$csv" -v total_steps="$steps" '
      /^Loop time of / { loop[++runs] = $4 }
      $1 == "Pair" && $2 == "|" { split($0, f, "|"); gsub(/ /, "", f[3]); pair[runs] = f[3] }
      /^Neighbor list builds = / { builds[runs] = $5 }
      /^ *[0-9]+ +[-0-9.eE+]+ +[-0-9.eE+]+ *$/ { ke = $2; ncont = $3 }
      END {
        if (runs != 6) { print "lammps_contact.sh: expected 6 runs in the log" > "/dev/stderr"; exit 1 }
        m = 0; secs = 0; ps = 0; nb = 0
        for (r = 2; r <= runs; r++) { rate[++m] = n * steps / loop[r]; secs += loop[r]; ps += pair[r]; nb += builds[r] }
        for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (rate[j] < rate[i]) { x = rate[i]; rate[i] = rate[j]; rate[j] = x }
        med = rate[(m + 1) / 2]
        cpp = ncont / 2 / n
        printf "lammps,%d,%s,%d,%d,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g\n", n, phi, t, total_steps, secs, med, cpp, 2 * cpp, nb, ps / secs, ke >> csv
        printf "%8d %3d %6d %10.3f %14.4g %9.1f %7.3f %7d %7.1f%%\n", n, t, total_steps, secs, med, 1e9 / med, cpp, nb, 100 * ps / secs
      }' "$log"
  done
done
echo "wrote $csv"
