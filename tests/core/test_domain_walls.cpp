// Domain minimum image and wall geometry against explicit enumeration of periodic images.
#include <catch2/catch.hpp>
#include <clog/core.hpp>

using namespace clog;
using Approx = Catch::Detail::Approx;

TEST_CASE("minimum image and wrapping") {
  const Domain d(Vec3(0, -1, 0), Vec3(10, 1, 4), {false, true, true});
  const Vec3 disp = d.minimum_image(Vec3(7.0, 1.5, -3.0));
  CHECK(disp[0] == 7.0);                 // open axis: untouched
  CHECK(disp[1] == Approx(-0.5));        // L_y = 2
  CHECK(disp[2] == Approx(1.0));         // L_z = 4
  Vec3 x(3.0, 1.0, -0.5);
  d.wrap(x);
  CHECK(x[1] == Approx(-1.0));
  CHECK(x[2] == Approx(3.5));
  CHECK(d.contains(Vec3(5, 100, -100)));
  CHECK_FALSE(d.contains(Vec3(10.5, 0, 0)));
}

TEST_CASE("plane wall distance and normal") {
  const Domain d(Vec3::Zero(), Vec3(1, 1, 1), {true, true, false});
  const PlaneWall floor(Vec3(0, 0, 0.2), Vec3(0, 0, 2));
  floor.check_fits(d);
  const auto w = floor.proximity(Vec3(0.3, 0.9, 0.7), d);
  CHECK(w.distance == Approx(0.5));
  CHECK(w.normal == Vec3(0, 0, 1));
  // A plane across a periodic axis is refused, naming the component.
  const PlaneWall bad(Vec3::Zero(), Vec3(1, 0, 0));
  CHECK_THROWS_WITH(bad.check_fits(d), Catch::Contains("normal.x"));
}

TEST_CASE("cylinder wall honours periodic images (axis-aligned fiber)") {
  // The paper's fiber: axis along z, domain periodic in y and z; the nearest image across y.
  const Domain d(Vec3::Zero(), Vec3(30, 3, 4), {false, true, true});
  const CylinderWall fiber(Vec3(10, 0.0, 0.0), Vec3(0, 0, 1), 1.0);
  fiber.check_fits(d);
  const Vec3 x(10.5, 2.6, 3.9);  // 0.4 below the image at y = 3
  const auto w = fiber.proximity(x, d);
  const double rho = std::hypot(0.5, 0.4);
  CHECK(w.distance == Approx(rho - 1.0));
  CHECK(w.normal[0] == Approx(0.5 / rho));
  CHECK(w.normal[1] == Approx(-0.4 / rho));
  CHECK(w.normal[2] == Approx(0.0).margin(1e-15));
  CHECK(w.surface_radius == 1.0);
}

TEST_CASE("cylinder wall with an oblique axis against explicit images") {
  // Axis in the x–y plane (both open), periodic along z, which is perpendicular to the axis.
  const Domain d(Vec3::Zero(), Vec3(5, 5, 2), {false, false, true});
  const Vec3 axis = Vec3(1, 2, 0).normalized();
  const CylinderWall c(Vec3(1, 1, 1), axis, 0.3);
  c.check_fits(d);
  Rng rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 x(rng.uniform(0, 5), rng.uniform(0, 5), rng.uniform(0, 2));
    double best = 1e300;
    for (int k = -3; k <= 3; ++k) {  // independent reference: explicit images along z
      const Vec3 dd = x - (Vec3(1, 1, 1) + Vec3(0, 0, 2.0 * k));
      best = std::min(best, (dd - axis * axis.dot(dd)).norm());
    }
    const auto w = c.proximity(x, d);
    REQUIRE(w.distance + 0.3 == Approx(best).epsilon(1e-12));
    REQUIRE(w.normal.dot(axis) == Approx(0.0).margin(1e-12));
    REQUIRE(w.normal.norm() == Approx(1.0));
  }
}

TEST_CASE("cylinders that do not fit the periodic cell are refused") {
  const Domain d(Vec3::Zero(), Vec3(30, 3, 4), {false, true, true});
  const CylinderWall fat(Vec3(10, 0, 0), Vec3(0, 0, 1), 1.6);  // overlaps its image across y
  CHECK_THROWS_WITH(fat.check_fits(d), Catch::Contains("radius = 1.6") && Catch::Contains("along y"));
  const CylinderWall oblique(Vec3(10, 0, 0), Vec3(0, 1, 1), 0.5);  // oblique to periodic y and z
  CHECK_THROWS_WITH(oblique.check_fits(d), Catch::Contains("axis_direction.y"));
}

TEST_CASE("a wall added to a Simulation is shared and serves another holder as the same object") {
  // One fiber for the particles and the gas (the gas keeps a raw pointer to its obstacles): the
  // Simulation must hold the caller's object itself and keep it alive after the caller lets go.
  const Domain d(Vec3(0, -1, 0), Vec3(20, 1, 4), {false, true, true});
  auto fiber = std::make_shared<const CylinderWall>(Vec3(10, 0, 0), Vec3(0, 0, 1), 0.5);
  const Wall* gas_obstacle = fiber.get();
  Simulation sim(d, {.time_step = 1e-6});
  const Wall& added = sim.add_wall(fiber);
  CHECK(&added == gas_obstacle);
  CHECK(sim.walls()[0].get() == gas_obstacle);
  fiber.reset();  // the Simulation's share keeps the fiber: distance from (10, 0.75, 0) is 0.25
  CHECK(sim.walls()[0]->proximity(Vec3(10, 0.75, 0), d).distance == Approx(0.25));
  CHECK_THROWS_WITH(sim.add_wall(nullptr), Catch::Contains("null wall"));
}
