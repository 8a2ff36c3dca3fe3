// Classic Ewald against the Madelung constants of NaCl and CsCl (published to 15 digits), and its
// invariances.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;
using Approx = Catch::Detail::Approx;

namespace {
// ε such that 1/(4π ε) = 1: potentials in units of q/d.
const double unit_eps = 1.0 / (4.0 * units::pi);
}  // namespace

TEST_CASE("Ewald reproduces the NaCl Madelung constant to 1e-10") {
  // Rock salt: a cube of edge 2 with ions on the integer lattice, charge (−1)^(x+y+z);
  // nearest-neighbour distance 1. M = 1.747564594633182 (Glasser & Zucker, Theoretical
  // Chemistry 5, 67, 1980).
  std::vector<Vec3> x;
  std::vector<double> q;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        x.emplace_back(i, j, k);
        q.push_back((i + j + k) % 2 ? -1.0 : 1.0);
      }
  Ewald ewald({.box = Vec3(2, 2, 2), .permittivity = unit_eps, .accuracy = min_accuracy, .real_cutoff = 3.0});
  std::vector<Vec3> E(x.size());
  std::vector<double> phi(x.size());
  ewald.compute({x, q, {}}, E, phi);
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(-phi[i] * q[i] == Approx(1.747564594633182).epsilon(1e-10));
    CHECK(E[i].norm() < 1e-10);  // every ion sits at a centre of symmetry
  }
}

TEST_CASE("Ewald reproduces the CsCl Madelung constant") {
  // Ions at (0,0,0) and (½,½,½) of a unit cube; d = √3/2; M = 1.762674773070988 (Glasser & Zucker).
  const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.5)};
  const std::vector<double> q{1.0, -1.0};
  Ewald ewald({.box = Vec3(1, 1, 1), .permittivity = unit_eps, .accuracy = min_accuracy, .real_cutoff = 2.0});
  std::vector<Vec3> E(2);
  std::vector<double> phi(2);
  ewald.compute({x, q, {}}, E, phi);
  CHECK(-phi[0] * q[0] * std::sqrt(3.0) / 2.0 == Approx(1.762674773070988).epsilon(1e-10));
}

TEST_CASE("Ewald: translation invariance, E = −∇φ, and a net charge handled by the background") {
  Rng rng(2);
  const Vec3 box(3.0, 2.0, 2.5);
  std::vector<Vec3> x(30);
  std::vector<double> q(30);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(rng.uniform(0, 3), rng.uniform(0, 2), rng.uniform(0, 2.5));
    q[i] = rng.uniform(0.2, 1.0);  // all positive: net charge, as in the clogging scene
  }
  Ewald ewald({.box = box, .permittivity = unit_eps, .accuracy = 1e-12});
  std::vector<Vec3> E(x.size()), E2(x.size());
  std::vector<double> phi(x.size()), phi2(x.size());
  ewald.compute({x, q, {}}, E, phi);
  auto shifted = x;
  for (auto& p : shifted) p += Vec3(0.7, -1.3, 2.2);  // any translation of a periodic system
  ewald.compute({shifted, q, {}}, E2, phi2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK((E2[i] - E[i]).norm() < 1e-9 * E[i].norm() + 1e-12);
    CHECK(phi2[i] == Approx(phi[i]).epsilon(1e-9));
  }
  // Field against central differences of the potential, with a zero-charge probe (O(h²) ~ 1e-8).
  x.push_back(Vec3(1.1, 0.4, 1.9));
  q.push_back(0.0);
  E.resize(x.size());
  phi.resize(x.size());
  auto phi_at = [&](const Vec3& p) {
    x.back() = p;
    ewald.compute({x, q, {}}, E, phi);
    return phi.back();
  };
  const Vec3 p = x.back();
  phi_at(p);
  const Vec3 E_p = E.back();
  const double h = 1e-4;
  for (int a = 0; a < 3; ++a)
    CHECK(-(phi_at(p + h * Vec3::Unit(a)) - phi_at(p - h * Vec3::Unit(a))) / (2 * h) == Approx(E_p[a]).epsilon(1e-6));
}

TEST_CASE("Ewald input is validated") {
  CHECK_THROWS_WITH(Ewald({.box = Vec3(1, 0, 1)}), Catch::Contains("box = 0"));
  CHECK_THROWS_WITH(Ewald({.box = Vec3(1, 1, 1), .accuracy = 0.5}), Catch::Contains("accuracy = 0.5"));
}

TEST_CASE("smooth PME agrees with classic Ewald within the requested accuracy") {
  // Random charges of one sign (net charge, as in the clogging scene) in an elongated box;
  // relative L2 error of the field against classic Ewald at min_accuracy (1e-12).
  Rng rng(7);
  const Vec3 box(4.0, 2.0, 3.0);
  std::vector<Vec3> x(60);
  std::vector<double> q(60);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(rng.uniform(0, 4), rng.uniform(0, 2), rng.uniform(0, 3));
    q[i] = rng.uniform(0.5, 1.5);
  }
  std::vector<Vec3> E_ref(x.size()), E(x.size());
  std::vector<double> phi_ref(x.size()), phi(x.size());
  Ewald({.box = box, .permittivity = unit_eps, .accuracy = min_accuracy}).compute({x, q, {}}, E_ref, phi_ref);
  for (double accuracy : {1e-4, 1e-6, 1e-8}) {
    ParticleMeshEwald pme({.ewald = {.box = box, .permittivity = unit_eps, .accuracy = accuracy}});
    pme.compute({x, q, {}}, E, phi);
    INFO("accuracy " << accuracy << ", grid " << pme.grid()[0] << "×" << pme.grid()[1] << "×" << pme.grid()[2]);
    CHECK(testing::relative_l2_error(E, E_ref) <= accuracy);
    CHECK(testing::relative_l2_error(phi, phi_ref) <= accuracy);
  }
}

TEST_CASE("Ewald's cell-list real space (short cut-off) agrees with the all-pairs sum") {
  // r_c = 1.5 in a box of 6 gives 4 cells per axis: the 27-cell search with minimum images.
  // The reference uses r_c = 3 (2 cells: every pair and image); both at accuracy 1e-9.
  Rng rng(3);
  std::vector<Vec3> x(200);
  std::vector<double> q(200);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(rng.uniform(0, 6), rng.uniform(0, 6), rng.uniform(0, 6));
    q[i] = rng.uniform(-1, 1);
  }
  std::vector<Vec3> E_ref(x.size()), E(x.size());
  std::vector<double> phi_ref(x.size()), phi(x.size());
  Ewald({.box = Vec3::Constant(6), .permittivity = unit_eps, .accuracy = 1e-12}).compute({x, q, {}}, E_ref, phi_ref);
  Ewald({.box = Vec3::Constant(6), .permittivity = unit_eps, .accuracy = 1e-9, .real_cutoff = 1.5})
      .compute({x, q, {}}, E, phi);
  CHECK(testing::relative_l2_error(E, E_ref) <= 1e-9);
}
