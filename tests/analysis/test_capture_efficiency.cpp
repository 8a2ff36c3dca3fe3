// Capture efficiency by test particles (ARKODE): the certain outcomes (every particle into a wall,
// no obstacle at all), interception by an isolated cylinder in potential flow against the analytic
// single-fiber efficiency, capture on a deposited particle across a periodic seam, Coulomb
// repulsion, and convergence as the tolerance tightens.
#include <cmath>

#include <catch2/catch.hpp>
#include <clog/analysis.hpp>
#include <clog/core/error.hpp>
#include <clog/core/wall.hpp>
#include <clog/drag.hpp>

using namespace clog;
using namespace clog::analysis;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double rp = 1e-6;  // Table I
const drag::StokesDrag stokes;

}  // namespace

TEST_CASE("a flow carrying every particle into a wall gives eta = 1, no obstacle gives eta = 0") {
  const Domain domain(Vec3::Zero(), Vec3(100 * rp, 30 * rp, 40 * rp), {false, true, true});
  const drag::UniformGas gas(Vec3(0.1, 0.0, 0.0));
  const PlaneWall plate(Vec3(50 * rp, 0, 0), Vec3(-1, 0, 0));  // solid beyond x = 50 r_p
  const Wall* walls[] = {&plate};
  for (bool inertia : {true, false}) {
    INFO("inertia " << inertia);
    CaptureScene scene{.domain = &domain, .gas = &gas, .closure = &stokes};
    CaptureOptions o;
    o.inertia = inertia;
    o.release_x = 0.0;
    o.outlet_x = 100 * rp;
    // No obstacle: straight lines to the outlet (exact).
    auto free = measure_capture_efficiency(scene, o);
    CHECK(free.released == 300);  // the paper's 15 × 20 grid
    CHECK(free.efficiency == 0.0);
    CHECK(free.escaped == 300);
    // The plate across the channel: every particle reaches it, stopped at contact (gap 0).
    scene.walls = walls;
    auto all = measure_capture_efficiency(scene, o);
    CHECK(all.efficiency == 1.0);
    // ARKODE's root finding stops at x = 50 r_p − r_p to its root tolerance (~1e-12 relative).
    for (const auto& p : all.particles) CHECK(p.end[0] == Approx(49 * rp).epsilon(1e-8));
  }
}

TEST_CASE("inertialess interception by an isolated cylinder matches the analytic efficiency") {
  // Potential flow past a cylinder of radius a, particle radius r_p, R = r_p/a: the limiting
  // streamline grazes the cylinder at r = a + r_p, θ = 90°, so its stream function is
  // ψ_c = U a (1 + R)(1 − 1/(1 + R)²) and the single-fiber interception efficiency (per fiber
  // diameter) is η_R = (1 + R) − 1/(1 + R) (e.g. Friedlander 2000, Eq. 4.6; potential flow).
  const double a = 10 * rp, R = rp / a, U = 0.1;
  const Vec3 centre(0.0, 0.0, 0.0);
  const Domain domain(Vec3(-20 * a, -20 * a, 0.0), Vec3(20 * a, 20 * a, 2 * rp), {false, false, true});
  const CylinderPotentialFlow gas(centre, a, U);
  const CylinderWall fiber(centre, Vec3(0, 0, 1), a);
  const Wall* walls[] = {&fiber};
  const CaptureScene scene{.domain = &domain, .walls = walls, .gas = &gas, .closure = &stokes};

  CaptureOptions o;
  o.inertia = false;
  o.release_x = -10 * a;
  o.outlet_x = 10 * a;
  o.release_y = 80;  // y in (0, 0.4 a): Δy = 0.005 a, one side (the flow is symmetric)
  o.release_z = 1;
  o.release_grid = ReleaseGrid::cell_centred;
  o.release_y_lo = 0.0;
  o.release_y_hi = 0.4 * a;
  o.relative_tolerance = 1e-8;
  const auto res = measure_capture_efficiency(scene, o);
  CHECK(res.stalled == 0);

  // Released at x = −10 a the limiting streamline is at y_c with y_c (1 − a²/(x² + y_c²)) = ψ_c/U.
  const double psi = a * (1 + R) * (1 - 1 / ((1 + R) * (1 + R)));
  double yc = psi;
  for (int it = 0; it < 50; ++it) yc = psi / (1 - a * a / (100 * a * a + yc * yc));
  const double dy = 0.4 * a / o.release_y;
  // Grid points y_k = (k + 1/2) Δy below y_c are captured: exact count ± 1 (a point within the
  // integration error of the limiting streamline may go either way).
  const double expected = std::floor(yc / dy + 0.5);
  CHECK(std::abs(double(res.captured) - expected) <= 1.0);
  // As an efficiency per fiber diameter, 2 (captured Δy)/(2a) against η_R = 0.1909 (the release
  // plane's 1% streamline shift and the grid's Δy/(a) = 0.005 make the 3% tolerance).
  const double eta_R = (1 + R) - 1 / (1 + R);
  CHECK(double(res.captured) * dy / a == Approx(eta_R).epsilon(0.03));
}

TEST_CASE("a deposited particle on the periodic seam captures the particles heading for it") {
  // Uniform flow along x: trajectories are straight, so exactly the release points within r_p + r_j
  // of the deposited centre (in y–z, through the seam y = 0 ≡ Y) are captured.
  const Vec3 L(40 * rp, 30 * rp, 40 * rp);
  const Domain domain(Vec3::Zero(), L, {false, true, true});
  const drag::UniformGas gas(Vec3(0.1, 0.0, 0.0));
  const std::vector<Vec3> deposited{Vec3(20 * rp, 0.0, 20 * rp)};
  const std::vector<double> radius{2 * rp};
  const CaptureScene scene{.domain = &domain, .deposited_position = deposited,
                           .deposited_radius = radius, .gas = &gas, .closure = &stokes};
  CaptureOptions o;
  o.release_x = 0.0;
  o.outlet_x = L[0];
  o.release_y = 30;
  o.release_z = 40;  // points at half-integer r_p: none lies exactly on the capture circle
  o.release_grid = ReleaseGrid::cell_centred;
  const auto res = measure_capture_efficiency(scene, o);
  std::size_t expected = 0;
  for (const auto& p : res.particles) {
    const Vec3 d = domain.displacement(p.release, deposited[0]);
    expected += std::hypot(d[1], d[2]) < 3 * rp;
  }
  CHECK(expected > 20);  // the disc of radius 3 r_p holds ~28 of the grid points
  CHECK(res.captured == expected);
  CHECK(res.escaped == res.released - expected);
}

TEST_CASE("the nodal release grid starts on the seam, and kept trajectories change nothing") {
  // Uniform flow along x, a deposited sphere of radius r_p centred on the seam y = 0 ≡ Y: the
  // straight trajectories released within 2 r_p of its axis are captured (exact in y–z).
  const Vec3 L(40 * rp, 30 * rp, 40 * rp);
  const Domain domain(Vec3::Zero(), L, {false, true, true});
  const drag::UniformGas gas(Vec3(0.1, 0.0, 0.0));
  const std::vector<Vec3> deposited{Vec3(20 * rp, 0.0, 21 * rp)};
  const std::vector<double> radius{rp};
  const CaptureScene scene{.domain = &domain, .deposited_position = deposited,
                           .deposited_radius = radius, .gas = &gas, .closure = &stokes};
  CaptureOptions o;
  o.release_x = 0.0;
  o.outlet_x = L[0];
  o.release_grid = ReleaseGrid::nodal;  // the paper's 15 × 20: y = 0, 2, …, 28 r_p; z = 0, 2, …, 38 r_p
  const auto res = measure_capture_efficiency(scene, o);
  REQUIRE(res.released == 300);
  CHECK(res.particles[0].release[1] == 0.0);  // on the seam
  CHECK(res.particles[1].release[1] == Approx(2 * rp));
  CHECK(res.particles[15].release[2] == Approx(2 * rp));
  // Within 2 r_p of (y, z) = (0, 21 r_p): (0, 20), (0, 22) at 1 r_p; (±2, 20), (±2, 22) at √5 r_p
  // (outside); so exactly two points.
  CHECK(res.captured == 2);
  // Cell-centred points lie at y = 1, 3, … r_p: (±1, 21) at 1 r_p and (±1, 19), (±1, 23) at √5 r_p;
  // (1, 21) and (29 ≡ −1, 21): two points as well, but none on the seam.
  o.release_grid = ReleaseGrid::cell_centred;
  const auto centred = measure_capture_efficiency(scene, o);
  CHECK(centred.particles[0].release[1] == Approx(1 * rp));
  CHECK(centred.captured == 2);

  o.release_grid = ReleaseGrid::nodal;
  o.keep_trajectories = true;
  const auto kept = measure_capture_efficiency(scene, o);
  REQUIRE(kept.released == res.released);
  CHECK(kept.captured == res.captured);
  for (std::size_t i = 0; i < kept.particles.size(); ++i) {
    const auto& a = kept.particles[i];
    const auto& b = res.particles[i];
    CHECK(a.outcome == b.outcome);
    CHECK((a.end - b.end).norm() < 1e-9 * rp);  // the same ARKODE steps
    REQUIRE(a.path.size() == std::size_t(a.steps) + 1);
    CHECK(a.path.front() == a.release);
    CHECK(a.path.back() == a.end);
    for (const Vec3& x : a.path) CHECK(std::abs(x[1] - a.release[1]) < 1e-12 * rp);  // straight
    CHECK(b.path.empty());
  }
}

TEST_CASE("Coulomb repulsion from a charged deposit lets charged particles escape") {
  // Same scene, the deposited particle and the test particles carry equal charges: at κ_q large
  // the repulsion deflects the particles round the deposit (η drops), while neutral test particles
  // in the same field are captured as before (their own charge is what the field acts on).
  const Vec3 L(40 * rp, 30 * rp, 40 * rp);
  const Domain domain(Vec3::Zero(), L, {false, true, true});
  const drag::UniformGas gas(Vec3(0.1, 0.0, 0.0));
  const std::vector<Vec3> deposited{Vec3(20 * rp, 15 * rp, 20 * rp)};
  const std::vector<double> radius{2 * rp};
  const double eps = 8.85e-12, mu = 1.79e-5;
  // κ_q = 5: the Coulomb force at contact (3 r_p) is 0.44 κ_q = 2.2 times the Stokes drag at U0.
  const double q = charge_for_charge_parameter(5.0, mu, eps, rp, 0.1);
  const std::vector<double> charge{q};
  const FrozenChargeField field(domain, deposited, charge, radius, eps, 1);
  CaptureScene scene{.domain = &domain, .deposited_position = deposited, .deposited_radius = radius,
                     .gas = &gas, .closure = &stokes, .electric = &field};
  CaptureOptions o;
  o.release_x = 0.0;
  o.outlet_x = L[0];
  o.release_grid = ReleaseGrid::cell_centred;  // the grid its counts were set on
  const auto neutral = measure_capture_efficiency(scene, o);
  o.particle_charge = q;
  const auto charged = measure_capture_efficiency(scene, o);
  INFO("neutral " << neutral.captured << ", charged " << charged.captured << " captured, "
                   << charged.stalled << " stalled");
  CHECK(neutral.captured > 5);
  CHECK(charged.captured < neutral.captured);
  CHECK(charged.stalled == 0);

  // The field itself: without images Coulomb's law of one charge (round-off); with one image shell
  // along the periodic y and z the 3 × 3 images' sum, written out here.
  const Vec3 at = deposited[0] + Vec3(-5 * rp, 0, 0);
  const double k = 1.0 / (4 * 3.14159265358979323846 * eps);
  const FrozenChargeField bare(domain, deposited, charge, radius, eps, 0);
  CHECK(bare.field_at(at)[0] == Approx(-k * q / (25 * rp * rp)).epsilon(1e-12));
  Vec3 sum = Vec3::Zero();
  for (int j = -1; j <= 1; ++j)
    for (int l = -1; l <= 1; ++l) {
      const Vec3 d = at - deposited[0] - Vec3(0, j * L[1], l * L[2]);
      sum += k * q * d / std::pow(d.norm(), 3);
    }
  CHECK((field.field_at(at) - sum).norm() < 1e-12 * sum.norm());
}

TEST_CASE("eta and the trajectories converge as the ARKODE tolerance tightens") {
  // Interception scene of above, 40 points; the escaped particles' end positions at the outlet
  // converge to the tight-tolerance reference, and η settles.
  const double a = 10 * rp;
  const Domain domain(Vec3(-20 * a, -20 * a, 0.0), Vec3(20 * a, 20 * a, 2 * rp), {false, false, true});
  const CylinderPotentialFlow gas(Vec3::Zero(), a, 0.1);
  const CylinderWall fiber(Vec3::Zero(), Vec3(0, 0, 1), a);
  const Wall* walls[] = {&fiber};
  const CaptureScene scene{.domain = &domain, .walls = walls, .gas = &gas, .closure = &stokes};
  CaptureOptions o;
  o.release_x = -10 * a;
  o.outlet_x = 10 * a;
  o.release_y = 40;
  o.release_z = 1;
  o.release_grid = ReleaseGrid::cell_centred;
  o.release_y_lo = 0.0;
  o.release_y_hi = 0.4 * a;
  // Steps up to a fiber radius (no deposited particles to jump over), so that the error control,
  // not the step cap, sets the accuracy.
  o.max_step_length = a;
  o.relative_tolerance = 1e-11;
  const auto reference = measure_capture_efficiency(scene, o);
  double previous = INFINITY;
  for (double tol : {1e-3, 1e-5, 1e-7, 1e-9}) {
    o.relative_tolerance = tol;
    const auto res = measure_capture_efficiency(scene, o);
    double err = 0.0;
    for (std::size_t i = 0; i < res.particles.size(); ++i)
      if (res.particles[i].outcome == TestParticleOutcome::escaped &&
          reference.particles[i].outcome == TestParticleOutcome::escaped)
        err = std::max(err, (res.particles[i].end - reference.particles[i].end).norm());
    INFO("rtol " << tol << ": end-position error " << err / a << " a, eta " << res.efficiency);
    CHECK(err < 0.5 * previous);  // falls with the tolerance (by > 2 per factor 100)
    previous = err;
    if (tol <= 1e-7) CHECK(res.efficiency == reference.efficiency);
  }
  CHECK(previous < 1e-6 * a);  // rtol 1e-9: positions to 1e-6 a
}

TEST_CASE("the measurement does not depend on the thread count") {
  // DESIGN.md principle 6: each trajectory is integrated on its own, so 1 and 2 threads give the
  // same outcomes and the same end points bit for bit.
  const double a = 10 * rp;
  const Domain domain(Vec3(-20 * a, -20 * a, 0.0), Vec3(20 * a, 20 * a, 2 * rp), {false, false, true});
  const CylinderPotentialFlow gas(Vec3::Zero(), a, 0.1);
  const CylinderWall fiber(Vec3::Zero(), Vec3(0, 0, 1), a);
  const Wall* walls[] = {&fiber};
  const CaptureScene scene{.domain = &domain, .walls = walls, .gas = &gas, .closure = &stokes};
  CaptureOptions o;
  o.release_x = -10 * a;
  o.outlet_x = 10 * a;
  o.release_y = 30;
  o.release_z = 2;
  o.release_grid = ReleaseGrid::cell_centred;
  o.release_y_lo = -1.5 * a;
  o.release_y_hi = 1.5 * a;
  o.threads = 1;
  const auto one = measure_capture_efficiency(scene, o);
  o.threads = 2;
  const auto two = measure_capture_efficiency(scene, o);
  CHECK(one.captured == two.captured);
  CHECK(one.captured > 0);
  for (std::size_t i = 0; i < one.particles.size(); ++i) {
    CHECK(one.particles[i].outcome == two.particles[i].outcome);
    CHECK(one.particles[i].end == two.particles[i].end);
  }
}

TEST_CASE("capture-efficiency input errors name the parameter") {
  const Domain domain(Vec3::Zero(), Vec3(40 * rp, 30 * rp, 40 * rp), {false, true, true});
  const drag::UniformGas gas(Vec3(0.1, 0.0, 0.0));
  const CaptureScene scene{.domain = &domain, .gas = &gas, .closure = &stokes};
  CaptureOptions o;
  o.outlet_x = -1.0;
  CHECK_THROWS_WITH(measure_capture_efficiency(scene, o), Catch::Contains("outlet_x = -1"));
  o.outlet_x = 40 * rp;
  o.relative_tolerance = 0.5;
  CHECK_THROWS_WITH(measure_capture_efficiency(scene, o), Catch::Contains("relative_tolerance = 0.5"));
  o.relative_tolerance = 1e-6;
  for (int threads : {-4, 100000}) {  // 1e5 OpenMP threads overflowed the memory for their stacks
    o.threads = threads;
    CHECK_THROWS_WITH(measure_capture_efficiency(scene, o), Catch::Contains("threads = " + std::to_string(threads)));
  }
  CHECK_THROWS_WITH(measure_capture_efficiency(CaptureScene{}, CaptureOptions{}),
                    Catch::Contains("needs a domain"));
}
