/// @file
/// Electrostatic field methods (clog::electrostatics): their cost against N, and the price of
/// accuracy of the periodic ones.
///
/// Scaling: uniform random charges (q uniform in [-1, 1] fC) at uniform random positions in a cube
/// of edge L = 10 um × N^(1/3) (fixed number density).
///   direct   DirectSum, open boundaries, N = 1e3, 3e3, 1e4, 3e4;
///   pme      ParticleMeshEwald, the cube fully periodic, accuracy 1e-6 (default order, grid and
///            real-space cut-off), N = 1e3, 3e3, ..., 1e5;
/// each at 1 and 2 OpenMP threads. seconds is the median wall time of one compute() (at least 3
/// calls and 0.3 s in all, or a single call when it takes over 1 s; the solver is constructed,
/// FFTW plans included, outside the clock). A point whose time, extrapolated from the previous
/// size as N² (both methods are O(N²) in their real-space/pair loops here), would exceed
/// --max-seconds is skipped and said so on stdout.
///
/// Accuracy: N = 2000 charges of one sign (q uniform in [0.5, 1.5] fC) at uniform random positions
/// in the periodic box 4 × 2 × 3 m (elongated; the net charge is neutralised by the uniform
/// background). Reference: Ewald at accuracy 1e-13. For accuracy in {1e-2, ..., 1e-10}: Ewald and
/// PME (default parameters), achieved_error = ||E - E_ref||_2 / ||E_ref||_2 over all charges,
/// seconds as above, 1 thread.
///
/// Usage: clog_bench_field [--out DIR] [--max-n N] [--max-seconds S] [--wait-idle S]
/// Writes DIR/field_scaling.csv (method,n,threads,seconds) and DIR/field_accuracy.csv
/// (method,requested_accuracy,achieved_error,seconds,parameters) and prints both tables.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/electrostatics/direct_sum.hpp"
#include "clog/electrostatics/ewald.hpp"
#include "clog/electrostatics/particle_mesh_ewald.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;
namespace es = clog::electrostatics;

constexpr double permittivity = 8.854e-12;  // F/m (vacuum; the value does not matter here)
constexpr double pme_scaling_accuracy = 1e-6;
constexpr double reference_accuracy = 1e-13;
constexpr int accuracy_n = 2000;
constexpr double direct_sizes[] = {1e3, 3e3, 1e4, 3e4};
constexpr double pme_sizes[] = {1e3, 3e3, 1e4, 3e4, 1e5};
constexpr int thread_counts[] = {1, 2};

struct Options {
  std::string out = ".";
  double max_n = 1e5;
  double max_seconds = 40.0;
  int wait_idle = 0;
};

Options parse(int argc, char** argv) {
  Options o;
  constexpr const char* synopsis = " [--out DIR] [--max-n N] [--max-seconds S] [--wait-idle S]";
  clog::bench::parse_options(argc, argv, synopsis, [&](const std::string& a, const auto& value) {
    if (a == "--out") o.out = value();
    else if (a == "--max-n") o.max_n = std::stod(value());
    else if (a == "--max-seconds") o.max_seconds = std::stod(value());
    else if (a == "--wait-idle") o.wait_idle = std::stoi(value());
    else return false;
    return true;
  });
  return o;
}

/// Random charges: positions uniform in [0, box), charges uniform in [q_lo, q_hi].
struct Charges {
  std::vector<Vec3> position;
  std::vector<double> charge;
  es::ChargeSet set() const { return {position, charge, {}}; }
};

Charges random_charges(std::size_t n, const Vec3& box, double q_lo, double q_hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0), q(q_lo, q_hi);
  Charges c;
  c.position.reserve(n);
  c.charge.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    c.position.emplace_back(x * box[0], y * box[1], z * box[2]);
    c.charge.push_back(q(rng));
  }
  return c;
}

/// Median wall time of one solver.compute(charges) (>= 3 calls and >= 0.3 s, or one call over
/// 1 s); the field of the last call is left in `field`.
double time_compute(es::FieldSolver& solver, const Charges& c, std::vector<Vec3>& field) {
  field.assign(c.position.size(), Vec3::Zero());
  std::vector<double> t;
  double total = 0.0;
  while (t.size() < 3 || (total < 0.3 && t.size() < 1000)) {
    const auto t0 = Clock::now();
    solver.compute(c.set(), field, {});
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    total += t.back();
    if (t.size() == 1 && t.back() > 1.0) break;
  }
  return clog::bench::median(t);
}

/// ||a - b||_2 / ||b||_2 over all vectors.
double relative_l2_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - b[i]).squaredNorm();
    den += b[i].squaredNorm();
  }
  return std::sqrt(num / den);
}

std::string ewald_description(const es::Ewald& e) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "alpha=%.4g/m r_c=%.4g m k_max=%.4g/m", e.splitting(),
                e.real_cutoff(), e.reciprocal_cutoff());
  return buf;
}

/// The parameters PME chose (after its first compute()).
std::string pme_description(const es::ParticleMeshEwald& pme) {
  const auto g = pme.grid();
  char buf[96];
  std::snprintf(buf, sizeof buf, " grid=%dx%dx%d order=%d", g[0], g[1], g[2], pme.order());
  return (pme.splitting() ? ewald_description(*pme.splitting()) : std::string("not set up")) + buf;
}

void scaling(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "field_scaling.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  std::vector<int> threads(std::begin(thread_counts), std::end(thread_counts));
  csv << clog::bench::csv_header(clog::bench::join_threads(threads))
      << ", charges uniform in [-1;1] fC in a cube of edge 10 um N^(1/3), direct: open, pme: "
         "periodic accuracy="
      << pme_scaling_accuracy << "\n";
  csv << "method,n,threads,seconds\n";
  csv.precision(6);
  std::printf("%-7s %8s %7s %11s\n", "method", "n", "threads", "seconds");

  struct Method {
    const char* name;
    const double* sizes;
    std::size_t count;
  };
  const Method methods[] = {{"direct", direct_sizes, std::size(direct_sizes)},
                            {"pme", pme_sizes, std::size(pme_sizes)}};
  std::vector<Vec3> field;
  for (const Method& m : methods)
    for (const int t : thread_counts) {
      clog::bench::wait_idle_or_warn(opt.wait_idle);
      omp_set_num_threads(t);
      double last_n = 0.0, last_s = 0.0;
      for (std::size_t k = 0; k < m.count; ++k) {
        const double nd = m.sizes[k];
        if (nd > opt.max_n) break;
        const auto n = std::size_t(nd);
        if (last_n > 0.0) {
          const double predicted = last_s * (nd / last_n) * (nd / last_n);
          if (predicted > opt.max_seconds) {
            std::printf("%-7s %8zu %7d   skipped (predicted %.0f s > --max-seconds %g)\n", m.name,
                        n, t, predicted, opt.max_seconds);
            std::fflush(stdout);
            break;
          }
        }
        const double edge = 1e-5 * std::cbrt(nd);
        const Vec3 box = Vec3::Constant(edge);
        const Charges c = random_charges(n, box, -1e-15, 1e-15, 17 + unsigned(k));
        std::unique_ptr<es::FieldSolver> solver;
        if (m.name == std::string("direct")) {
          solver = std::make_unique<es::DirectSum>(permittivity);
        } else {
          es::PmeParams p;
          p.ewald.box = box;
          p.ewald.permittivity = permittivity;
          p.ewald.accuracy = pme_scaling_accuracy;
          solver = std::make_unique<es::ParticleMeshEwald>(p);
        }
        const double s = time_compute(*solver, c, field);
        csv << m.name << "," << n << "," << t << "," << s << "\n" << std::flush;
        std::printf("%-7s %8zu %7d %11.4g\n", m.name, n, t, s);
        std::fflush(stdout);
        last_n = nd;
        last_s = s;
      }
    }
  std::printf("wrote %s\n", path.c_str());
}

void accuracy(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "field_accuracy.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  omp_set_num_threads(1);
  clog::bench::wait_idle_or_warn(opt.wait_idle);
  const Vec3 box(4.0, 2.0, 3.0);
  const Charges c = random_charges(accuracy_n, box, 0.5e-15, 1.5e-15, 2024);

  es::EwaldParams ref_params;
  ref_params.box = box;
  ref_params.permittivity = permittivity;
  ref_params.accuracy = reference_accuracy;
  es::Ewald reference(ref_params);
  std::vector<Vec3> ref_field(c.position.size(), Vec3::Zero());
  const auto t0 = Clock::now();
  reference.compute(c.set(), ref_field, {});
  const double ref_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  csv << clog::bench::csv_header("1") << ", n=" << accuracy_n
      << " charges of one sign in a periodic box 4x2x3 m, reference: ewald accuracy="
      << reference_accuracy << " (" << ewald_description(reference) << "; " << ref_seconds
      << " s)\n";
  csv << "method,requested_accuracy,achieved_error,seconds,parameters\n";
  csv.precision(6);
  std::printf("reference: ewald at %g, %s, %.3g s\n", reference_accuracy,
              ewald_description(reference).c_str(), ref_seconds);
  std::printf("%-6s %9s %14s %11s  %s\n", "method", "requested", "achieved_error", "seconds",
              "parameters");

  std::vector<Vec3> field;
  for (const char* method : {"ewald", "pme"})
    for (int e = 2; e <= 10; ++e) {
      const double acc = std::pow(10.0, -e);
      es::EwaldParams ep = ref_params;
      ep.accuracy = acc;
      double s = 0.0;
      std::string params;
      if (method == std::string("ewald")) {
        es::Ewald solver(ep);
        s = time_compute(solver, c, field);
        params = ewald_description(solver);
      } else {
        es::PmeParams pp;
        pp.ewald = ep;
        es::ParticleMeshEwald solver(pp);
        s = time_compute(solver, c, field);
        params = pme_description(solver);
      }
      const double err = relative_l2_error(field, ref_field);
      csv << method << "," << acc << "," << err << "," << s << "," << params << "\n" << std::flush;
      std::printf("%-6s %9.0e %14.3e %11.4g  %s%s\n", method, acc, err, s, params.c_str(),
                  err > acc ? "  (above requested)" : "");
      std::fflush(stdout);
    }
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  scaling(opt);
  accuracy(opt);
  return 0;
}
