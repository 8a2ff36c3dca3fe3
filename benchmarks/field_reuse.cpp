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
///
/// Usage: clog_bench_field_reuse [--out DIR] [--n-static N] [--n-mobile N] [--evaluations K]
/// Writes DIR/field_reuse.csv (scenario,method,n_static,n_mobile,evaluation,seconds,achieved_error).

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

#include "clog/electrostatics/fast_multipole.hpp"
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

}  // namespace

int main(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_field_reuse", "Reuse of work while the deposited cake barely moves "
                                                      "(StaticCakeField, FMM tree reuse).");
  cli.add("--out", o.out, "output folder").metavar("DIR");
  cli.add("--n-static", o.n_static, "resting charges").range(1, 1e8);
  cli.add("--n-mobile", o.n_mobile, "moving charges").range(1, 1e8);
  cli.add("--evaluations", o.evaluations, "field evaluations per scenario").range(1, 100000);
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
  return 0;
}
