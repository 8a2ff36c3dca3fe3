/// @file
/// Benchmark of the contact effect in a dense adhesive cake: particle-steps per second of
/// clog::Simulation::step() with a clog::contact::ContactEffect (all laws on), compared with LAMMPS's
/// `pair_style granular` (jkr, tsuji damping, mindlin, rolling sds, twisting marshall) by
/// benchmarks/lammps_contact.sh, which starts LAMMPS from the identical configuration (this program
/// writes it as a LAMMPS data file with --write-data).
///
/// Configuration (kept identical in lammps_contact.sh):
///   * N spheres of radius r = 1 um, density 2500 kg/m^3, the paper's Table I material
///     (clog::contact::Material defaults: E = 2e8 Pa, nu = 0.33, e = 0.7, friction 0.3,
///     gamma = 10 mJ/m^2, rolling angle 0.01 rad), all contact laws (ContactLaws defaults);
///   * a random dense packing (benchmarks/random_packing.hpp): N centres at random, radii uniform
///     in r (1 +- 0.05), a periodic cube for volume fraction phi = 0.66, relaxed by 400 sweeps
///     of overlap removal: a random cake under load with a mean overlap of ~2 % of the diameter
///     (the JKR equilibrium overlap is ~0.2 %), ~3.35 contacts per particle once the contact
///     model acts (coordination ~6.7); in cell order; fixed seed; all at rest;
///   * fully periodic cube;
///   * time step = ContactEffect::collision_time(r, rho) / 20 with max_impact_speed = 0.1 m/s
///     (the limit is the time to cross the adhesive neck's range delta_C at that speed);
///   * neighbour skin 0.2 r (libclog's default), re-sort every 10 builds (the default).
///
/// For every N and thread count (omp_set_num_threads), a fresh Simulation from the same
/// configuration: `warmup` steps, then `steps` timed steps in 5 chunks; the rate is N x steps of a
/// chunk / its wall time, the median over chunks. Also reported: contacts per particle (pair
/// contacts / N after the run; the coordination number is twice that), the number of neighbour
/// builds during the timed steps, the share of the step spent in the contact effect and the
/// translational kinetic energy at the end (compared with LAMMPS's `ke`: same dynamics?).
///
/// Usage: clog_bench_contact [--n 10000,100000] [--out DIR] [--threads 1,2] [--steps S]
///                           [--warmup W] [--wait-idle S] [--write-data FILE] [--data-only]
/// Writes DIR/contact_cake.csv and prints a table. --write-data FILE: write the initial
/// configuration of each N as a LAMMPS data file (atom_style sphere); "{n}" in FILE is replaced by
/// N (needed when several N are given). --data-only: write the data files and exit.
/// --wait-idle S: before each configuration, wait (at most S seconds) until the machine's CPUs
/// have been < 10 % busy for 2 s in a row.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/contact/contact_effect.hpp"
#include "clog/core/domain.hpp"
#include "clog/core/rng.hpp"
#include "clog/core/simulation.hpp"

#include "bench_common.hpp"
#include "random_packing.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;

constexpr double radius = 1e-6;       // m
constexpr double density = 2500.0;    // kg/m^3
constexpr double phi = 0.66;          // volume fraction of the random packing (jammed: > 0.64)
constexpr double polydispersity = 0.05;  // radii uniform in r (1 +- 0.05)
constexpr int packing_sweeps = 400;   // overlap-removal sweeps of the packing
constexpr double max_impact_speed = 0.1;  // m/s
constexpr double safety_factor = 20.0;
constexpr double skin = 0.2 * radius;
constexpr int chunks = 5;

struct Options {
  std::vector<std::size_t> sizes = {10'000, 100'000};
  std::string out = ".";
  std::vector<int> threads = {1, 2};
  int steps = 0;   // 0: automatic (2e6 particle-steps at least, 100 steps at least)
  int warmup = 0;  // 0: automatic (steps / 5)
  int wait_idle = 0;
  std::string write_data;
  bool data_only = false;
};

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_contact", "The contact effect in a dense adhesive cake: particle-steps per "
                                                  "second against N and threads (compared with LAMMPS by run_contact.sh).");
  std::vector<double> sizes(o.sizes.begin(), o.sizes.end());
  cli.add("--n", sizes, "cake sizes (particles)").range(8, 1e8);
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  cli.add("--threads", o.threads, "thread counts").range(1, 1024);
  cli.add("--steps", o.steps, "timed steps (0: at least 2e6 particle-steps and 100 steps)").range(0, 1e9);
  cli.add("--warmup", o.warmup, "untimed steps first (0: steps / 5)").range(0, 1e9);
  cli.add("--write-data", o.write_data, "write the cake as a LAMMPS data file ({n}: the size)").metavar("FILE");
  cli.flag("--data-only", o.data_only, "only write the data files, time nothing");
  clog::bench::parse_or_exit(cli, argc, argv);
  o.sizes.clear();
  for (double n : sizes) o.sizes.push_back(static_cast<std::size_t>(n));
  return o;
}

/// Lattice dimensions for N sites: nx x ny x nz = N with the sides as equal as possible.
/// The random packing for N spheres, made once per N and reused by every run.
const clog::bench::Packing& packing(std::size_t n) {
  static std::map<std::size_t, clog::bench::Packing> made;
  auto it = made.find(n);
  if (it == made.end())
    it = made.emplace(n, clog::bench::random_dense_packing(n, radius, polydispersity, phi,
                                                           20240601u + n, packing_sweeps)).first;
  return it->second;
}

clog::contact::ContactParams contact_params() {
  clog::contact::ContactParams p;  // Table I material for particles and walls, all laws
  p.max_impact_speed = max_impact_speed;
  p.safety_factor = safety_factor;
  return p;
}

double time_step() {
  const clog::contact::ContactEffect probe(contact_params());
  // The smallest sphere of the packing has the shortest collision time.
  return probe.collision_time(radius * (1.0 - polydispersity), density) / safety_factor;
}

clog::Domain make_domain(std::size_t n) {
  return clog::Domain(Vec3::Zero(), Vec3::Constant(packing(n).box), {true, true, true});
}

/// The cake: a fresh Simulation with the random packing, at rest, and the contact effect.
std::unique_ptr<clog::Simulation> make_cake(std::size_t n, clog::contact::ContactEffect** effect) {
  const auto& pack = packing(n);
  auto sim = std::make_unique<clog::Simulation>(
      make_domain(n), clog::SimulationParams{.time_step = time_step(), .neighbor_skin = skin,
                                             .sort_every_builds = 10});
  for (std::size_t i = 0; i < n; ++i)
    sim->add_particle({.position = pack.position[i], .radius = pack.radius[i], .density = density});
  auto& e = sim->add_effect<clog::contact::ContactEffect>(contact_params());
  if (effect) *effect = &e;
  return sim;
}

std::string data_path(const std::string& pattern, std::size_t n) {
  std::string p = pattern;
  if (const auto at = p.find("{n}"); at != std::string::npos) p.replace(at, 3, std::to_string(n));
  return p;
}

/// The initial configuration as a LAMMPS data file (atom_style sphere: id type diameter density
/// x y z). The first line carries the parameters lammps_contact.sh reads (dt, skin).
bool write_data(const std::string& path, std::size_t n) {
  const auto sim = make_cake(n, nullptr);
  const auto& d = sim->domain();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f,
               "# libclog contact cake (benchmarks/contact_cake.cpp): n=%zu phi=%.17g dt=%.17g "
               "skin=%.17g radius=%.17g density=%.17g\n\n",
               n, phi, sim->time_step(), skin, radius, density);
  std::fprintf(f, "%zu atoms\n1 atom types\n\n", n);
  std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", d.lo()[0],
               d.hi()[0], d.lo()[1], d.hi()[1], d.lo()[2], d.hi()[2]);
  std::fprintf(f, "Atoms # sphere\n\n");
  const auto& p = sim->particles();
  const auto x = p.position();
  const auto r = p.radius();
  const auto id = p.id();
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(f, "%llu 1 %.17g %.17g %.17g %.17g %.17g\n",
                 static_cast<unsigned long long>(id[i] + 1), 2.0 * r[i], density, x[i][0],
                 x[i][1], x[i][2]);
  return std::fclose(f) == 0;
}

/// Translational kinetic energy, J (LAMMPS's thermo `ke` in units si: a check that both codes
/// run the same dynamics, not only the same amount of work).
double kinetic_energy(const clog::ParticleStore& p) {
  double e = 0.0;
  const auto v = p.velocity();
  const auto m = p.mass();
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * m[i] * v[i].squaredNorm();
  return e;
}

double timer_seconds(const clog::TimerTable& t, const std::string& prefix) {
  double s = 0.0;
  for (const auto& e : t.entries())
    if (e.name.rfind(prefix, 0) == 0) s += e.seconds;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  if (!opt.write_data.empty()) {
    if (opt.sizes.size() > 1 && opt.write_data.find("{n}") == std::string::npos) {
      std::cerr << "--write-data: with several N the file name needs \"{n}\"\n";
      return 2;
    }
    for (const std::size_t n : opt.sizes) {
      const std::string path = data_path(opt.write_data, n);
      if (!write_data(path, n)) {
        std::cerr << "cannot write " << path << "\n";
        return 1;
      }
      std::printf("wrote %s\n", path.c_str());
    }
    if (opt.data_only) return 0;
  }

  const auto csv_path = std::filesystem::path(opt.out) / "contact_cake.csv";
  std::ofstream csv = clog::bench::open_csv(csv_path);
  if (!csv) return 1;
  const double dt = time_step();
  csv << clog::bench::csv_header(clog::bench::join_threads(opt.threads)) << ", dt=" << dt << "\n";
  csv << "code,n,phi,threads,steps,seconds,particle_steps_per_s,contacts_per_particle,"
         "coordination,neighbor_builds,contact_share,kinetic_energy\n";

  std::printf("time step %.4g s (collision time / %g at %g m/s)\n", dt, safety_factor,
              max_impact_speed);
  std::printf("%8s %3s %6s %10s %14s %9s %7s %7s %8s\n", "n", "thr", "steps", "seconds",
              "particle-st/s", "ns/p-step", "cont/p", "builds", "contact%");
  for (const std::size_t n : opt.sizes) {
    const long steps = opt.steps > 0 ? opt.steps : std::max(100L, long(2e6 / double(n)) * 2);
    const long warmup = opt.warmup > 0 ? opt.warmup : std::max(10L, steps / 5);
    for (const int nthreads : opt.threads) {
      clog::bench::wait_idle_or_warn(opt.wait_idle);
      omp_set_num_threads(nthreads);
      clog::contact::ContactEffect* effect = nullptr;
      auto sim = make_cake(n, &effect);
      for (long s = 0; s < warmup; ++s) sim->step();
      const std::uint64_t builds0 = sim->neighbors()->build_count();
      const double contact0 = timer_seconds(sim->timers(), "contact");
      const double total0 = sim->timers().total_seconds();
      std::vector<double> rates;
      double seconds = 0.0;
      for (int c = 0; c < chunks; ++c) {
        const long m = steps / chunks + (c < steps % chunks ? 1 : 0);
        const auto t0 = Clock::now();
        for (long s = 0; s < m; ++s) sim->step();
        const double t = std::chrono::duration<double>(Clock::now() - t0).count();
        seconds += t;
        rates.push_back(double(n) * double(m) / t);
      }
      const double rate = clog::bench::median(rates);
      const double contacts = double(effect->pair_contacts()) / double(n);
      const auto builds = sim->neighbors()->build_count() - builds0;
      const double share = (timer_seconds(sim->timers(), "contact") - contact0) /
                           (sim->timers().total_seconds() - total0);
      csv << "libclog," << n << "," << phi << "," << nthreads << "," << steps << "," << seconds
          << "," << rate << "," << contacts << "," << 2.0 * contacts << "," << builds << ","
          << share << "," << kinetic_energy(sim->particles()) << "\n"
          << std::flush;
      std::printf("%8zu %3d %6ld %10.3f %14.4g %9.1f %7.3f %7llu %7.1f%%\n", n, nthreads, steps,
                  seconds, rate, 1e9 / rate, contacts, static_cast<unsigned long long>(builds),
                  100.0 * share);
      std::fflush(stdout);
    }
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
