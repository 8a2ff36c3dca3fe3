// Particle store: derived mass and inertia, stable ids through removal and permutation, optional
// fields allocated only on request.
#include <catch2/catch.hpp>
#include <clog/core.hpp>

using namespace clog;
using Approx = Catch::Detail::Approx;

namespace {
NewParticle sphere(double x, double r) {
  NewParticle p;
  p.position = Vec3(x, 0, 0);
  p.radius = r;
  p.density = 2500;
  p.charge = 1e-15 * x;
  return p;
}
}  // namespace

TEST_CASE("mass and moment of inertia of a solid sphere") {
  ParticleStore s;
  s.add(sphere(0, 2e-6));
  const double m = 4.0 / 3.0 * units::pi * 8e-18 * 2500;  // 8.38e-14 kg
  CHECK(s.mass()[0] == Approx(m).epsilon(1e-15));
  CHECK(s.inertia()[0] == Approx(0.4 * m * 4e-12).epsilon(1e-15));
}

TEST_CASE("ids are stable through removal and permutation") {
  ParticleStore s;
  for (int i = 0; i < 5; ++i) s.add(sphere(i, 1e-6 * (1 + i)));
  s.remove(1);  // last (id 4) takes index 1
  REQUIRE(s.size() == 4);
  CHECK(s.id()[1] == 4);
  CHECK(s.radius()[1] == Approx(5e-6));
  CHECK(s.position()[1][0] == 4.0);
  const std::vector<std::uint32_t> order{3, 2, 1, 0};
  s.permute(order);
  CHECK(std::vector<std::uint64_t>(s.id().begin(), s.id().end()) == std::vector<std::uint64_t>{3, 2, 4, 0});
  CHECK(s.radius()[0] == Approx(4e-6));
  s.flags()[1] |= flag_deposited;
  s.flags()[2] |= flag_left_domain;
  CHECK(s.remove_flagged(flag_left_domain) == 1);
  CHECK(std::vector<std::uint64_t>(s.id().begin(), s.id().end()) == std::vector<std::uint64_t>{3, 2, 0});
  CHECK(s.flags()[1] == flag_deposited);
  CHECK(s.add(sphere(9, 1e-6)) == 5);  // ids are never reused
}

TEST_CASE("a charged particle allocates the charge field instead of losing its charge") {
  ParticleStore s;
  NewParticle neutral = sphere(1, 1e-6);
  neutral.charge = 0.0;
  s.add(neutral);
  CHECK_FALSE(s.has(OptionalField::charge));
  s.add(sphere(2, 1e-6));  // charge 2e-15 C
  REQUIRE(s.has(OptionalField::charge));
  CHECK(s.charge()[0] == 0.0);
  CHECK(s.charge()[1] == 2e-15);
}

TEST_CASE("optional fields exist only when enabled") {
  ParticleStore s;
  NewParticle neutral = sphere(1, 1e-6);
  neutral.charge = 0.0;
  s.add(neutral);
  CHECK(s.charge().empty());
  CHECK(s.torque().empty());
  CHECK(s.orientation().empty());
  s.enable(OptionalField::charge);
  REQUIRE(s.charge().size() == 1);
  CHECK(s.charge()[0] == 0.0);  // existing particles start neutral
  s.add(sphere(2, 1e-6));
  CHECK(s.charge()[1] == 2e-15);  // new ones carry their charge
  CHECK(s.torque().empty());
}
