/// @file
/// clog::analysis benchmarks: the price of accuracy of the capture-efficiency measurement
/// (ARKODE tolerance against η error and wall time), and the cost of the Voronoi local volume
/// fraction against N.
///
/// Capture: the paper's pore (Sec. II A): domain 300 × 30 × 40 r_p, r_p = 1 μm, periodic in y and z,
/// fiber r_f = 10 r_p along z at x = 100 r_p on the y seam; the gas is the potential flow past the
/// row of fibers (period Y, 4 images each side) at U0 = 0.1 m/s (a stand-in for the solver's grid);
/// a frozen deposit of 100 particles on the upstream half of the fiber (random sequential addition,
/// seed 3), every particle (deposited and test) carrying the charge of κ_q = 0.079 (Eq. 13, Table I
/// gas), the field by direct sum with one image shell in y and z. 300 test particles (the paper's
/// 15 × 20 grid on x = 2 r_p), inertial (St = 0.31), outlet at x = 150 r_p. For ARKODE relative
/// tolerance 1e-2 … 1e-8: η, |η − η_ref| with η_ref at 1e-10 (its resolution is 1/300), the largest
/// distance between a trajectory's end point and the reference's (in r_p, over the particles with
/// the same outcome: a continuous measure of the integration error), the number of test particles whose
/// outcome differs from the reference, the stalled ones (hovering where drag and repulsion
/// balance until max_time), ARKODE steps and the wall time (median of --repeat runs, default 1),
/// at 1 and 2 threads.
///
/// Voronoi: N = 1e4 and 1e5 spheres on a jittered simple-cubic lattice (spacing a, radius 0.4 a,
/// jitter ±0.1 a: disjoint), box periodic in y and z (walls in x) as the paper's; wall time of
/// local_volume_fraction (median of 3), 1 thread (voro++ is serial).
///
/// Usage: clog_bench_analysis [--out DIR] [--repeat K] [--wait-idle S] [--skip-capture]
/// Writes DIR/capture_accuracy.csv (relative_tolerance,threads,eta,eta_error,outcome_changes,
/// steps,seconds) and DIR/voronoi_scaling.csv (n,periodic,seconds,mean_phi) and prints both.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/analysis.hpp"
#include "clog/core/rng.hpp"
#include "clog/core/wall.hpp"
#include "clog/drag/drag_closure.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;
namespace an = clog::analysis;

struct Options {
  std::string out = ".";
  int repeat = 1;
  int wait_idle = 0;
  bool capture = true;
};

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_analysis", "Capture efficiency against the ARKODE tolerance, and the Voronoi "
                                                   "local volume fraction against N (CSV and plot data).");
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  cli.add("--repeat", o.repeat, "repetitions of each timing (the median is kept)").range(1, 1000);
  cli.flag("--skip-capture", o.capture, "leave out the capture-efficiency sweep", false);
  clog::bench::parse_or_exit(cli, argc, argv);
  return o;
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A deposit of n particles on the upstream half of the fiber: random sequential addition at an
// exponentially distributed height (mean 3 r_p) above the surface.
std::vector<Vec3> make_deposit(const clog::Domain& domain, const Vec3& axis, double rf, double rp,
                               int n) {
  clog::Rng rng(3);
  std::vector<Vec3> x;
  for (int attempt = 0; attempt < 200000 && int(x.size()) < n; ++attempt) {
    const double th = rng.uniform(0.5 * M_PI, 1.5 * M_PI);
    const double h = -3.0 * rp * std::log(1.0 - rng.uniform());
    Vec3 c = axis + (rf + rp + h) * Vec3(std::cos(th), std::sin(th), 0.0);
    c[2] = rng.uniform(0.0, domain.length()[2]);
    domain.wrap(c);
    bool free = true;
    for (const Vec3& y : x) free = free && domain.displacement(c, y).norm() > 2 * rp;
    if (free) x.push_back(c);
  }
  return x;
}

void capture_benchmark(const Options& o) {
  const double rp = 1e-6, rf = 10 * rp, U0 = 0.1, mu = 1.79e-5, eps = 8.85e-12;
  const clog::Domain domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true});
  const Vec3 axis(100 * rp, 0.0, 0.0);
  const an::CylinderPotentialFlow gas(axis, rf, U0, domain.length()[1], 4);
  const clog::CylinderWall fiber(axis, Vec3(0, 0, 1), rf);
  const clog::Wall* walls[] = {&fiber};
  const auto deposit = make_deposit(domain, axis, rf, rp, 100);
  const std::vector<double> radius(deposit.size(), rp);
  const double q = an::charge_for_charge_parameter(0.079, mu, eps, rp, U0);
  const std::vector<double> charge(deposit.size(), q);
  const an::FrozenChargeField field(domain, deposit, charge, radius, eps, 1);
  const clog::drag::BenyahiaDrag closure;
  an::CaptureScene scene;
  scene.domain = &domain;
  scene.walls = walls;
  scene.deposited_position = deposit;
  scene.deposited_radius = radius;
  scene.gas = &gas;
  scene.closure = &closure;
  scene.gas_properties = {.viscosity = mu, .density = 1.25};
  scene.electric = &field;
  an::CaptureOptions co;
  co.particle_radius = rp;
  co.particle_charge = q;
  co.release_x = 2 * rp;
  co.outlet_x = 150 * rp;

  co.relative_tolerance = 1e-10;
  co.threads = 2;
  const auto reference = an::measure_capture_efficiency(scene, co);
  std::printf("capture: %zu deposited, reference eta = %.4f (rtol 1e-10: %zu captured, %zu "
              "escaped, %zu stalled, %ld steps)\n", deposit.size(), reference.efficiency,
              reference.captured, reference.escaped, reference.stalled, reference.steps);

  auto csv = clog::bench::open_csv(o.out + "/capture_accuracy.csv");
  csv << clog::bench::csv_header("1;2") << ", reference_eta=" << reference.efficiency << "\n";
  csv << "relative_tolerance,threads,eta,eta_error,end_error_rp,outcome_changes,stalled,steps,seconds\n";
  std::printf("%8s %7s %7s %9s %10s %8s %8s %10s %8s\n", "rtol", "threads", "eta", "|d eta|",
              "end err/rp", "changes", "stalled", "steps", "seconds");
  for (double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8}) {
    for (int threads : {1, 2}) {
      clog::bench::wait_idle_or_warn(o.wait_idle);
      co.relative_tolerance = tol;
      co.threads = threads;
      std::vector<double> times;
      an::CaptureResult res;
      for (int k = 0; k < o.repeat; ++k) {
        const auto t0 = Clock::now();
        res = an::measure_capture_efficiency(scene, co);
        times.push_back(seconds_since(t0));
      }
      int changes = 0;
      double end_error = 0.0;
      for (std::size_t i = 0; i < res.particles.size(); ++i) {
        const bool same = res.particles[i].outcome == reference.particles[i].outcome;
        changes += !same;
        if (same)
          end_error =
              std::max(end_error, (res.particles[i].end - reference.particles[i].end).norm() / rp);
      }
      const double t = clog::bench::median(times);
      std::printf("%8.0e %7d %7.4f %9.4f %10.2e %8d %8zu %10ld %8.3f\n", tol, threads,
                  res.efficiency, std::abs(res.efficiency - reference.efficiency), end_error,
                  changes, res.stalled, res.steps, t);
      csv << tol << "," << threads << "," << res.efficiency << ","
          << std::abs(res.efficiency - reference.efficiency) << "," << end_error << "," << changes
          << "," << res.stalled << "," << res.steps << "," << t << "\n";
    }
  }
}

void voronoi_benchmark(const Options& o) {
  auto csv = clog::bench::open_csv(o.out + "/voronoi_scaling.csv");
  csv << clog::bench::csv_header("1") << "\n";
  csv << "n,periodic,seconds,mean_phi\n";
  std::printf("%8s %9s %9s %9s\n", "n", "periodic", "seconds", "mean phi");
  for (int side : {22, 47}) {  // 22³ = 10 648, 47³ = 103 823
    const double a = 2e-6;
    clog::Rng rng(5);
    std::vector<Vec3> x;
    for (int i = 0; i < side; ++i)
      for (int j = 0; j < side; ++j)
        for (int k = 0; k < side; ++k)
          x.push_back(a * (Vec3(i + 0.5, j + 0.5, k + 0.5) +
                           Vec3(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1))));
    const std::vector<double> r(x.size(), 0.4 * a);
    const clog::Domain box(Vec3::Zero(), Vec3::Constant(side * a), {false, true, true});
    clog::bench::wait_idle_or_warn(o.wait_idle);
    std::vector<double> times;
    double mean = 0;
    for (int k = 0; k < 3; ++k) {
      const auto t0 = Clock::now();
      const auto phi = an::local_volume_fraction(box, x, r);
      times.push_back(seconds_since(t0));
      mean = an::volume_fraction_histogram(phi).mean;
    }
    const double t = clog::bench::median(times);
    std::printf("%8zu %9s %9.3f %9.4f\n", x.size(), "yz", t, mean);
    csv << x.size() << ",yz," << t << "," << mean << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  if (o.capture) capture_benchmark(o);
  voronoi_benchmark(o);
  return 0;
}
