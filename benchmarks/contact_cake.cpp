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
///   * a simple-cubic lattice of nx x ny x nz sites (25 x 20 x 20 for N = 1e4, 50 x 50 x 40 for
///     1e5), compressed to volume fraction phi = 0.55: lattice spacing s = 2r (pi / (6 phi))^{1/3},
///     so every sphere overlaps its 6 lattice neighbours by 2r - s (1.6 % of the diameter, about
///     7 times the JKR equilibrium overlap: a cake under load, coordination number 6, close to
///     the isostatic coordination of random close packing); each site jittered by a uniform
///     +-0.002 r per component (fixed seed) so that the forces do not cancel exactly; all at rest;
///   * fully periodic box nx s x ny s x nz s;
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

#include <sys/utsname.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <omp.h>

#include "clog/contact/contact_effect.hpp"
#include "clog/core/domain.hpp"
#include "clog/core/rng.hpp"
#include "clog/core/simulation.hpp"

#ifndef CLOG_SOURCE_DIR
#define CLOG_SOURCE_DIR "."
#endif

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;

constexpr double radius = 1e-6;       // m
constexpr double density = 2500.0;    // kg/m^3
constexpr double phi = 0.55;          // volume fraction of the compressed lattice
constexpr double jitter = 0.002;      // half-width of the uniform jitter, in radii
constexpr double max_impact_speed = 0.1;  // m/s
constexpr double safety_factor = 20.0;
constexpr double skin = 0.2 * radius;
constexpr int chunks = 5;

struct Options {
  std::vector<std::size_t> sizes = {10'000, 100'000};
  std::string out = ".";
  std::vector<int> threads = {1, 2};
  long steps = 0;   // 0: automatic (2e6 particle-steps at least, 100 steps at least)
  long warmup = 0;  // 0: automatic (steps / 5)
  int wait_idle = 0;
  std::string write_data;
  bool data_only = false;
};

[[noreturn]] void usage(const char* argv0, int rc) {
  std::cerr << "usage: " << argv0
            << " [--n 10000,100000] [--out DIR] [--threads 1,2] [--steps S] [--warmup W]"
               " [--wait-idle S] [--write-data FILE] [--data-only]\n";
  std::exit(rc);
}

std::vector<long> parse_list(const std::string& s) {
  std::vector<long> v;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) v.push_back(std::lround(std::stod(t)));
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) usage(argv[0], 2);
      return argv[++k];
    };
    if (a == "--n") {
      o.sizes.clear();
      for (long n : parse_list(value())) o.sizes.push_back(static_cast<std::size_t>(n));
    } else if (a == "--out") o.out = value();
    else if (a == "--steps") o.steps = std::stol(value());
    else if (a == "--warmup") o.warmup = std::stol(value());
    else if (a == "--wait-idle") o.wait_idle = std::stoi(value());
    else if (a == "--write-data") o.write_data = value();
    else if (a == "--data-only") o.data_only = true;
    else if (a == "--threads") {
      o.threads.clear();
      for (long t : parse_list(value())) o.threads.push_back(static_cast<int>(t));
    } else if (a == "-h" || a == "--help") usage(argv[0], 0);
    else usage(argv[0], 2);
  }
  return o;
}

std::string run_command(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    if (pclose(p) != 0) out.clear();
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string machine_description() {
  std::string host = "unknown";
  utsname u{};
  if (uname(&u) == 0) host = u.nodename;
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  return host + " " + cpu + " (" + std::to_string(omp_get_num_procs()) + " cores)";
}

std::string commit() {
  const std::string dir = CLOG_SOURCE_DIR;
  std::string c = run_command("git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null");
  if (c.empty()) return "unknown";
  if (!run_command("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null")
           .empty())
    c += "+dirty";
  return c;
}

/// Busy and total jiffies of all CPUs so far (/proc/stat), or {0, 0} if unreadable.
std::pair<long long, long long> cpu_jiffies() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long user = 0, nice = 0, sys = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
  if (!(stat >> cpu >> user >> nice >> sys >> idle >> iowait >> irq >> softirq)) return {0, 0};
  const long long busy = user + nice + sys + irq + softirq;
  return {busy, busy + idle + iowait};
}

/// Waits until the CPUs have been < 10 % busy for 2 consecutive seconds, at most max_s seconds;
/// returns false on time-out (the measurement then goes ahead on a busy machine).
bool wait_idle(int max_s) {
  int quiet = 0;
  for (int s = 0; s < max_s; ++s) {
    const auto a = cpu_jiffies();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto b = cpu_jiffies();
    const long long total = b.second - a.second;
    if (total <= 0) return true;  // no /proc/stat: nothing to wait for
    quiet = 10 * (b.first - a.first) < total ? quiet + 1 : 0;
    if (quiet >= 2) return true;
  }
  return false;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// Lattice dimensions for N sites: nx x ny x nz = N with the sides as equal as possible.
std::array<std::size_t, 3> lattice_shape(std::size_t n) {
  std::array<std::size_t, 3> best = {n, 1, 1};
  double best_score = 1e300;
  for (std::size_t a = 1; a * a * a <= n; ++a) {
    if (n % a) continue;
    for (std::size_t b = a; a * b * b <= n; ++b) {
      if ((n / a) % b) continue;
      const std::size_t c = n / a / b;
      const double score = double(c) / double(a);  // aspect ratio (c >= b >= a)
      if (score < best_score) best_score = score, best = {c, b, a};
    }
  }
  return best;
}

double lattice_spacing() { return 2.0 * radius * std::cbrt(std::numbers::pi / (6.0 * phi)); }

clog::contact::ContactParams contact_params() {
  clog::contact::ContactParams p;  // Table I material for particles and walls, all laws
  p.max_impact_speed = max_impact_speed;
  p.safety_factor = safety_factor;
  return p;
}

double time_step() {
  const clog::contact::ContactEffect probe(contact_params());
  return probe.collision_time(radius, density) / safety_factor;
}

clog::Domain make_domain(std::size_t n) {
  const auto shape = lattice_shape(n);
  const double s = lattice_spacing();
  return clog::Domain(Vec3::Zero(), Vec3(double(shape[0]) * s, double(shape[1]) * s, double(shape[2]) * s),
                      {true, true, true});
}

/// The cake: a fresh Simulation with the jittered, compressed lattice and the contact effect.
std::unique_ptr<clog::Simulation> make_cake(std::size_t n, clog::contact::ContactEffect** effect) {
  const auto shape = lattice_shape(n);
  const double s = lattice_spacing();
  auto sim = std::make_unique<clog::Simulation>(
      make_domain(n), clog::SimulationParams{.time_step = time_step(), .neighbor_skin = skin,
                                             .sort_every_builds = 10});
  clog::Rng rng(20240601u + n);
  for (std::size_t k = 0; k < shape[2]; ++k)
    for (std::size_t j = 0; j < shape[1]; ++j)
      for (std::size_t i = 0; i < shape[0]; ++i) {
        Vec3 x((double(i) + 0.5) * s, (double(j) + 0.5) * s, (double(k) + 0.5) * s);
        for (int a = 0; a < 3; ++a) x[a] += rng.uniform(-jitter, jitter) * radius;
        sim->add_particle({.position = x, .radius = radius, .density = density});
      }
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

  std::filesystem::create_directories(opt.out);
  const auto csv_path = std::filesystem::path(opt.out) / "contact_cake.csv";
  std::ofstream csv(csv_path);
  if (!csv) {
    std::cerr << "cannot write " << csv_path << "\n";
    return 1;
  }
  std::string thread_list;
  for (int t : opt.threads) {
    if (!thread_list.empty()) thread_list += ';';
    thread_list += std::to_string(t);
  }
  std::string load = "unknown";
  if (std::ifstream la("/proc/loadavg"); la) la >> load;
  const double dt = time_step();
  csv << "# machine=" << machine_description() << ", threads=" << thread_list
      << ", commit=" << commit() << ", load=" << load << ", dt=" << dt << "\n";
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
      if (opt.wait_idle > 0 && !wait_idle(opt.wait_idle))
        std::fprintf(stderr, "warning: machine still busy after %d s, measuring anyway\n",
                     opt.wait_idle);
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
      const double rate = median(rates);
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
