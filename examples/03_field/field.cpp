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
//        [--permittivity 8.854e-12] [--check]
//
// Input CSV: header x,y,z,q (SI) and optionally a column r (radii: overlap treatment of the
// direct sum). Output CSV: header Ex,Ey,Ez,phi, one row per input particle in input order.
// Methods available now: direct (open boundaries), ewald and pme (--periodic xyz, --box needed).
// fmm and the paper's mixed periodicity (yz) are planned (issue 4) and refused clearly.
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
  double accuracy = 1e-6, permittivity = 8.854e-12;
  Vec3 box = Vec3::Zero();
  bool check = false;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) throw Error(fmt::format("option {} needs a value", key));
      return argv[++a];
    };
    if (key == "--method") o.method = value();
    else if (key == "--input") o.input = value();
    else if (key == "--output") o.output = value();
    else if (key == "--accuracy") o.accuracy = std::stod(value());
    else if (key == "--permittivity") o.permittivity = std::stod(value());
    else if (key == "--periodic") o.periodic = value();
    else if (key == "--box") for (int k = 0; k < 3; ++k) o.box[k] = std::stod(value());
    else if (key == "--check") o.check = true;
    else throw Error(fmt::format("unknown option '{}' (see the header of field.cpp)", key));
  }
  if (o.input.empty() || o.output.empty()) throw Error("--input and --output are required");
  if (o.periodic != "none" && o.periodic != "yz" && o.periodic != "xyz")
    throw Error(fmt::format("--periodic {} is not one of none, yz, xyz", o.periodic));
  return o;
}

// Step 1: read x,y,z,q[,r] in any column order.
struct Charges {
  std::vector<Vec3> x;
  std::vector<double> q, r;
};

Charges read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot open '{}'", path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return int(k);
    return -1;
  };
  const int cx = column("x"), cy = column("y"), cz = column("z"), cq = column("q"), cr = column("r");
  if (cx < 0 || cy < 0 || cz < 0 || cq < 0)
    throw Error(fmt::format("'{}': the header needs columns x,y,z,q (and optionally r)", path));
  Charges c;
  std::vector<double> v(names.size());
  for (std::size_t row = 1; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    for (auto& value : v) {
      std::string cell;
      if (!std::getline(ss, cell, ',')) throw Error(fmt::format("'{}' row {}: too few columns", path, row));
      value = std::stod(cell);
    }
    c.x.emplace_back(v[cx], v[cy], v[cz]);
    c.q.push_back(v[cq]);
    if (cr >= 0) c.r.push_back(v[cr]);
  }
  return c;
}

// Step 2: the method. "auto" picks what the boundary conditions need.
std::unique_ptr<FieldSolver> make_solver(const Options& o) {
  std::string method = o.method;
  if (method == "auto") method = o.periodic == "none" ? "direct" : "pme";
  if (method == "direct") {
    if (o.periodic != "none") throw Error("--method direct has open boundaries: use --periodic none");
    return std::make_unique<DirectSum>(o.permittivity);
  }
  if (method == "ewald") {
    if (o.periodic != "xyz")
      throw Error("--method ewald needs --periodic xyz (the mixed yz periodicity is not implemented yet)");
    return std::make_unique<Ewald>(EwaldParams{.box = o.box, .permittivity = o.permittivity, .accuracy = o.accuracy});
  }
  if (method == "pme") {
    if (o.periodic != "xyz") throw Error("--method pme needs --periodic xyz");
    return std::make_unique<ParticleMeshEwald>(
        PmeParams{.ewald = {.box = o.box, .permittivity = o.permittivity, .accuracy = o.accuracy}});
  }
  if (method == "fmm")
    throw Error("--method fmm is not implemented yet (issue 4); use direct, ewald or pme");
  throw Error(fmt::format("--method {} is not one of direct, ewald, fmm, pme, auto", method));
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  const Charges c = read_csv(o.input);
  auto solver = make_solver(o);
  std::vector<Vec3> E(c.x.size());
  std::vector<double> phi(c.x.size());

  // Step 3: compute, timed.
  const auto t0 = std::chrono::steady_clock::now();
  solver->compute({c.x, c.q, c.r}, E, phi);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print(stderr, "clog_field: {} charges, method {}, {:.4g} s\n", c.x.size(), solver->name(), seconds);
  if (auto* pme = dynamic_cast<ParticleMeshEwald*>(solver.get()))
    fmt::print(stderr, "  pme: grid {}×{}×{} (accuracy {})\n", pme->grid()[0], pme->grid()[1], pme->grid()[2], o.accuracy);
  if (auto* ewald = dynamic_cast<Ewald*>(solver.get()))
    fmt::print(stderr, "  ewald: alpha = {:.6g} 1/m, r_c = {:.6g} m, k_max = {:.6g} 1/m (accuracy {})\n",
               ewald->splitting(), ewald->real_cutoff(), ewald->reciprocal_cutoff(), o.accuracy);

  // Step 4: the check against the exact direct sum (open boundaries only).
  if (o.check) {
    if (o.periodic != "none") {
      fmt::print(stderr, "  --check: the direct sum is open-boundary; nothing to compare with\n");
    } else {
      std::vector<Vec3> E_ref(c.x.size());
      DirectSum(o.permittivity).compute({c.x, c.q, c.r}, E_ref, {});
      double num = 0, den = 0;
      for (std::size_t i = 0; i < E.size(); ++i) num += (E[i] - E_ref[i]).squaredNorm(), den += E_ref[i].squaredNorm();
      fmt::print(stderr, "  --check: relative L2 field error against the direct sum {:.3e}\n",
                 den > 0 ? std::sqrt(num / den) : 0.0);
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
