/// @file
/// The gas solver (clog::fluid): the cost of a pressure solve and of a full fluid step on the
/// paper's pore against the grid spacing, and the price of accuracy of the cylinder-array drag.
///
/// Pore (paper Sec. II A, r_p = 1 um): box 300 × 30 × 40 r_p, periodic y and z, one fiber of
/// radius 10 r_p along z at (100 r_p, 0) (with its periodic image in y), uniform inlet
/// U0 = 0.1 m/s at x = 0, outflow at x = X; gas ρ = 1.25 kg/m³, μ = 1.79e-5 Pa s; the solver's
/// default tolerances (1e-10 relative residual per linear solve). For each spacing h (2, 1 and
/// 0.5 r_p by default) and 1 and 2 OpenMP threads:
///   step       the GasSolver is built (timed: construct_seconds), then advanced from the clean
///              start by --warmup steps of 1e-5 s (not timed; at least one, no more once half of
///              --max-seconds is used), then by up to --steps timed steps (at least one; no more
///              once the next would end past --max-seconds): step_seconds is their mean,
///              with the mean iterations of the pressure solve and of the three momentum solves
///              (summed over x, y, z) that the step reports give;
///   pressure   one pressure-correction solve on its own: a MultigridCG built from the same
///              operator as the solver's (rebuilt here from the public grid, stencils and
///              boundaries, as libclog/fluid/gas_solver.cpp does), right-hand side
///              −ρ/Δt ∇·v of the clean start (uniform U0, no slip on the fiber: the divergence the
///              first projection removes), zero initial guess, tolerance 1e-10: the median of
///              --pressure-repeats solves (pressure_seconds) and its iterations.
/// Each for both coarse spaces of the multigrid (--coarse-space both) or one.
/// Writes DIR/fluid_step.csv
///   (coarse_space,spacing_rp,cells,threads,construct_seconds,warmup_steps,timed_steps,step_seconds,
///    step_pressure_iterations,step_momentum_iterations,pressure_seconds,pressure_iterations,
///    pressure_residual,pressure_levels).
///
/// Cylinder array (Sangani & Acrivos 1982, Table 1): solve_cylinder_array(c, N, tolerance) for
/// c = 0.2 and 0.5 and N = 4 ... 32 cells per diameter, 1 thread; relative_error =
/// F/(μU) / reference − 1, seconds the wall time of the whole steady solve. Writes
/// DIR/fluid_cylinder.csv (solid_fraction,cells_per_diameter,requested_cells_per_diameter,
/// drag_over_mu_U,reference,relative_error,steps,converged,seconds).
///
/// Steady pore (--steady): solve_steady(1e-8, 400) from the clean start at each spacing of
/// --steady-spacings, 2 threads; writes DIR/fluid_steady.csv
/// (coarse_space,spacing_rp,cells,threads,steps,converged,velocity_change,seconds,pressure_drop_pa).
///
/// Usage: clog_bench_fluid [--out DIR] [--spacings LIST] [--threads LIST] [--steps N]
///                         [--warmup N] [--max-seconds S] [--pressure-repeats N]
///                         [--cylinder-n LIST] [--no-pore] [--no-cylinder] [--steady]
///                         [--steady-spacings LIST] [--coarse-space both|aggregation|interpolating]
///                         [--wait-idle S]
/// LISTs are comma separated; spacings in units of r_p.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <omp.h>

#include "clog/core/domain.hpp"
#include "clog/core/error.hpp"
#include "clog/core/wall.hpp"
#include "clog/fluid/cylinder_array.hpp"
#include "clog/fluid/gas_solver.hpp"
#include "clog/fluid/multigrid_cg.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;
namespace fl = clog::fluid;

constexpr double kRp = 1e-6;    // m, the paper's length unit
constexpr double kU0 = 0.1;     // m/s
constexpr double kRho = 1.25;   // kg/m³
constexpr double kMu = 1.79e-5; // Pa s
constexpr double kDt = 1e-5;    // s, the fluid step timed
constexpr double kPressureTolerance = 1e-10;  // GasSolverSettings' default
constexpr int kPressureMaxIterations = 5000;  // GasSolverSettings' default
constexpr double kCylinderTolerance = 1e-6;

/// Sangani & Acrivos (1982), Table 1: F/(μU) of the square array.
double sangani_acrivos(double c) {
  constexpr std::array<std::pair<double, double>, 6> table{
      {{0.05, 15.56}, {0.1, 24.83}, {0.2, 51.53}, {0.3, 102.90}, {0.4, 217.89}, {0.5, 532.55}}};
  for (const auto& [cc, f] : table)
    if (std::abs(cc - c) < 1e-12) return f;
  return std::nan("");
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Options {
  std::string out = ".";
  std::vector<double> spacings{2, 1, 0.5};
  std::vector<double> threads{1, 2};
  int steps = 5;
  int warmup = 2;
  double max_seconds = 120;
  int pressure_repeats = 3;
  std::vector<double> cylinder_n{4, 6, 8, 12, 16, 24, 32};
  bool pore = true, cylinder = true, steady = false;
  std::vector<double> steady_spacings{2, 1};
  std::string coarse_space = "both";
  int wait_idle = 0;
};

/// The coarse spaces --coarse-space names.
std::vector<fl::MultigridCG::CoarseSpace> coarse_spaces(const Options& o) {
  using S = fl::MultigridCG::CoarseSpace;
  if (o.coarse_space == "aggregation") return {S::aggregation};
  if (o.coarse_space == "interpolating") return {S::interpolating};
  return {S::aggregation, S::interpolating};
}

const char* name(fl::MultigridCG::CoarseSpace s) {
  return s == fl::MultigridCG::CoarseSpace::aggregation ? "aggregation" : "interpolating";
}

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_fluid", "The gas solver: a step of the paper's pore against the grid spacing "
                                                "and threads, the pressure solve, the cylinder array against resolution.");
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  cli.add("--spacings", o.spacings, "grid spacings, in r_p").range(0.25, 10);
  cli.add("--threads", o.threads, "thread counts").range(1, 1024);
  cli.add("--steps", o.steps, "timed steps").range(1, 100000);
  cli.add("--warmup", o.warmup, "untimed steps first").range(0, 100000);
  cli.add("--max-seconds", o.max_seconds, "skip a spacing once one run takes longer than this").range(0.0, 86400).above(0.0);
  cli.add("--pressure-repeats", o.pressure_repeats, "repetitions of the pressure-solve timing").range(1, 1000);
  cli.add("--cylinder-n", o.cylinder_n, "cells per diameter of the cylinder array").range(4, 256);
  cli.flag("--no-pore", o.pore, "leave out the pore", false);
  cli.flag("--no-cylinder", o.cylinder, "leave out the cylinder array", false);
  cli.flag("--steady", o.steady, "also time the steady state of the clean pore");
  cli.add("--steady-spacings", o.steady_spacings, "grid spacings of --steady, in r_p").range(0.25, 10);
  cli.add("--coarse-space", o.coarse_space, "the multigrid's coarse space (both: each in turn)")
      .choices({"both", "aggregation", "interpolating"});
  clog::bench::parse_or_exit(cli, argc, argv);
  return o;
}

std::string list_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ';';
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    s += buf;
  }
  return s;
}

/// The paper's pore at spacing h (the fiber must outlive the solver).
struct Pore {
  clog::Domain domain{{0, 0, 0}, {300 * kRp, 30 * kRp, 40 * kRp}, {false, true, true}};
  clog::CylinderWall fiber{Vec3(100 * kRp, 0, 0), Vec3(0, 0, 1), 10 * kRp};
  fl::GasSolver make(double h, fl::MultigridCG::CoarseSpace space) const {
    return fl::GasSolver(domain, {.viscosity = kMu, .density = kRho},
                         fl::FlowBoundaries::inlet_outlet_x(kU0), {&fiber},
                         fl::GasSolverSettings{.spacing = h, .coarse_space = space});
  }
};

/// The solver's pressure-correction operator, rebuilt from its public grid, stencils and
/// boundaries (the same construction as pressure_operator in libclog/fluid/gas_solver.cpp): unit
/// couplings 1/h² across the faces whose velocity is computed, 2/h² extra diagonal at outflow faces.
fl::CellOperator pressure_operator(const fl::GasSolver& gas) {
  const fl::StaggeredGrid& g = gas.grid();
  fl::CellOperator op;
  op.cells = g.cells();
  const double inv_h2 = 1.0 / (g.spacing() * g.spacing());
  op.extra_diagonal.assign(g.cell_count(), 0.0);
  for (int a = 0; a < 3; ++a) {
    op.periodic[a] = g.periodic(a);
    op.face_coupling[a].assign(g.face_count(a), 0.0);
    for (std::size_t f = 0; f < g.face_count(a); ++f) {
      if (gas.stencil(a).unknown(f) < 0) continue;
      const clog::fluid::Index3 F = g.face_coords(a, f);
      const bool low_end = !g.periodic(a) && F[a] == 0, high_end = !g.periodic(a) && F[a] == g.cells(a);
      if (!low_end && !high_end) {
        op.face_coupling[a][f] = inv_h2;
        continue;
      }
      if (gas.boundaries().at(a, low_end ? 0 : 1).kind != fl::BoundaryKind::outflow) continue;
      clog::fluid::Index3 c = F;
      if (high_end) c[a] -= 1;
      op.extra_diagonal[g.cell_index(c)] += 2.0 * inv_h2;
    }
  }
  return op;
}

/// −ρ/Δt ∇·v of the solver's current velocity on the cells the operator treats as active.
std::vector<double> projection_rhs(const fl::GasSolver& gas, const fl::MultigridCG& solver) {
  const fl::StaggeredGrid& g = gas.grid();
  const double h = g.spacing();
  std::vector<double> rhs(g.cell_count(), 0.0);
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    if (!solver.active(c)) continue;
    const clog::fluid::Index3 C = g.cell_coords(c);
    double s = 0.0;
    for (int d = 0; d < 3; ++d) {
      clog::fluid::Index3 hi = C;
      hi[d] += 1;
      if (g.periodic(d) && hi[d] == g.cells(d)) hi[d] = 0;
      s += gas.velocity()[d][g.face_index(d, hi)] - gas.velocity()[d][g.face_index(d, C)];
    }
    rhs[c] = -kRho / kDt * s / h;
  }
  return rhs;
}

void pore_steps(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "fluid_step.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  std::vector<int> threads;
  for (double t : opt.threads) threads.push_back(static_cast<int>(t));
  csv << clog::bench::csv_header(clog::bench::join_threads(threads))
      << ", pore=300x30x40 r_p, r_p=1e-6 m, U0=0.1 m/s, dt=1e-5 s, tolerance=1e-10, warmup="
      << opt.warmup << ", steps<=" << opt.steps << ", max_seconds=" << opt.max_seconds << "\n";
  csv << "coarse_space,spacing_rp,cells,threads,construct_seconds,warmup_steps,timed_steps,step_"
         "seconds,"
         "step_pressure_iterations,step_momentum_iterations,pressure_seconds,pressure_iterations,"
         "pressure_residual,pressure_levels\n";
  std::printf("%13s %6s %9s %3s %9s %6s %10s %7s %7s %10s %7s %9s\n", "coarse", "h/r_p", "cells",
              "thr", "build_s", "steps", "step_s", "p_it", "mom_it", "psolve_s", "p_it", "load");
  const Pore pore;
  for (double h_rp : opt.spacings)
    for (int t : threads)
      for (const auto space : coarse_spaces(opt)) {
        clog::bench::wait_idle_or_warn(opt.wait_idle);
        omp_set_num_threads(t);
        auto t0 = Clock::now();
        fl::GasSolver gas = pore.make(h_rp * kRp, space);
        const double construct = seconds_since(t0);

        // The stand-alone pressure solve, on the clean start's divergence.
        fl::MultigridCG psolver(
            pressure_operator(gas),
            fl::MultigridCG::Settings{
                .tolerance = kPressureTolerance,
                .max_iterations = kPressureMaxIterations,
                // as GasSolver's
                .coarse_correction =
                    space == fl::MultigridCG::CoarseSpace::aggregation ? 1.8 : 1.0,
                .coarse_space = space});
        const std::vector<double> rhs = projection_rhs(gas, psolver);
        std::vector<double> x(rhs.size());
        std::vector<double> ptimes;
        fl::SolveReport prep;
        for (int r = 0; r < opt.pressure_repeats; ++r) {
          std::fill(x.begin(), x.end(), 0.0);
          t0 = Clock::now();
          prep = psolver.solve(rhs, x);
          ptimes.push_back(seconds_since(t0));
        }
        const double psec = clog::bench::median(ptimes);

        const auto budget0 = Clock::now();
        int warmup = 0;  // at least one warm-up step, then stop warming up after half the budget
        while (warmup < opt.warmup &&
               (warmup == 0 || seconds_since(budget0) < 0.5 * opt.max_seconds)) {
          gas.step(kDt);
          ++warmup;
        }
        int timed = 0;
        double total = 0.0, p_it = 0.0, m_it = 0.0;
        while (timed < opt.steps &&
               (timed == 0 || seconds_since(budget0) + total / timed < opt.max_seconds)) {
          t0 = Clock::now();
          const fl::GasStepReport rep = gas.step(kDt);
          total += seconds_since(t0);
          p_it += rep.pressure.iterations;
          for (const auto& m : rep.momentum) m_it += m.iterations;
          ++timed;
        }
        const double step_s = total / timed;
        csv << name(space) << ',' << h_rp << ',' << gas.grid().cell_count() << ',' << t << ','
            << construct << ',' << warmup << ',' << timed << ',' << step_s << ',' << p_it / timed
            << ',' << m_it / timed << ',' << psec << ',' << prep.iterations << ','
            << prep.relative_residual << ',' << psolver.level_count() << '\n';
        csv.flush();
        std::printf("%13s %6g %9zu %3d %9.3f %6d %10.4f %7.1f %7.1f %10.4f %7d %9s\n",
                    name(space), h_rp, gas.grid().cell_count(), t, construct, timed, step_s,
                    p_it / timed, m_it / timed, psec, prep.iterations,
                    clog::bench::load_average().c_str());
        std::fflush(stdout);
      }
  std::printf("wrote %s\n", path.string().c_str());
}

void cylinder_accuracy(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "fluid_cylinder.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  omp_set_num_threads(1);
  clog::bench::wait_idle_or_warn(opt.wait_idle);
  csv << clog::bench::csv_header("1") << ", tolerance=" << kCylinderTolerance
      << ", reference=Sangani & Acrivos 1982 Table 1\n";
  csv << "solid_fraction,cells_per_diameter,requested_cells_per_diameter,drag_over_mu_U,"
         "reference,relative_error,steps,converged,seconds\n";
  std::printf("%5s %6s %6s %10s %9s %11s %6s %4s %9s\n", "c", "N", "N_req", "F/(muU)", "ref",
              "rel_error", "steps", "conv", "seconds");
  for (double c : {0.2, 0.5}) {
    for (double n : opt.cylinder_n) {
      const auto t0 = Clock::now();
      fl::CylinderArrayResult r{};
      try {
        r = fl::solve_cylinder_array(c, n, kCylinderTolerance);
      } catch (const clog::Error& e) {  // the rounded grid can leave < 4 cells per diameter
        std::printf("%5g %6s %6g skipped: %s\n", c, "-", n, e.what());
        continue;
      }
      const double sec = seconds_since(t0);
      const double ref = sangani_acrivos(c), err = r.drag_per_length_over_mu_U / ref - 1.0;
      csv << c << ',' << r.cells_per_diameter << ',' << n << ',' << r.drag_per_length_over_mu_U
          << ',' << ref << ',' << err << ',' << r.steps << ',' << (r.converged ? 1 : 0) << ','
          << sec << '\n';
      csv.flush();
      std::printf("%5g %6.2f %6g %10.3f %9.2f %11.3e %6d %4d %9.3f\n", c, r.cells_per_diameter, n,
                  r.drag_per_length_over_mu_U, ref, err, r.steps, r.converged ? 1 : 0, sec);
      std::fflush(stdout);
    }
  }
  std::printf("wrote %s\n", path.string().c_str());
}

void steady_pore(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "fluid_steady.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  constexpr int threads = 2;
  omp_set_num_threads(threads);
  csv << clog::bench::csv_header(std::to_string(threads))
      << ", pore=300x30x40 r_p, solve_steady(1e-8, 400), dt=viscous time\n";
  csv << "coarse_space,spacing_rp,cells,threads,steps,converged,velocity_change,seconds,pressure_"
         "drop_pa\n";
  std::printf("%13s %6s %9s %6s %4s %11s %9s %12s\n", "coarse", "h/r_p", "cells", "steps", "conv",
              "dv", "seconds", "dP_Pa");
  const Pore pore;
  for (double h_rp : opt.steady_spacings)
    for (const auto space : coarse_spaces(opt)) {
      clog::bench::wait_idle_or_warn(opt.wait_idle);
      const auto t0 = Clock::now();
      fl::GasSolver gas = pore.make(h_rp * kRp, space);
      const fl::SteadyReport r = gas.solve_steady(1e-8, 400);
      const double sec = seconds_since(t0);
      const double dp = gas.pressure_drop(0);
      csv << name(space) << ',' << h_rp << ',' << gas.grid().cell_count() << ',' << threads << ','
          << r.steps << ',' << (r.converged ? 1 : 0) << ',' << r.velocity_change << ',' << sec
          << ',' << dp << '\n';
      csv.flush();
      std::printf("%13s %6g %9zu %6d %4d %11.3e %9.2f %12.5g\n", name(space), h_rp,
                  gas.grid().cell_count(), r.steps, r.converged ? 1 : 0, r.velocity_change, sec,
                  dp);
      std::fflush(stdout);
    }
  std::printf("wrote %s\n", path.string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::printf("%s\n", clog::bench::csv_header(list_text(opt.threads)).c_str());
  if (opt.pore) pore_steps(opt);
  if (opt.cylinder) cylinder_accuracy(opt);
  if (opt.steady) steady_pore(opt);
  return 0;
}
