// =================================================================================================
// Example 03 — the Coulomb field of a set of charges, from a CSV file
// =================================================================================================
//
// What this example shows
// -----------------------
// The one interface of clog::electrostatics (FieldSolver) behind a small tool: read charges,
// pick a method, write the field and potential at every charge, and optionally check the result
// against the exact direct sum.
//
//   build/bin/clog_field --method direct|ewald|fmm|pme|auto --input particles.csv
//        --output field.csv [--accuracy 1e-6] [--box LX LY LZ] [--periodic none|yz|xyz]
//        [--permittivity 8.854e-12] [--check] [--allow-long]      (--help lists them all)
//
// Input CSV: header x,y,z,q (SI) and optionally a column r (radii: overlap treatment of the
// direct sum), read by io::CsvTable (other columns, non-finite cells and negative radii are
// refused with the file, line and column). A direct sum or classic Ewald estimated to take more
// than a minute is refused unless --allow-long is given. Output CSV: header Ex,Ey,Ez,phi, one row per input particle in input order.
// Methods: direct and fmm (open boundaries, --periodic none); ewald and pme (--periodic xyz, the
// box [0, LX]×[0, LY]×[0, LZ] periodic; or --periodic yz, the paper's scene: periodic in y and z
// with periods LY, LZ, open in x, the charges within LX of the smallest x). auto picks the direct
// sum for small open systems and the FMM above clog::electrostatics::fmm_crossover_charges(accuracy), and
// PME (Ewald for fewer than 1000 charges) for periodic ones. --check compares the field with the
// exact direct sum on a sample of up to 1000 charges (open boundaries only).
//
// Builds on: nothing beyond reading a CSV. Expected output: README.md beside this file.
// =================================================================================================

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <clog/core.hpp>
#include <clog/electrostatics.hpp>
#include <clog/io.hpp>

using namespace clog;
using namespace clog::electrostatics;

namespace {

struct Options {
  std::string method = "auto", input, output, periodic = "none";
  double accuracy = 1e-6, permittivity = units::vacuum_permittivity;
  Vec3 box = Vec3::Zero();
  bool check = false, allow_long = false;
};

Options parse(int argc, char** argv, bool& help) {
  Options o;
  io::CommandLine cli("clog_field", "The Coulomb field and potential at every charge of a CSV file (x,y,z,q[,r], SI).");
  cli.add("--input", o.input, "CSV file of charges: columns x,y,z,q and optionally r (m, m, m, C, m)").metavar("FILE").required();
  cli.add("--output", o.output, "CSV file written: Ex,Ey,Ez,phi per charge, in input order").metavar("FILE").required();
  cli.add("--method", o.method, "how the field is computed").choices({"auto", "direct", "fmm", "ewald", "pme"});
  cli.add("--accuracy", o.accuracy, "requested relative field error of fmm, ewald and pme").range(min_accuracy, max_accuracy);
  cli.add("--periodic", o.periodic, "periodic axes: none (open), yz (the paper's slab) or xyz").choices({"none", "yz", "xyz"});
  cli.add("--box", o.box, "box lengths LX LY LZ (m); needed with --periodic").above(0.0).metavar("LX LY LZ");
  cli.add("--permittivity", o.permittivity, "permittivity of the gas (F/m)").above(0.0);
  cli.flag("--check", o.check, "compare with the exact direct sum on a sample of up to 1000 charges (open boundaries)");
  cli.flag("--allow-long", o.allow_long, "run even when the estimated time exceeds a minute");
  help = !cli.parse(argc, argv);
  if (!help && o.periodic != "none" && !cli.given("--box"))
    throw Error(fmt::format("clog_field: option --periodic {} needs --box LX LY LZ (the periods)", o.periodic));
  return o;
}

// Step 1: read x,y,z,q[,r] in any column order (radii: the overlap treatment of the direct sum).
struct Charges {
  std::vector<Vec3> x;
  std::vector<double> q, r;
};

Charges read_charges(const std::string& path) {
  const auto t = io::CsvTable::read(path, {{"x"}, {"y"}, {"z"}, {"q", true, -1.0, 1.0, "charge, C"},
                                           {"r", false, 0.0, 1.0, "radius, m"}});
  Charges c;
  for (std::size_t i = 0; i < t.rows(); ++i) c.x.emplace_back(t.column("x")[i], t.column("y")[i], t.column("z")[i]);
  c.q = t.column("q");
  if (t.has("r")) c.r = t.column("r");
  return c;
}

// Before a long computation: its estimated time, and a refusal unless --allow-long was given.
void check_cost(const Options& o, const Charges& c, const std::string& method) {
  const double n = double(c.x.size());
  // One core's rates on the project's machine (benchmarks/README.md): the direct sum 2.2e9 pair
  // terms per second; Ewald's real space visits about half the box per charge (r_c = L/2) at
  // about 1e8 pair terms per second (erfc and exp per pair).
  double seconds = 0.0;
  std::string what;
  if (method == "direct sum") seconds = n * n / 2.2e9, what = fmt::format("the direct sum over {} charges ({:.2g} pair terms)", c.x.size(), n * n);
  if (method == "ewald") seconds = 0.52 * n * n / 1e8, what = fmt::format("classic Ewald over {} charges ({:.2g} real-space pair terms)", c.x.size(), 0.52 * n * n);
  io::confirm_cost("clog_field", what, seconds, o.allow_long, "--allow-long", "or use --method fmm or pme");
}

// Step 2: the method, through the library's one selection function.
std::unique_ptr<FieldSolver> make_solver(const Options& o, const Charges& c) {
  FieldMethodParams p{.method = o.method, .accuracy = o.accuracy, .permittivity = o.permittivity,
                      .expected_charges = c.x.size()};
  p.periodicity = o.periodic == "none" ? Periodicity::none : o.periodic == "yz" ? Periodicity::yz : Periodicity::xyz;
  if (p.periodicity != Periodicity::none) {
    if (!(o.box.minCoeff() > 0)) throw Error("--periodic " + o.periodic + " needs --box LX LY LZ (all > 0)");
    p.box_hi = o.box;
    if (p.periodicity == Periodicity::yz) {  // open x: the charges' range, at least LX wide
      double lo = c.x.empty() ? 0.0 : c.x[0][0], hi = lo;
      for (const Vec3& x : c.x) lo = std::min(lo, x[0]), hi = std::max(hi, x[0]);
      p.box_lo[0] = lo;
      p.box_hi[0] = lo + std::max(o.box[0], hi - lo);
    }
  }
  return make_field_solver(p);
}

// The method's parameters, for the log.
void describe(const FieldSolver& solver, const Options& o) {
  if (auto* fmm = dynamic_cast<const FastMultipole*>(&solver)) {
    const auto s = fmm->stats();
    const std::string estimate = s.estimated_error >= 0.0
                                     ? fmt::format("estimated error {:.2e} ({} far-field passes)", s.estimated_error, s.far_passes)
                                     : std::string("order given, error not estimated");
    fmt::print(stderr, "  fmm: order {}, opening angle {}, leaf size {} (accuracy {}, {}); {} cells, {} M2L, "
               "{:.3g} near pairs; phases tree {:.3g} s, near {:.3g} s, far {:.3g} s, error control {:.3g} s\n",
               fmm->order(), fmm->opening_angle(), fmm->leaf_size(), o.accuracy, estimate, s.cells, s.m2l,
               double(s.p2p_pairs), s.seconds_tree, s.seconds_near, s.seconds_far, s.seconds_sample);
  }
  const FieldSolver* inner = &solver;
  if (auto* slab = dynamic_cast<const SlabEwald*>(&solver)) {
    fmt::print(stderr, "  periodic yz: vacuum gap {:.6g} m along x (accuracy {})\n", slab->gap(), o.accuracy);
    inner = &slab->inner();
  }
  if (auto* pme = dynamic_cast<const ParticleMeshEwald*>(inner))
    fmt::print(stderr, "  pme: grid {}×{}×{}, order {} (accuracy {})\n", pme->grid()[0], pme->grid()[1],
               pme->grid()[2], pme->order(), o.accuracy);
  if (auto* ewald = dynamic_cast<const Ewald*>(inner))
    fmt::print(stderr, "  ewald: alpha = {:.6g} 1/m, r_c = {:.6g} m, k_max = {:.6g} 1/m (accuracy {})\n",
               ewald->splitting(), ewald->real_cutoff(), ewald->reciprocal_cutoff(), o.accuracy);
}

}  // namespace

int main(int argc, char** argv) try {
  bool help = false;
  const Options o = parse(argc, argv, help);
  if (help) return 0;
  const Charges c = read_charges(o.input);
  auto solver = make_solver(o, c);
  check_cost(o, c, solver->name());
  std::vector<Vec3> E(c.x.size());
  std::vector<double> phi(c.x.size());

  // Step 3: compute, timed.
  const auto t0 = std::chrono::steady_clock::now();
  solver->compute({c.x, c.q, c.r}, E, phi);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print(stderr, "clog_field: {} charges, method {}, {:.4g} s\n", c.x.size(), solver->name(), seconds);
  describe(*solver, o);

  // Step 4: the check against the exact direct sum on a sample (open boundaries only): every
  // k-th charge, at most 1000 targets, each summed over all charges (the overlap treatment of
  // DirectSum included).
  if (o.check) {
    if (o.periodic != "none") {
      fmt::print(stderr, "  --check: the direct sum is open-boundary; nothing to compare with\n");
    } else {
      const std::size_t n = c.x.size(), stride = std::max<std::size_t>(1, n / 1000);
      std::vector<Vec3> got, want;
      for (std::size_t i = 0; i < n; i += stride) {
        Vec3 e = Vec3::Zero();
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          const Vec3 d = c.x[i] - c.x[j];
          const double r2 = d.squaredNorm(), s = c.r.empty() ? 0.0 : c.r[i] + c.r[j];
          const double rho2 = std::max(r2, s * s);
          if (rho2 > 0) e += c.q[j] / (rho2 * std::sqrt(rho2)) * d;
        }
        want.push_back(e / (4.0 * units::pi * o.permittivity));
        got.push_back(E[i]);
      }
      double num = 0, den = 0;
      for (std::size_t k = 0; k < got.size(); ++k) num += (got[k] - want[k]).squaredNorm(), den += want[k].squaredNorm();
      fmt::print(stderr, "  --check: relative L2 field error against the direct sum on {} charges: {:.3e}\n",
                 got.size(), den > 0 ? std::sqrt(num / den) : 0.0);
    }
  }

  // Step 5: the output, written atomically.
  std::string text = "Ex,Ey,Ez,phi\n";
  for (std::size_t i = 0; i < E.size(); ++i)
    text += fmt::format("{},{},{},{}\n", E[i][0], E[i][1], E[i][2], phi[i]);
  io::write_file_atomically(o.output, text);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
