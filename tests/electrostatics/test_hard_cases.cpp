// Hard cases of the field solvers: charges on a line, on a plane, in a cluster a thousand times
// smaller than the box, and coincident charges: finite results and the accuracy held.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/electrostatics.hpp>

#include "error_norms.hpp"

using namespace clog;
using namespace clog::electrostatics;

namespace {

const double unit_eps = 1.0 / (4.0 * units::pi);

// PME against classic Ewald (1e-13) at requested accuracy 1e-6, in a box 2 × 2 × 2.
double pme_error(const std::vector<Vec3>& x, const std::vector<double>& q) {
  const Vec3 box(2, 2, 2);
  std::vector<Vec3> E_ref(x.size()), E(x.size());
  Ewald({.box = box, .permittivity = unit_eps, .accuracy = 1e-13}).compute({x, q, {}}, E_ref, {});
  ParticleMeshEwald({.ewald = {.box = box, .permittivity = unit_eps, .accuracy = 1e-6}}).compute({x, q, {}}, E, {});
  for (const auto& e : E) REQUIRE(e.allFinite());
  return testing::relative_l2_error(E, E_ref);
}

}  // namespace

TEST_CASE("charges on a line, on a plane and in a tiny cluster keep PME's accuracy") {
  Rng rng(11);
  std::vector<Vec3> line, plane, cluster;
  std::vector<double> q;
  for (int i = 0; i < 40; ++i) {
    line.emplace_back(rng.uniform(0, 2), 1.0, 1.0);
    plane.emplace_back(rng.uniform(0, 2), rng.uniform(0, 2), 0.5);
    // a cluster 1000 times smaller than the box, mixed signs so that the field is not trivial
    cluster.emplace_back(1.0 + rng.uniform(0, 2e-3), 1.0 + rng.uniform(0, 2e-3), 1.0 + rng.uniform(0, 2e-3));
    q.push_back(i % 2 ? 1.0 : -0.7);
  }
  CHECK(pme_error(line, q) <= 1e-6);
  CHECK(pme_error(plane, q) <= 1e-6);
  // Inside the cluster the field is dominated by near neighbours (real space, exact); the mesh
  // error is relative to that: the accuracy holds.
  CHECK(pme_error(cluster, q) <= 1e-6);
}

TEST_CASE("coincident charges give finite fields in every solver") {
  const std::vector<Vec3> x{Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Vec3(1.5, 0.2, 0.9)};
  const std::vector<double> q{1.0, 1.0, -2.0}, radius{0.01, 0.01, 0.01};
  std::vector<Vec3> E(3);
  std::vector<double> phi(3);
  DirectSum(unit_eps).compute({x, q, radius}, E, phi);
  for (int i = 0; i < 3; ++i) CHECK((E[i].allFinite() && std::isfinite(phi[i])));
  Ewald({.box = Vec3(2, 2, 2), .permittivity = unit_eps}).compute({x, q, {}}, E, phi);
  for (int i = 0; i < 3; ++i) CHECK((E[i].allFinite() && std::isfinite(phi[i])));
  ParticleMeshEwald({.ewald = {.box = Vec3(2, 2, 2), .permittivity = unit_eps}}).compute({x, q, {}}, E, phi);
  for (int i = 0; i < 3; ++i) CHECK((E[i].allFinite() && std::isfinite(phi[i])));
}
