// The effect scheduler: only registered effects run and are timed, slow effects are refreshed at
// their period, and a non-finite contribution stops the step naming the effect and the particle.
#include <limits>

#include <catch2/catch.hpp>
#include <clog/core.hpp>

#include "../support/test_effects.hpp"

using namespace clog;

namespace {

// Counts its evaluations and pushes every particle with a constant force.
class CountingPush final : public Effect {
 public:
  CountingPush(int period, Vec3 f, double displacement = 0.0) : period_(period), f_(f), displacement_(displacement) {}
  std::string name() const override { return "counting push"; }
  int refresh_period() const override { return period_; }
  double refresh_displacement() const override { return displacement_; }
  void add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) override {
    ++calls;
    for (std::size_t i = 0; i < p.size(); ++i) sink.force[i] += f_;
  }
  int calls = 0;

 private:
  int period_;
  Vec3 f_;
  double displacement_;
};

// Produces NaN on the particle with a given id.
class Poison final : public Effect {
 public:
  explicit Poison(std::uint64_t id) : id_(id) {}
  std::string name() const override { return "poison"; }
  void add_forces(const StepContext&, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.id()[i] == id_) sink.force[i][1] = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::uint64_t id_;
};

Simulation small_scene(int n) {
  Simulation sim(Domain(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true}), {.time_step = 1e-3});
  for (int i = 0; i < n; ++i) {
    NewParticle q;
    q.position = Vec3(0.1 * i, 0.5, 0.5);
    q.radius = 0.01;
    q.density = 1000;
    sim.add_particle(q);
  }
  return sim;
}

}  // namespace

TEST_CASE("a slow effect is evaluated every k-th step and its force reused in between") {
  auto sim = small_scene(3);
  auto& slow = sim.add_effect<CountingPush>(4, Vec3(1e-6, 0, 0));
  const int steps = 20;
  for (int s = 0; s < steps; ++s) sim.step();
  // Force evaluations happen at steps 0 (initial), 1, ..., 20; refreshed where step % 4 == 0.
  CHECK(slow.calls == 6);  // steps 0, 4, 8, 12, 16, 20
  // The cached force acts every step: v = F t / m exactly as if evaluated every step.
  const double m = sim.particles().mass()[0];
  CHECK(sim.particles().velocity()[0][0] == Catch::Detail::Approx(1e-6 * steps * 1e-3 / m).epsilon(1e-12));
}

TEST_CASE("an effect refreshed on motion is evaluated when a particle has moved farther than its distance") {
  // One of three particles drifts at 0.1 m/s (1e-4 m per step of 1e-3 s) across the periodic
  // seam; with d = 3.5e-4 m the effect is due once it has moved 4e-4 m: at steps 0, 4, 8, ...
  // (the minimum image: crossing the seam is not a jump of the box length). The push, 1e-15 N
  // on 4.2 mg, changes the drift by 1e-12 of itself.
  auto sim = small_scene(3);
  auto& slow = sim.add_effect<CountingPush>(1, Vec3(1e-15, 0, 0), 3.5e-4);
  sim.particles().position()[2][0] = 1.0 - 5e-4;  // crosses x = 1 after 5 steps
  sim.particles().velocity()[2] = Vec3(0.1, 0, 0);
  for (int s = 0; s < 20; ++s) sim.step();
  CHECK(slow.calls == 6);  // steps 0, 4, 8, 12, 16, 20
  CHECK_THROWS_WITH(sim.add_effect<CountingPush>(1, Vec3::Zero(), -1.0), Catch::Contains("refresh_displacement"));
}

TEST_CASE("only registered effects appear in the timing table") {
  auto sim = small_scene(2);
  const auto base = sim.timers().entries().size();
  CHECK(base == 1);  // the integrator only
  CHECK(sim.neighbors() == nullptr);  // nobody asked for neighbours: no list is built
  CHECK_FALSE(sim.particles().has(OptionalField::charge));
  CHECK_FALSE(sim.particles().has(OptionalField::torque));
  sim.add_effect<CountingPush>(1, Vec3::Zero());
  sim.run_until(0.01);
  REQUIRE(sim.timers().entries().size() == 2);
  CHECK(sim.timers().entries()[1].name == "counting push");
  CHECK(sim.timers().entries()[1].calls == 11);  // initial evaluation + 10 steps
  CHECK_THAT(sim.timers().format(), Catch::Contains("counting push") && Catch::Contains("total"));
}

TEST_CASE("a non-finite force stops the step naming the effect and the particle") {
  auto sim = small_scene(5);
  sim.add_effect<CountingPush>(1, Vec3::Zero());
  sim.add_effect<Poison>(3);
  CHECK_THROWS_WITH(sim.step(), Catch::Contains("poison") && Catch::Contains("non-finite force") &&
                                    Catch::Contains("id 3"));
}

TEST_CASE("a collision set's evaluation is checked on its members, which alone it writes") {
  auto sim = small_scene(3);
  std::vector<Vec3> force(3, Vec3::Zero()), torque(3, Vec3::Zero());
  force[2][0] = std::numeric_limits<double>::infinity();  // a stale entry of a non-member
  const std::vector<std::uint32_t> members{0, 1};
  const std::vector<std::uint8_t> member{1, 1, 0};
  const CollisionSet set{members, member, 1};
  CHECK_NOTHROW(check_finite({force, torque}, sim.particles(), "contact", &set));
  CHECK_THROWS_WITH(check_finite({force, torque}, sim.particles(), "contact"), Catch::Contains("id 2"));
  torque[1][2] = std::numeric_limits<double>::quiet_NaN();  // a member's
  CHECK_THROWS_WITH(check_finite({force, torque}, sim.particles(), "contact", &set),
                    Catch::Contains("contact: non-finite torque") && Catch::Contains("particle 1"));
}

TEST_CASE("stable time step is the smallest hint of the effects") {
  auto sim = small_scene(1);
  CHECK_FALSE(sim.stable_time_step().has_value());
  sim.add_effect<testing::StableStepOnly>(3e-6);
  sim.add_effect<testing::StableStepOnly>(1e-6);
  CHECK(sim.stable_time_step() == 1e-6);
}
