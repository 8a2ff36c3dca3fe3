// Hard cases of the field solvers: charges on a line, on a plane, in a cluster a thousand times
// smaller than the box, and coincident charges: finite results, the accuracy held, and one
// treatment of coincident charges for every method.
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

// PME against classic Ewald (min_accuracy, 1e-12) at requested accuracy 1e-6, in a box 2 × 2 × 2.
double pme_error(const std::vector<Vec3>& x, const std::vector<double>& q) {
  const Vec3 box(2, 2, 2);
  std::vector<Vec3> E_ref(x.size()), E(x.size());
  Ewald({.box = box, .permittivity = unit_eps, .accuracy = min_accuracy}).compute({x, q, {}}, E_ref, {});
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

TEST_CASE("coincident charges do not act on each other, in every method alike") {
  // The one treatment of FieldSolver (field_solver.hpp): a pair at exactly the same position is
  // excluded, as a charge's self-interaction is. Before, the direct sum and the FMM excluded it
  // while Ewald and PME kept its smooth part, and disagreed on φ by 10 % (issue 15, item 7).
  Rng rng(5);
  std::vector<Vec3> x;
  std::vector<double> q;
  for (int i = 0; i < 30; ++i) {
    x.emplace_back(rng.uniform(0, 2), rng.uniform(0, 2), rng.uniform(0, 2));
    q.push_back(rng.uniform(-1, 1));
  }
  std::vector<Vec3> xd = x;  // the same set with a second charge on top of charge 0
  std::vector<double> qd = q;
  xd.push_back(x[0]);
  qd.push_back(0.6);
  const std::size_t n = xd.size();
  std::vector<Vec3> E(n), E_ref(n);
  std::vector<double> phi(n), phi_ref(n);

  SECTION("open boundaries: the direct sum and the FMM equal a pair loop that skips r = 0") {
    for (std::size_t i = 0; i < n; ++i) {  // the independent reference
      E_ref[i] = Vec3::Zero();
      phi_ref[i] = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const Vec3 d = xd[i] - xd[j];
        const double r = d.norm();
        if (r == 0.0) continue;
        E_ref[i] += qd[j] / (r * r * r) * d;
        phi_ref[i] += qd[j] / r;
      }
    }
    DirectSum(unit_eps).compute({xd, qd, {}}, E, phi);
    CHECK(testing::relative_l2_error(E, E_ref) < 1e-13);    // round-off of 30-term sums
    CHECK(testing::relative_l2_error(phi, phi_ref) < 1e-13);
    FastMultipole({.permittivity = unit_eps, .accuracy = 1e-10}).compute({xd, qd, {}}, E, phi);
    CHECK(testing::relative_l2_error(E, E_ref) < 1e-10);    // the FMM's requested accuracy
    CHECK(testing::relative_l2_error(phi, phi_ref) < 1e-10);
  }

  SECTION("periodic: Ewald and PME agree, and the pair adds only the images of the other charge") {
    const EwaldParams ewald{.box = Vec3(2, 2, 2), .permittivity = unit_eps, .accuracy = 1e-12};
    Ewald(ewald).compute({xd, qd, {}}, E_ref, phi_ref);
    PmeParams pme{.ewald = ewald};
    pme.ewald.accuracy = 1e-8;
    ParticleMeshEwald(pme).compute({xd, qd, {}}, E, phi);
    CHECK(testing::relative_l2_error(E, E_ref) < 1e-8);  // PME's requested accuracy
    CHECK(testing::relative_l2_error(phi, phi_ref) < 1e-8);
    // Linearity (Ewald with its neutralising background is linear in the charges): φ at charge 0
    // is that of the set without the added charge plus that of the added charge alone, whose
    // φ at its own position is its images' (its own r = 0 term excluded); its field there is 0.
    std::vector<Vec3> E0(n - 1), E1(1);
    std::vector<double> phi0(n - 1), phi1(1);
    Ewald(ewald).compute({x, q, {}}, E0, phi0);
    const std::vector<Vec3> x1{xd.back()};
    const std::vector<double> q1{qd.back()};
    Ewald(ewald).compute({x1, q1, {}}, E1, phi1);
    CHECK(phi_ref[0] == Approx(phi0[0] + phi1[0]).epsilon(1e-10));  // Ewald at 1e-12, 30 charges
    CHECK((E_ref[0] - E0[0]).norm() < 1e-10 * E0[0].norm());
    CHECK(E1[0].norm() < 1e-12 * std::abs(phi1[0]));  // symmetric images: no field
  }

  SECTION("periodic yz: the slab Ewald and the slab PME agree") {
    const SlabParams slab{.x_min = 0.0, .x_max = 2.0, .period_y = 2.0, .period_z = 2.0,
                          .permittivity = unit_eps, .accuracy = 1e-10};
    SlabEwald(slab).compute({xd, qd, {}}, E_ref, phi_ref);
    SlabParams mesh = slab;
    mesh.mesh = true;
    mesh.accuracy = 1e-8;
    SlabEwald(mesh).compute({xd, qd, {}}, E, phi);
    CHECK(testing::relative_l2_error(E, E_ref) < 1e-8);
    CHECK(testing::relative_l2_error(phi, phi_ref) < 1e-8);
  }
}

TEST_CASE("every field solver refuses a non-finite charge set, naming the charge and the coordinate") {
  // A NaN coordinate used to become a cell index (int(NaN)) in Ewald's real-space cell lists and
  // write out of bounds (issue 15, item 1). Every solver now checks at its boundary.
  using electrostatics::FieldMethodParams;
  using electrostatics::Periodicity;
  using electrostatics::ImageTreatment;
  const Vec3 lo = Vec3::Zero(), hi(1e-4, 1e-4, 1e-4);
  const std::vector<FieldMethodParams> methods = {
      {.method = "direct"},
      {.method = "fmm"},
      {.method = "ewald", .periodicity = Periodicity::xyz, .box_lo = lo, .box_hi = hi},
      {.method = "pme", .periodicity = Periodicity::xyz, .box_lo = lo, .box_hi = hi},
      {.method = "ewald", .periodicity = Periodicity::yz, .box_lo = lo, .box_hi = hi},
      {.method = "pme", .periodicity = Periodicity::yz, .box_lo = lo, .box_hi = hi},
      {.method = "direct", .periodicity = Periodicity::yz, .images = ImageTreatment::open, .box_lo = lo, .box_hi = hi},
      {.method = "direct", .periodicity = Periodicity::yz, .images = ImageTreatment::shell, .box_lo = lo, .box_hi = hi},
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& m : methods) {
    auto solver = electrostatics::make_field_solver(m);
    INFO(solver->name());
    std::vector<Vec3> x{Vec3(2e-5, 3e-5, 4e-5), Vec3(6e-5, 5e-5, 5e-5)};
    std::vector<double> q{1e-15, 1e-15};
    std::vector<Vec3> E(2);
    x[1][1] = nan;  // y: the slab used to check x only
    CHECK_THROWS_WITH(solver->compute({x, q, {}}, E, {}), Catch::Contains("charge 1") && Catch::Contains("position y"));
    x[1][1] = 5e-5;
    x[0][0] = inf;
    CHECK_THROWS_WITH(solver->compute({x, q, {}}, E, {}), Catch::Contains("charge 0") && Catch::Contains("position x"));
    x[0][0] = 2e-5;
    q[0] = nan;
    CHECK_THROWS_WITH(solver->compute({x, q, {}}, E, {}), Catch::Contains("charge 0") && Catch::Contains("q = nan"));
    q[0] = 1e-15;
    const std::vector<double> r{1e-6, -1e-6};
    CHECK_THROWS_WITH(solver->compute({x, q, r}, E, {}), Catch::Contains("charge 1") && Catch::Contains("radius"));
    CHECK_NOTHROW(solver->compute({x, q, {}}, E, {}));
    CHECK(std::isfinite(E[0][0]));
  }
}
