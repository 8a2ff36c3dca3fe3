/// @file
/// The price of accuracy: the effective coefficient of restitution of a binary impact
/// (clog::contact::simulate_impact, the full engine) against the time step, and what each step
/// size costs in wall time.
///
/// Cases (two equal spheres head-on, r = 1 um, density 2500 kg/m^3, Table I material, all laws):
///   adhesive      gamma = 10 mJ/m^2 (JKR), relative speed v = 0.5, 1 and 2 m/s (at 0.5 m/s the
///                 spheres are captured at every step size: e_eff = 0, a check of the capture);
///   non-adhesive  gamma = 0 (Hertz), v = 0.5 and 2 m/s.
/// time step = collision time / safety_factor (simulate_impact sets max_impact_speed = v), for
/// safety_factor in {5, 10, 20, 50, 100, 200, 500, 1000}; the reference is safety_factor 4000.
/// abs_error = |e_eff - e_eff(reference)|. wall_seconds is the median wall time of one
/// simulate_impact over repetitions (at least 5, and at least ~0.2 s in all).
///
/// Usage: clog_bench_restitution [--out DIR] [--wait-idle S]
/// Writes DIR/restitution_accuracy.csv (columns case,speed,safety_factor,time_step,e_eff,
/// abs_error,wall_seconds,stuck; the reference rows have abs_error 0) and prints a table.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/contact/impact.hpp"

#include "bench_common.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr double reference_factor = 4000.0;
constexpr double factors[] = {5, 10, 20, 50, 100, 200, 500, 1000};

struct Options {
  std::string out = ".";
  int wait_idle = 0;
};

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_restitution", "Accuracy of the effective restitution against the time step, "
                                                      "and its cost in wall time.");
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  clog::bench::parse_or_exit(cli, argc, argv);
  return o;
}

struct Case {
  const char* name;
  double surface_energy;
  double speed;
};

struct Measured {
  clog::contact::ImpactResult result;
  double wall_seconds;
};

Measured measure(const Case& c, double factor) {
  clog::contact::ImpactSetup s;
  s.material.surface_energy = c.surface_energy;
  s.speed = c.speed;
  s.safety_factor = factor;
  Measured m{clog::contact::simulate_impact(s), 0.0};  // also the warm-up
  std::vector<double> t;
  double total = 0.0;
  while (t.size() < 5 || (total < 0.2 && t.size() < 1000)) {
    const auto t0 = Clock::now();
    m.result = clog::contact::simulate_impact(s);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    total += t.back();
  }
  m.wall_seconds = clog::bench::median(t);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  omp_set_num_threads(1);  // two particles: serial anyway (below every parallel threshold)
  const auto csv_path = std::filesystem::path(opt.out) / "restitution_accuracy.csv";
  std::ofstream csv = clog::bench::open_csv(csv_path);
  if (!csv) return 1;
  csv << clog::bench::csv_header("1") << ", reference safety_factor=" << reference_factor << "\n";
  csv << "case,speed,safety_factor,time_step,e_eff,abs_error,wall_seconds,stuck\n";
  csv.precision(10);

  const Case cases[] = {{"adhesive", 10e-3, 0.5}, {"adhesive", 10e-3, 1.0}, {"adhesive", 10e-3, 2.0},
                        {"non-adhesive", 0.0, 0.5}, {"non-adhesive", 0.0, 2.0}};
  std::printf("%-13s %5s %7s %11s %9s %10s %11s %6s\n", "case", "v", "factor", "dt_s", "e_eff",
              "abs_error", "wall_s", "stuck");
  for (const Case& c : cases) {
    clog::bench::wait_idle_or_warn(opt.wait_idle);
    const Measured ref = measure(c, reference_factor);
    auto row = [&](double factor, const Measured& m) {
      const double err = std::abs(m.result.restitution - ref.result.restitution);
      csv << c.name << "," << c.speed << "," << factor << "," << m.result.time_step << ","
          << m.result.restitution << "," << err << "," << m.wall_seconds << ","
          << int(m.result.stuck) << "\n"
          << std::flush;
      std::printf("%-13s %5.2f %7g %11.4g %9.6f %10.3e %11.4g %6s\n", c.name, c.speed, factor,
                  m.result.time_step, m.result.restitution, err, m.wall_seconds,
                  m.result.stuck ? "yes" : "no");
      std::fflush(stdout);
    };
    for (const double f : factors) row(f, measure(c, f));
    row(reference_factor, ref);
  }
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
