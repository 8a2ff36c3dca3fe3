/// @file
/// Electrostatic field methods (clog::electrostatics): their cost against N, and the price of
/// accuracy.
///
/// Scaling: uniform random charges (q uniform in [-1, 1] fC) at uniform random positions in a cube
/// of edge L = 10 um × N^(1/3) (fixed number density).
///   direct    DirectSum, open boundaries, N = 1e3 ... 1e5;
///   fmm       FastMultipole at requested accuracy 1e-6 (order from the rule), N = 1e3 ... 1e6;
///   fmm_p23   FastMultipole with order 23 at the default opening angle 0.65 and accuracy 1e-7
///             (one Newton step in the near field; measured error ≈ 1e-7 on these sets: the
///             anchors' accuracy), N = 1e3 ... 1e6;
///   pme       ParticleMeshEwald, the cube fully periodic, accuracy 1e-6, N = 1e3 ... 1e5;
///   slab_pme  SlabEwald (periodic y, z; open x) with PME, accuracy 1e-6, N = 1e3 ... 1e5;
/// each at 1 and 2 OpenMP threads. seconds is the median wall time of one compute() after the
/// first (at least 3 calls and 0.3 s in all, or a single call when it takes over 1 s; the solver
/// is constructed, FFTW plans included, outside the clock; the FMM's tree is rebuilt at every
/// call); first_call_seconds is the first call (allocation and first touch of the buffers). For the open
/// methods achieved_error is the relative L2 field error against the exact sum on 200 sampled
/// charges. A point whose time, extrapolated from the previous size (as N² for direct, N for the
/// others), would exceed --max-seconds is skipped and said so on stdout.
///
/// Accuracy, open: N = 20000 uniform charges (as above), reference DirectSum; fmm at requested
/// accuracy 1e-2 ... 1e-10, and fmm_order at orders 2 ... 32 (the knob set directly, near field in full precision), 1 thread.
/// Accuracy, periodic: N = 2000 charges of one sign (q uniform in [0.5, 1.5] fC) at uniform random
/// positions in the periodic box 4 × 2 × 3 m (elongated; the net charge is neutralised by the
/// uniform background). Reference: Ewald at accuracy 1e-12 (min_accuracy). Ewald and PME at 1e-2 ... 1e-10.
/// Accuracy, periodic yz: N = 2000 charges of one sign in the paper's box 300 × 30 × 40 um (open
/// x), reference SlabEwald with classic Ewald at 1e-12; slab_ewald and slab_pme at 1e-2 ... 1e-10.
/// achieved_error = ||E - E_ref||_2 / ||E_ref||_2 over all charges, seconds as above, 1 thread.
///
/// FMM price of accuracy at the anchors' sizes (fmm_price): N = 1e4, 1e5 and 1e6, requests 1e-3 …
/// 1e-10, 1 and 2 threads; see fmm_price().
///
/// The "auto" crossover with the direct sum (fmm_crossover): see fmm_crossover().
///
/// Usage: clog_bench_field [--out DIR] [--max-n N] [--max-seconds S] [--wait-idle S]
///                         [--part all|scaling|accuracy|price|crossover]
/// Writes DIR/field_scaling.csv (method,n,threads,seconds,first_call_seconds,achieved_error) and
/// DIR/field_accuracy.csv (method,requested_accuracy,achieved_error,seconds,parameters) and prints
/// both tables.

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
#include "clog/electrostatics/fast_multipole.hpp"
#include "clog/electrostatics/field_method.hpp"
#include "clog/electrostatics/particle_mesh_ewald.hpp"
#include "clog/electrostatics/slab_ewald.hpp"

#include "bench_common.hpp"

namespace {

using clog::Vec3;
using Clock = std::chrono::steady_clock;
namespace es = clog::electrostatics;

constexpr double permittivity = 8.854e-12;  // F/m (vacuum; the value does not matter here)
constexpr double pme_scaling_accuracy = 1e-6;
constexpr double reference_accuracy = clog::electrostatics::min_accuracy;  // 1e-12, the finest request any method takes
constexpr int accuracy_n = 2000;
constexpr double direct_sizes[] = {1e3, 3e3, 1e4, 3e4, 1e5};
constexpr double fmm_sizes[] = {1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6};
constexpr double pme_sizes[] = {1e3, 3e3, 1e4, 3e4, 1e5};
constexpr int open_accuracy_n = 20000;
constexpr int sampled_targets = 200;
constexpr int thread_counts[] = {1, 2};

struct Options {
  std::string out = ".";
  double max_n = 1e6;
  double max_seconds = 40.0;
  int wait_idle = 0;
  std::string part = "all";
};

Options parse(int argc, char** argv) {
  Options o;
  clog::io::CommandLine cli("clog_bench_field", "Field methods: time against N, and the price of accuracy "
                                                "(error against time) of each method.");
  clog::bench::add_common_options(cli, o.out, o.wait_idle);
  cli.add("--max-n", o.max_n, "largest number of charges").range(10, 1e8);
  cli.add("--max-seconds", o.max_seconds, "skip a method once one run takes longer than this").range(0.0, 86400).above(0.0);
  cli.add("--part", o.part, "which tables to make").choices({"all", "scaling", "accuracy", "price", "crossover"});
  clog::bench::parse_or_exit(cli, argc, argv);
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

/// Median wall time of one solver.compute(charges) (field and potential) after the first call (>= 3 calls and >= 0.3 s,
/// or one call when it takes over 1 s), as in the later steps of a simulation; the first call
/// (allocation and first touch of the buffers, FFTW plans) is timed apart into *first. The
/// field of the last call is left in `field`.
double time_compute(es::FieldSolver& solver, const Charges& c, std::vector<Vec3>& field,
                    double* first = nullptr) {
  field.assign(c.position.size(), Vec3::Zero());
  std::vector<double> potential(c.position.size());  // field and potential, as the anchors
  const auto t_first = Clock::now();
  solver.compute(c.set(), field, potential);
  if (first) *first = std::chrono::duration<double>(Clock::now() - t_first).count();
  std::vector<double> t;
  double total = 0.0;
  while (t.size() < 3 || (total < 0.3 && t.size() < 1000)) {
    const auto t0 = Clock::now();
    solver.compute(c.set(), field, potential);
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

/// The relative L2 error of `field` over all charges, exact when `sample` holds every charge,
/// else estimated on it (random, seeded, independent of the FMM's own sample):
/// [(N/S) Σ_sample |E − E_exact|²]^{1/2} over [Σ_all |E|²]^{1/2} (the norm from `field` itself: a
/// sample would miss the closest pairs that dominate it).
double sampled_error_all_norm(const Charges& c, const std::vector<Vec3>& field, const std::vector<std::size_t>& sample,
                              const std::vector<Vec3>& exact) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < sample.size(); ++k) num += (field[sample[k]] - exact[k]).squaredNorm();
  for (const Vec3& e : field) den += e.squaredNorm();
  return std::sqrt(double(c.position.size()) / double(sample.size()) * num / den);
}

/// The exact open-boundary field at the charges `sample` (direct sum, OpenMP over the sample).
std::vector<Vec3> exact_at(const Charges& c, const std::vector<std::size_t>& sample) {
  const double k = 1.0 / (4.0 * 3.14159265358979323846 * permittivity);
  std::vector<Vec3> exact(sample.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t s = 0; s < sample.size(); ++s) {
    const std::size_t i = sample[s];
    Vec3 e = Vec3::Zero();
    for (std::size_t j = 0; j < c.position.size(); ++j) {
      if (j == i) continue;
      const Vec3 d = c.position[i] - c.position[j];
      const double r2 = d.squaredNorm();
      e += c.charge[j] / (r2 * std::sqrt(r2)) * d;
    }
    exact[s] = k * e;
  }
  return exact;
}

/// Relative L2 error of `field` against the exact open-boundary sum on `count` charges taken at a
/// fixed stride (the norm over the same charges).
double sampled_error(const Charges& c, const std::vector<Vec3>& field, int count) {
  const std::size_t n = c.position.size(), stride = std::max<std::size_t>(1, n / std::size_t(count));
  std::vector<std::size_t> sample;
  for (std::size_t i = 0; i < n; i += stride) sample.push_back(i);
  const std::vector<Vec3> exact = exact_at(c, sample);
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < sample.size(); ++k)
    num += (field[sample[k]] - exact[k]).squaredNorm(), den += exact[k].squaredNorm();
  return std::sqrt(num / den);
}

/// The FMM's price of accuracy at the anchors' sizes (issue 14): N = 1e4, 1e5 and 1e6 uniform
/// charges (as in the scaling runs), requests 1e-3 … 1e-10 with the error control, 1 and 2 threads.
/// Writes DIR/fmm_price.csv (n,threads,requested_accuracy,achieved_error,estimated_error,order,
/// passes,seconds,first_call_seconds,near_seconds,far_seconds,modeled_near_seconds,
/// modeled_far_seconds,parameters): seconds a later call (from the third on: one pass from the
/// last call's order; the second may choose θ and the leaf again), first_call_seconds the first
/// (the cost model's choice, pilot and final passes); the measured near and far phases of the
/// later call beside the cost model's prediction of them.
void fmm_price(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "fmm_price.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  std::vector<int> threads(std::begin(thread_counts), std::end(thread_counts));
  csv << clog::bench::csv_header(clog::bench::join_threads(threads))
      << ", charges uniform in [-1;1] fC in a cube of edge 10 um N^(1/3), field and potential; "
         "achieved_error over all charges against the direct sum (N = 1e6: estimated on 20000 random charges)\n";
  csv << "n,threads,requested_accuracy,achieved_error,estimated_error,order,passes,seconds,first_call_seconds,"
         "near_seconds,far_seconds,modeled_near_seconds,modeled_far_seconds,parameters\n";
  csv.precision(6);
  std::printf("%8s %7s %9s %14s %14s %5s %6s %9s %10s\n", "n", "threads", "requested", "achieved", "estimated",
              "order", "passes", "seconds", "first call");
  for (const double nd : {1e4, 1e5, 1e6}) {
    if (nd > opt.max_n) break;
    const auto n = std::size_t(nd);
    const Charges c = random_charges(n, Vec3::Constant(1e-5 * std::cbrt(nd)), -1e-15, 1e-15, 17);
    // the reference: every charge up to 1e5 (the exact relative L2 error), 20 000 random ones above
    std::vector<std::size_t> sample;
    if (n <= 100000) {
      for (std::size_t i = 0; i < n; ++i) sample.push_back(i);
    } else {
      std::mt19937_64 rng(5);
      sample.resize(20000);
      for (std::size_t& i : sample) i = std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    }
    omp_set_num_threads(2);
    const std::vector<Vec3> exact = exact_at(c, sample);
    std::vector<Vec3> field;
    for (const int t : thread_counts) {
      omp_set_num_threads(t);
      for (int e = 3; e <= 10; ++e) {
        clog::bench::wait_idle_or_warn(opt.wait_idle);
        es::FastMultipole fmm({.permittivity = permittivity, .accuracy = std::pow(10.0, -e)});
        // the first call; then one more, in which the cost model may choose again with the
        // error constant the first measured (FastMultipole, "Cost"); then the later calls
        std::vector<double> potential(n);
        field.assign(n, Vec3::Zero());
        const auto t0 = Clock::now();
        fmm.compute(c.set(), field, potential);
        const double first = std::chrono::duration<double>(Clock::now() - t0).count();
        fmm.compute(c.set(), field, potential);
        const double seconds = time_compute(fmm, c, field);
        const double err = sampled_error_all_norm(c, field, sample, exact);
        const auto st = fmm.stats();
        char params[96];
        std::snprintf(params, sizeof params, "theta=%g leaf=%d", fmm.opening_angle(), fmm.leaf_size());
        csv << n << "," << t << "," << std::pow(10.0, -e) << "," << err << "," << st.estimated_error << ","
            << fmm.order() << "," << st.far_passes << "," << seconds << "," << first << "," << st.seconds_near << ","
            << st.seconds_far << "," << st.modeled_seconds_near << "," << st.modeled_seconds_far << "," << params << "\n"
            << std::flush;
        std::printf("%8zu %7d %9.0e %14.3e %14.3e %5d %6d %9.4g %10.4g  %s\n", n, t, std::pow(10.0, -e), err,
                    st.estimated_error, fmm.order(), st.far_passes, seconds, first, params);
        std::fflush(stdout);
      }
    }
  }
  omp_set_num_threads(1);
}

/// The "auto" crossover (issue 14): for requests 1e-3, 1e-6 and 1e-8, the direct sum and a later
/// FMM call (1 thread) on N = 1000 … 24 000 uniform charges, beside the cost model's FMM time
/// (FastMultipole::modeled_seconds) and the crossover "auto" takes from it
/// (fmm_crossover_charges). Writes DIR/fmm_crossover.csv
/// (requested_accuracy,n,direct_seconds,fmm_seconds,modeled_fmm_seconds,modeled_direct_seconds,auto_crossover).
void fmm_crossover(const Options& opt) {
  const auto path = std::filesystem::path(opt.out) / "fmm_crossover.csv";
  std::ofstream csv = clog::bench::open_csv(path);
  if (!csv) std::exit(1);
  csv << clog::bench::csv_header("1") << ", charges uniform in [-1;1] fC in a cube of edge 10 um N^(1/3), field and potential\n";
  csv << "requested_accuracy,n,direct_seconds,fmm_seconds,modeled_fmm_seconds,modeled_direct_seconds,auto_crossover\n";
  csv.precision(6);
  omp_set_num_threads(1);
  std::printf("%9s %7s %10s %10s %10s %10s %9s\n", "requested", "n", "direct", "fmm", "model fmm", "model dir", "crossover");
  for (const double accuracy : {1e-3, 1e-6, 1e-8}) {
    const std::size_t crossover = es::fmm_crossover_charges(accuracy);
    for (const std::size_t n : {1000, 2000, 3000, 4000, 6000, 8000, 12000, 16000, 24000}) {
      clog::bench::wait_idle_or_warn(opt.wait_idle);
      const Charges c = random_charges(n, Vec3::Constant(1e-5 * std::cbrt(double(n))), -1e-15, 1e-15, 23);
      std::vector<Vec3> field;
      es::DirectSum direct(permittivity);
      const double direct_seconds = time_compute(direct, c, field);
      es::FastMultipole fmm({.permittivity = permittivity, .accuracy = accuracy});
      const double fmm_seconds = time_compute(fmm, c, field);
      es::FastMultipole model({.permittivity = permittivity, .accuracy = accuracy});
      const double modeled = model.modeled_seconds(c.set());
      const double modeled_direct = es::FastMultipole::modeled_direct_seconds(double(n) * double(n - 1));
      csv << accuracy << "," << n << "," << direct_seconds << "," << fmm_seconds << "," << modeled << ","
          << modeled_direct << "," << crossover << "\n" << std::flush;
      std::printf("%9.0e %7zu %10.4g %10.4g %10.4g %10.4g %9zu\n", accuracy, n, direct_seconds, fmm_seconds, modeled,
                  modeled_direct, crossover);
      std::fflush(stdout);
    }
  }
  std::printf("wrote %s\n", path.c_str());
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
      << ", charges uniform in [-1;1] fC in a cube of edge 10 um N^(1/3), direct/fmm: open, pme: "
         "periodic, slab_pme: periodic yz; accuracy="
      << pme_scaling_accuracy << " (fmm_p23: order 23, accuracy 1e-7)\n";
  csv << "method,n,threads,seconds,first_call_seconds,achieved_error\n";
  csv.precision(6);
  std::printf("%-9s %8s %7s %11s %11s %14s\n", "method", "n", "threads", "seconds", "first call", "achieved_error");

  struct Method {
    const char* name;
    const double* sizes;
    std::size_t count;
    bool quadratic;
  };
  const Method methods[] = {{"direct", direct_sizes, std::size(direct_sizes), true},
                            {"fmm", fmm_sizes, std::size(fmm_sizes), false},
                            {"fmm_p23", fmm_sizes, std::size(fmm_sizes), false},
                            {"pme", pme_sizes, std::size(pme_sizes), false},
                            {"slab_pme", pme_sizes, std::size(pme_sizes), false}};
  std::vector<Vec3> field;
  for (const Method& m : methods)
    for (const int t : thread_counts) {
      clog::bench::wait_idle_or_warn(opt.wait_idle);
      omp_set_num_threads(t);
      double last_n = 0.0, last_s = 0.0;
      const std::string name = m.name;
      for (std::size_t k = 0; k < m.count; ++k) {
        const double nd = m.sizes[k];
        if (nd > opt.max_n) break;
        const auto n = std::size_t(nd);
        if (last_n > 0.0) {
          const double predicted = last_s * (nd / last_n) * (m.quadratic ? nd / last_n : 1.0);
          if (predicted > opt.max_seconds) {
            std::printf("%-9s %8zu %7d   skipped (predicted %.0f s > --max-seconds %g)\n", m.name,
                        n, t, predicted, opt.max_seconds);
            std::fflush(stdout);
            break;
          }
        }
        const double edge = 1e-5 * std::cbrt(nd);
        const Vec3 box = Vec3::Constant(edge);
        const Charges c = random_charges(n, box, -1e-15, 1e-15, 17 + unsigned(k));
        std::unique_ptr<es::FieldSolver> solver;
        if (name == "direct") {
          solver = std::make_unique<es::DirectSum>(permittivity);
        } else if (name == "fmm" || name == "fmm_p23") {
          es::FmmParams p;
          p.permittivity = permittivity;
          p.accuracy = pme_scaling_accuracy;
          if (name == "fmm_p23") p.order = 23, p.accuracy = 1e-7;
          solver = std::make_unique<es::FastMultipole>(p);
        } else if (name == "pme") {
          es::PmeParams p;
          p.ewald.box = box;
          p.ewald.permittivity = permittivity;
          p.ewald.accuracy = pme_scaling_accuracy;
          solver = std::make_unique<es::ParticleMeshEwald>(p);
        } else {
          es::SlabParams p;
          p.x_min = 0.0, p.x_max = edge, p.period_y = edge, p.period_z = edge;
          p.permittivity = permittivity;
          p.accuracy = pme_scaling_accuracy;
          solver = std::make_unique<es::SlabEwald>(p);
        }
        double first = 0.0;
        const double s = time_compute(*solver, c, field, &first);
        const bool open = name == "direct" || name == "fmm" || name == "fmm_p23";
        const double err = open && name != "direct" && t == 1 ? sampled_error(c, field, sampled_targets)
                                                              : std::nan("");
        csv << m.name << "," << n << "," << t << "," << s << "," << first << "," << err << "\n" << std::flush;
        std::printf("%-9s %8zu %7d %11.4g %11.4g %14.3e\n", m.name, n, t, s, first, err);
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
      << " s); fmm: n=" << open_accuracy_n << " uniform open, reference direct; slab: n=" << accuracy_n
      << " one sign in 300x30x40 um periodic yz, reference slab ewald 1e-12\n";
  csv << "method,requested_accuracy,achieved_error,seconds,parameters\n";
  csv.precision(6);
  std::printf("reference: ewald at %g, %s, %.3g s\n", reference_accuracy,
              ewald_description(reference).c_str(), ref_seconds);
  std::printf("%-10s %9s %14s %11s  %s\n", "method", "requested", "achieved_error", "seconds",
              "parameters");

  std::vector<Vec3> field;
  // open boundaries: the FMM against the direct sum
  {
    const Vec3 cube = Vec3::Constant(1e-5 * std::cbrt(double(open_accuracy_n)));
    const Charges o = random_charges(open_accuracy_n, cube, -1e-15, 1e-15, 99);
    std::vector<Vec3> ref(o.position.size());
    es::DirectSum(permittivity).compute(o.set(), ref, {});
    for (int e = 2; e <= 10; ++e) {
      es::FmmParams fp;
      fp.permittivity = permittivity;
      fp.accuracy = std::pow(10.0, -e);
      es::FastMultipole fmm(fp);
      const double s = time_compute(fmm, o, field);
      const double err = relative_l2_error(field, ref);
      char params[96];
      std::snprintf(params, sizeof params, "order=%d theta=%g leaf=%d n=%d", fmm.order(), fmm.opening_angle(),
                    fmm.leaf_size(), open_accuracy_n);
      csv << "fmm," << fp.accuracy << "," << err << "," << s << "," << params << "\n" << std::flush;
      std::printf("%-10s %9.0e %14.3e %11.4g  %s%s\n", "fmm", fp.accuracy, err, s, params,
                  err > fp.accuracy ? "  (above requested)" : "");
      std::fflush(stdout);
    }
    for (int order = 2; order <= 32; order += 2) {
      es::FmmParams fp;
      fp.permittivity = permittivity;
      fp.order = order;
      fp.accuracy = 1e-12;  // the near field in full precision: the error is the expansions' own
      es::FastMultipole fmm(fp);
      const double s = time_compute(fmm, o, field);
      const double err = relative_l2_error(field, ref);
      char params[96];
      std::snprintf(params, sizeof params, "order=%d theta=%g leaf=%d n=%d", fmm.order(), fmm.opening_angle(),
                    fmm.leaf_size(), open_accuracy_n);
      csv << "fmm_order,nan," << err << "," << s << "," << params << "\n" << std::flush;
      std::printf("%-10s %9s %14.3e %11.4g  %s\n", "fmm_order", "-", err, s, params);
      std::fflush(stdout);
    }
  }
  // periodic yz (the paper's box), against classic slab Ewald at 1e-12
  {
    const Vec3 paper(300e-6, 30e-6, 40e-6);
    const Charges o = random_charges(accuracy_n, paper, 0.5e-15, 1.5e-15, 7);
    es::SlabParams sp;
    sp.x_min = 0.0, sp.x_max = paper[0], sp.period_y = paper[1], sp.period_z = paper[2];
    sp.permittivity = permittivity;
    sp.accuracy = 1e-12;
    sp.mesh = false;
    std::vector<Vec3> ref(o.position.size());
    es::SlabEwald(sp).compute(o.set(), ref, {});
    for (const bool mesh : {false, true})
      for (int e = 2; e <= 10; ++e) {
        sp.accuracy = std::pow(10.0, -e);
        sp.mesh = mesh;
        es::SlabEwald slab(sp);
        const double s = time_compute(slab, o, field);
        const double err = relative_l2_error(field, ref);
        char params[64];
        std::snprintf(params, sizeof params, "gap=%.4g m n=%d", slab.gap(), accuracy_n);
        const char* name = mesh ? "slab_pme" : "slab_ewald";
        csv << name << "," << sp.accuracy << "," << err << "," << s << "," << params << "\n" << std::flush;
        std::printf("%-10s %9.0e %14.3e %11.4g  %s%s\n", name, sp.accuracy, err, s, params,
                    err > sp.accuracy ? "  (above requested)" : "");
        std::fflush(stdout);
      }
  }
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
      std::printf("%-10s %9.0e %14.3e %11.4g  %s%s\n", method, acc, err, s, params.c_str(),
                  err > acc ? "  (above requested)" : "");
      std::fflush(stdout);
    }
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  if (opt.part == "all" || opt.part == "scaling") scaling(opt);
  if (opt.part == "all" || opt.part == "accuracy") accuracy(opt);
  if (opt.part == "all" || opt.part == "price") fmm_price(opt);
  if (opt.part == "all" || opt.part == "crossover") fmm_crossover(opt);
  return 0;
}
