/// @file
/// The gain from reusing work while the deposited cake barely moves (issue 4).
///
/// Scene: a cake of N_s charges (one sign, q uniform in [0.5, 1.5] fC) deposited on a fiber of
/// radius 10 um along z (length 40 um), in a layer 0 … 5 um thick over the upstream half of the
/// surface, and N_m free charges upstream (x in [−60, −20] um), as in the paper's scene.
///
/// A, free particles moving (the clogging scene): each evaluation moves the free charges by
/// 0.5 um; the cake stays. Methods: fmm (FastMultipole, accuracy 1e-6, tree rebuilt each time) and
/// cake_cache (StaticCakeField: the cake's own field by the same FMM once, the free charges'
/// interactions exact).
/// B, the whole cake creeping (compaction): every charge moves by up to 1 nm per evaluation.
/// Methods: fmm (rebuilt each time) and fmm_reuse (reuse_distance 50 nm: tree, radii and lists kept
/// while no charge has moved more than that).
/// For each: the wall time of every evaluation (the first one fills caches and builds trees) and
/// the relative L2 field error against the exact sum on 200 sampled charges, 1 thread.
/// C, the clogged pore (the scene at t~ = 300, periodic in y and z with the open, minimum-image
/// sum): 3450 deposited charges of 3.44e-17 C and r_p = 1 um in a layer 25 r_p thick across the
/// 30 × 40 r_p pore, 50 free ones upstream that move 0.05 r_p per evaluation (the refresh
/// distance), and a deposit that creeps, each charge at its own speed, log-uniform from 1e-6 to
/// 1e-2 r_p per evaluation (the scene's median, 1.4e-3 U0 over the ~4 particle steps between
/// evaluations, is ~1e-4 r_p). Methods: image_sum (exact, every evaluation) and cake_cache at the
/// update distances d = 0, 0.01, 0.05, 0.2 r_p; error against image_sum at every evaluation.
///
/// Usage: clog_bench_field_reuse [--out DIR] [--n-static N] [--n-mobile N] [--evaluations K]
///                               [--periodic-evaluations K]
/// Writes DIR/field_reuse.csv (scenario,method,n_static,n_mobile,evaluation,seconds,achieved_error)
/// and DIR/field_reuse_periodic.csv (scenario C: method,distance_rp,evaluations,mean_seconds,fills,
/// updates_per_evaluation,max_error,mean_error).

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/core/rng.hpp"
#include "clog/electrostatics/fast_multipole.hpp"
#include "clog/electrostatics/image_sum.hpp"
#include "clog/electrostatics/static_cake_field.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;
namespace es = clog::electrostatics;
constexpr double permittivity = 8.854e-12;

struct Options {
  std::string out = ".";
  std::size_t n_static = 100000, n_mobile = 1000;
  int evaluations = 5;
  int periodic_evaluations = 400;
};

double sampled_error(const std::vector<Vec3>& x, const std::vector<double>& q, const std::vector<Vec3>& E) {
  const std::size_t n = x.size(), stride = std::max<std::size_t>(1, n / 200);
  const double k = 1.0 / (4.0 * 3.14159265358979323846 * permittivity);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; i += stride) {
    Vec3 e = Vec3::Zero();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 d = x[i] - x[j];
      const double r2 = d.squaredNorm();
      e += q[j] / (r2 * std::sqrt(r2)) * d;
    }
    num += (E[i] - k * e).squaredNorm();
    den += (k * e).squaredNorm();
  }
  return std::sqrt(num / den);
}

// Scenario C (file comment): the clogged, yz-periodic pore; the cake cache against the exact
// image sum at each update distance.
void clogged_pore(const Options& o) {
  constexpr double rp = 1e-6, charge = 3.44e-17;
  const es::ImageSumParams params{.images = es::ImageTreatment::open, .periodic = {false, true, true},
                                  .box_lo = Vec3::Zero(), .box_hi = Vec3(300 * rp, 30 * rp, 40 * rp),
                                  .permittivity = permittivity};
  const std::size_t ns = 3450, nm = 50, n = ns + nm;
  clog::Rng rng(17);
  std::vector<Vec3> x0, creep;
  std::vector<double> q(n, charge), r(n, rp);
  std::vector<std::uint8_t> deposited(n, 0);
  std::vector<std::uint64_t> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool cake = i < ns;
    x0.emplace_back(rp * (cake ? rng.uniform(35, 60) : rng.uniform(2, 20)), rp * rng.uniform(0, 30),
                    rp * rng.uniform(0, 40));
    const Vec3 direction = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    creep.push_back(cake ? rp * std::pow(10.0, rng.uniform(-6, -2)) * direction : Vec3(0.05 * rp, 0, 0));
    deposited[i] = cake;
    id[i] = i;
  }
  const auto path = std::filesystem::path(o.out) / "field_reuse_periodic.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  csv << clog::bench::csv_header("1") << ", clogged pore: " << ns << " deposited charges creeping, " << nm
      << " free ones at 0.05 r_p per evaluation, open minimum-image sum in y and z\n";
  csv << "method,distance_rp,evaluations,mean_seconds,fills,updates_per_evaluation,max_error,mean_error\n";
  std::printf("\n%-11s %8s %12s %6s %10s %11s %11s\n", "method", "d [r_p]", "mean s", "fills", "updates", "max error",
              "mean error");
  es::ImageSum exact(params);
  std::vector<Vec3> E(n), E_ref(n);
  for (const double d : {-1.0, 0.0, 0.01, 0.05, 0.2}) {  // -1: the image sum itself
    std::unique_ptr<es::FieldSolver> solver = std::make_unique<es::ImageSum>(params);
    es::StaticCakeField* cache = nullptr;
    if (d >= 0.0) {
      auto c = std::make_unique<es::StaticCakeField>(std::move(solver), permittivity, d * rp);
      cache = c.get();
      solver = std::move(c);
    }
    std::vector<Vec3> x = x0;
    double seconds = 0.0, max_error = 0.0, sum_error = 0.0;
    std::size_t fills = 0, updates = 0;
    for (int k = 0; k < o.periodic_evaluations; ++k) {
      if (cache) cache->set_static(deposited, id);
      const auto t0 = Clock::now();
      solver->compute({x, q, r}, E, {});
      seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      if (cache) fills += cache->refilled(), updates += cache->updated();
      exact.compute({x, q, r}, E_ref, {});
      double num = 0.0, den = 0.0;
      for (std::size_t i = 0; i < n; ++i) num += (E[i] - E_ref[i]).squaredNorm(), den += E_ref[i].squaredNorm();
      const double error = std::sqrt(num / den);
      max_error = std::max(max_error, error), sum_error += error;
      for (std::size_t i = 0; i < n; ++i) x[i] += creep[i];
    }
    const int m = o.periodic_evaluations;
    const std::string method = cache ? "cake_cache" : "image_sum";
    csv << method << "," << (cache ? d : 0.0) << "," << m << "," << seconds / m << "," << fills << ","
        << double(updates) / m << "," << max_error << "," << sum_error / m << "\n" << std::flush;
    std::printf("%-11s %8.3g %12.4g %6zu %10.4g %11.3e %11.3e\n", method.c_str(), cache ? d : 0.0, seconds / m, fills,
                double(updates) / m, max_error, sum_error / m);
    std::fflush(stdout);
  }
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_field_reuse", "Reuse of work while the deposited cake barely moves "
                                                      "(StaticCakeField, FMM tree reuse).");
  cli.add("--out", o.out, "output folder").metavar("DIR");
  cli.add("--n-static", o.n_static, "resting charges").range(1, 1e8);
  cli.add("--n-mobile", o.n_mobile, "moving charges").range(1, 1e8);
  cli.add("--evaluations", o.evaluations, "field evaluations per scenario").range(1, 100000);
  cli.add("--periodic-evaluations", o.periodic_evaluations, "field evaluations per method of scenario C").range(1, 100000);
  clog::bench::parse_or_exit(cli, argc, argv);
  omp_set_num_threads(1);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = o.n_static + o.n_mobile;
  std::vector<Vec3> x0;
  std::vector<double> q;
  std::vector<std::uint8_t> deposited;
  for (std::size_t i = 0; i < n; ++i) {
    const bool cake = i < o.n_static;
    if (cake) {
      const double a = (u(rng) - 0.5) * 3.14159265358979323846, rho = 1e-5 + 5e-6 * u(rng);
      x0.emplace_back(-rho * std::cos(a), rho * std::sin(a), 4e-5 * u(rng));
    } else {
      x0.emplace_back(-6e-5 + 4e-5 * u(rng), -1.5e-5 + 3e-5 * u(rng), 4e-5 * u(rng));
    }
    q.push_back(0.5e-15 + 1e-15 * u(rng));
    deposited.push_back(cake);
  }
  const auto path = std::filesystem::path(o.out) / "field_reuse.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) return 1;
  csv << clog::bench::csv_header("1") << ", cake of " << o.n_static << " charges on a fiber (r_f = 10 um) and "
      << o.n_mobile << " free charges; fmm accuracy 1e-6\n";
  csv << "scenario,method,n_static,n_mobile,evaluation,seconds,achieved_error\n";
  std::printf("%-9s %-11s %5s %11s %14s\n", "scenario", "method", "eval", "seconds", "achieved_error");
  std::vector<Vec3> E(n);
  const es::FmmParams fmm_params{.permittivity = permittivity, .accuracy = 1e-6};
  for (const std::string scenario : {"A_free", "B_creep"}) {
    for (const std::string& method : {std::string("fmm"), std::string(scenario == "A_free" ? "cake_cache" : "fmm_reuse")}) {
      std::vector<Vec3> x = x0;
      std::unique_ptr<es::FieldSolver> solver;
      es::StaticCakeField* cache = nullptr;
      if (method == "cake_cache") {
        auto c = std::make_unique<es::StaticCakeField>(std::make_unique<es::FastMultipole>(fmm_params), permittivity);
        c->set_static(deposited);
        cache = c.get();
        solver = std::move(c);
      } else {
        es::FmmParams p = fmm_params;
        if (method == "fmm_reuse") p.reuse_distance = 5e-8;
        solver = std::make_unique<es::FastMultipole>(p);
      }
      std::mt19937_64 move(11);
      for (int k = 0; k < o.evaluations; ++k) {
        const auto t0 = Clock::now();
        solver->compute({x, q, {}}, E, {});
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        const double err = (k == 0 || k + 1 == o.evaluations) ? sampled_error(x, q, E) : std::nan("");
        csv << scenario << "," << method << "," << o.n_static << "," << o.n_mobile << "," << k << "," << s << ","
            << err << "\n" << std::flush;
        std::printf("%-9s %-11s %5d %11.4g %14.3e%s\n", scenario.c_str(), method.c_str(), k, s, err,
                    cache && cache->refilled() ? "  (cache filled)" : "");
        std::fflush(stdout);
        for (std::size_t i = 0; i < n; ++i) {  // the next configuration
          if (scenario == "A_free" && !deposited[i]) x[i] += Vec3(5e-7, 0, 0);
          if (scenario == "B_creep") x[i] += 1e-9 * Vec3(u(move) - 0.5, u(move) - 0.5, u(move) - 0.5);
        }
      }
    }
  }
  std::printf("wrote %s\n", path.c_str());
  clogged_pore(o);
  return 0;
}
