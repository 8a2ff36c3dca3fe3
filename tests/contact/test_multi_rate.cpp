// Multi-rate particle stepping (clog/core/multi_rate.hpp) against the single-rate reference:
// binary impacts, free flight under a slow force, and a resting deposit under a rising load.
#include <cmath>
#include <limits>

#include <omp.h>

#include <catch2/catch.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>

#include "../support/test_effects.hpp"

using namespace clog;
using namespace clog::contact;
using Approx = Catch::Detail::Approx;

namespace {

constexpr double rp = 1e-6, rho = 2500.0;

Material silica(double surface_energy) {
  return {.youngs_modulus = 2e8, .poisson_ratio = 0.33, .restitution = 0.7, .friction = 0.3,
          .surface_energy = surface_energy};
}

// A load that rises linearly in time, F = rate · t (a particle-rate effect, like drag).
class RisingLoad final : public Effect {
 public:
  explicit RisingLoad(const Vec3& rate) : rate_(rate) {}
  std::string name() const override { return "rising load"; }
  void add_forces(const StepContext& c, const ParticleStore& p, ForceSink sink) override {
    for (std::size_t i = 0; i < p.size(); ++i) sink.force[i] += c.time * rate_;
  }

 private:
  Vec3 rate_;
};

struct Scheme {
  bool multi_rate;
  bool resting;
  bool adaptive = false;  // the sub-step from the pairs' speeds (MultiRateParams::adaptive_collision_step)
  bool two_level = false;  // with it, impacts apart from settled contacts (MultiRateParams::two_level_substeps)
};

// Δt_c from the contact's own stable step; Δt_p = 200 Δt_c under multi-rate stepping.
SimulationParams params_for(const ContactEffect& probe, Scheme scheme, double rest_force, double rest_net_force = 0.0) {
  const double dc = probe.collision_time(rp, rho) / probe.params().safety_factor;
  SimulationParams p{.time_step = dc, .neighbor_skin = 0.5 * rp, .sort_every_builds = 0};
  if (scheme.multi_rate) {
    p.time_step = 200 * dc;
    p.multi_rate = {.enabled = true, .collision_step = dc, .adaptive_collision_step = scheme.adaptive,
                    .two_level_substeps = scheme.two_level, .resting = scheme.resting, .rest_speed = 1e-5, .rest_force = rest_force,
                    .rest_net_force = rest_net_force};
  }
  return p;
}

}  // namespace

TEST_CASE("a binary impact rebounds under multi-rate stepping as under single-rate stepping") {
  // The impact itself is integrated at Δt_c in both schemes, on the same grid of times, and free
  // flight under no force is exact at any step: the rebound speeds agree but for round-off (one
  // drift of Δt_p against 200 of Δt_c), which the stiff, adhesive contact amplifies to ~3e-9.
  // With the adaptive sub-step the impact is resolved at its own speed (0.2 or 1 m/s) instead of
  // max_impact_speed = 1 m/s: the JKR neck is crossed in 20 sub-steps either way, and the rebound
  // differs from the reference by the first-order error of the force jumps at touch and break,
  // below 1e-3 (benchmarks/restitution_accuracy.cpp: 1.3–1.6e-3 at 5 steps per crossing).
  for (double speed : {0.2, 1.0}) {
    double rebound[3];
    std::uint64_t missed = 0, substeps = 0, adaptive_substeps = 0;
    for (int scheme = 0; scheme < 3; ++scheme) {
      const bool mr = scheme > 0;
      const ContactParams cp{.particles = silica(1e-3), .walls = silica(1e-3), .laws = {}, .max_impact_speed = 1.0};
      const ContactEffect probe(cp);
      Simulation sim(Domain(Vec3(-20e-6, -10e-6, -10e-6), Vec3(20e-6, 10e-6, 10e-6), {false, false, false}),
                     params_for(probe, {mr, false, scheme == 2}, 0.0));
      sim.add_effect<ContactEffect>(cp);
      sim.add_particle({.position = Vec3(-3 * rp, 0, 0), .velocity = Vec3(0.5 * speed, 0, 0), .radius = rp,
                        .density = rho});
      sim.add_particle({.position = Vec3(3 * rp, 0, 0), .velocity = Vec3(-0.5 * speed, 0, 0), .radius = rp,
                        .density = rho});
      sim.run_until(4 * rp / speed + 2e-6);  // 2 r_p of approach, the contact, and a flight apart
      const auto v = sim.particles().velocity();
      const std::size_t a = sim.particles().id()[0] == 0 ? 0 : 1;
      rebound[scheme] = (v[1 - a] - v[a])[0];
      missed += sim.multi_rate_stats().missed_contacts;
      (scheme == 2 ? adaptive_substeps : substeps) = sim.multi_rate_stats().substeps;
    }
    INFO("impact speed " << speed << " m/s: rebound " << rebound[0] << " (single-rate), " << rebound[1]
                         << " (multi-rate), " << rebound[2] << " (adaptive sub-step); sub-steps " << substeps
                         << " fixed, " << adaptive_substeps << " adaptive");
    REQUIRE(rebound[0] > 0.0);  // they separated
    CHECK(rebound[1] == Approx(rebound[0]).epsilon(1e-7));
    CHECK(rebound[2] == Approx(rebound[0]).epsilon(1e-3));
    CHECK(missed == 0);
    CHECK(substeps > 0);
    CHECK(adaptive_substeps < substeps);
  }
}

namespace {

// A collision-rate effect that writes NaN into one particle's force in the sub-steps (dt > 0).
class CollisionPoison final : public Effect {
 public:
  explicit CollisionPoison(std::uint64_t id) : id_(id) {}
  std::string name() const override { return "collision poison"; }
  EffectRate rate() const override { return EffectRate::collision; }
  void add_forces(const StepContext& c, const ParticleStore& p, ForceSink sink) override {
    if (c.collision_set == nullptr || c.dt == 0.0) return;
    for (std::uint32_t i : c.collision_set->receivers())
      if (p.id()[i] == id_) sink.force[i][2] = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::uint64_t id_;
};

}  // namespace

TEST_CASE("a non-finite collision force in a sub-step stops the run naming the effect and the particle") {
  // Each sub-step's evaluation is checked on its receivers (EffectScheduler, check_finite): the
  // diagnostic names the collision-rate effect and the particle, not only the non-finite position
  // that would follow.
  const ContactParams cp{.particles = silica(1e-3), .walls = silica(1e-3), .laws = {}, .max_impact_speed = 1.0};
  const ContactEffect probe(cp);
  Simulation sim(Domain(Vec3(-20e-6, -10e-6, -10e-6), Vec3(20e-6, 10e-6, 10e-6), {false, false, false}),
                 params_for(probe, {true, false, true}, 0.0));
  sim.add_effect<ContactEffect>(cp);
  sim.add_effect<CollisionPoison>(1);
  sim.add_particle({.position = Vec3(-1.5 * rp, 0, 0), .velocity = Vec3(0.5, 0, 0), .radius = rp, .density = rho});
  sim.add_particle({.position = Vec3(1.5 * rp, 0, 0), .velocity = Vec3(-0.5, 0, 0), .radius = rp, .density = rho});
  CHECK_THROWS_WITH(sim.run_until(4e-6), Catch::Contains("collision poison: non-finite force") &&
                                             Catch::Contains("id 1"));
}

TEST_CASE("free flight under a slow force is one velocity-Verlet step of the particle step") {
  // A particle in a harmonic trap that never touches anything: multi-rate stepping at Δt_p must be
  // the single-rate scheme at Δt_p (the same arithmetic, 1e-14), and that is within Verlet's phase
  // error ω²Δt²/24 per radian of the analytic x(t) = A cos ωt.
  const ContactParams cp{.particles = silica(1e-3), .walls = silica(1e-3), .laws = {}, .max_impact_speed = 1.0};
  const ContactEffect probe(cp);
  const SimulationParams multi = params_for(probe, {true, true}, 1e-12);
  const double dt = multi.time_step, m = 4.0 / 3.0 * pi * rp * rp * rp * rho;
  const double omega = 0.05 / dt, k = m * omega * omega, amplitude = 5 * rp, t_end = 40 / omega;
  double x[2];
  for (bool mr : {false, true}) {
    SimulationParams p = multi;
    if (!mr) {
      p.multi_rate = {};
      p.time_step_check = TimeStepCheck::off;  // the contact's step is not needed: nothing touches
    }
    Simulation sim(Domain(Vec3(-20e-6, -10e-6, -10e-6), Vec3(20e-6, 10e-6, 10e-6), {false, false, false}), p);
    sim.add_effect<ContactEffect>(cp);
    sim.add_effect<testing::HarmonicTrap>(k, Vec3::Zero());
    sim.add_particle({.position = Vec3(amplitude, 0, 0), .radius = rp, .density = rho});
    sim.run_until(t_end);
    x[mr] = sim.particles().position()[0][0];
  }
  CHECK(x[1] == Approx(x[0]).epsilon(1e-14));
  const double phase_error = omega * t_end * std::pow(omega * dt, 2) / 24.0;
  CHECK(std::abs(x[1] - amplitude * std::cos(omega * t_end)) < 2.0 * amplitude * phase_error);
}

TEST_CASE("a resting deposit under a rising load wakes and compacts as the resolved one does") {
  // Three particles stacked on a plane wall, pressed into it by a load rising from zero: after the
  // adhesive snap-in the stack compresses further as the load grows. Under multi-rate stepping
  // the particles come to rest, are woken each time their load has changed by rest_force, and
  // settle again; the compression by the load (from 10 % of the run to its end) must follow the
  // resolved run. Tolerance: the compression left unfollowed, F / k_N with k_N ≈ 20 N/m at the JKR
  // equilibrium (ContactEffect::collision_time's stiffness) and F the larger of rest_force (the
  // load change that wakes) and rest_net_force (a particle rests that far off its equilibrium),
  // plus 2 % of the compression; with the rest test's net force at rest_force and at ten times it
  // (example 08's ratio; here the speed test binds, and both rest alike).
  // The load changes by rest_force in ~10 particle steps, so that the particles can rest between
  // wakes; it reaches 2e-8 N, near the pull-off force F_C, after 0.2 ms.
  const double rest_force = 1e-10;
  const double rest_net_force = GENERATE(1e-10, 1e-9);
  const Vec3 rate(0, 0, -1e-4);  // N/s
  const double t_end = 2e-4;
  double top[2], squeeze[2];
  std::uint64_t woken = 0, rested = 0, missed = 0;
  double colliding_share = 0.0;
  for (bool mr : {false, true}) {
    const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 0.4};
    const ContactEffect probe(cp);
    Simulation sim(Domain(Vec3(-10e-6, -10e-6, 0), Vec3(10e-6, 10e-6, 20e-6), {true, true, false}),
                   params_for(probe, {mr, true}, rest_force, rest_net_force));
    sim.add_wall(std::make_unique<PlaneWall>(Vec3(0, 0, 0), Vec3(0, 0, 1)));
    sim.add_effect<ContactEffect>(cp);
    sim.add_effect<RisingLoad>(rate);
    for (int k = 0; k < 3; ++k)
      sim.add_particle({.position = Vec3(0, 0, rp * (1 + 2 * k)), .radius = rp, .density = rho});
    std::uint64_t colliding = 0, steps = 0;
    auto stack_top = [&] {
      double z_top = 0.0;
      for (const Vec3& x : sim.particles().position()) z_top = std::max(z_top, x[2]);
      return z_top;
    };
    double early = 0.0;
    while (sim.time() < t_end - 0.5 * sim.time_step()) {
      sim.step();
      colliding += sim.multi_rate_stats().colliding;
      ++steps;
      if (early == 0.0 && sim.time() >= 0.1 * t_end) early = stack_top();
    }
    top[mr] = stack_top();
    squeeze[mr] = early - top[mr];
    if (mr) {
      woken = sim.multi_rate_stats().woken_load + sim.multi_rate_stats().woken_check;
      rested = sim.multi_rate_stats().rested;
      missed = sim.multi_rate_stats().missed_contacts;
      colliding_share = double(colliding) / double(3 * steps);
    }
  }
  INFO("rest_net_force " << rest_net_force << " N; top of the stack: " << top[0] << " m (resolved), " << top[1] << " m (multi-rate); compression by the load "
                            << squeeze[0] << " m (resolved), " << squeeze[1] << " m (multi-rate); rested " << rested
                            << ", woken " << woken << ", share of particle steps sub-stepped " << colliding_share);
  REQUIRE(squeeze[0] > 0.0);
  CHECK(std::abs(squeeze[1] - squeeze[0]) < std::max(rest_force, rest_net_force) / 20.0 + 0.02 * squeeze[0]);
  CHECK(rested > 0);
  CHECK(woken > 0);
  CHECK(missed == 0);
  CHECK(colliding_share < 1.0);
}

TEST_CASE("a particle oscillating on its contact rests only when its net-force tolerance exceeds the swing m omega v") {
  // A particle adhered to a plane wall, started at the JKR zero-load overlap (δ = (2/3) 6^{1/3} δ_C)
  // with a normal speed v0 half the rest speed, oscillates on the contact with velocity amplitude
  // v0 and net-force amplitude m ω v0 (ω = √(k/m), k = 1.8 F_C / (6^{1/3} δ_C); weakly damped at
  // e = 0.99): the speed test passes at every step. With rest_net_force = 3 m ω v0 it rests after
  // the rest_steps calm steps; with 0.03 m ω v0 only once the damping has shrunk the swing below
  // that, many steps later (multi_rate.hpp, "Rest"), but within the 400 steps run.
  Material m = silica(12e-3);
  m.restitution = 0.99;
  const ContactParams cp{.particles = m, .walls = m, .laws = {}, .max_impact_speed = 0.4};
  const ContactEffect probe(cp);
  const double mass = 4.0 / 3.0 * pi * rp * rp * rp * rho;
  const ContactConstants c = contact_constants(combine(m, rp, mass, m, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), cp.laws);
  const double omega = std::sqrt(1.8 * c.pull_off_force / (cbrt6 * c.critical_overlap) / c.mass);
  const double v0 = 0.5e-5;  // params_for's rest_speed is 1e-5 m/s
  int rest_step[2] = {0, 0};
  for (int tight : {0, 1}) {
    const double net_force = (tight ? 0.03 : 3.0) * mass * omega * v0;
    Simulation sim(Domain(Vec3(-10e-6, -10e-6, 0), Vec3(10e-6, 10e-6, 20e-6), {true, true, false}),
                   params_for(probe, {true, true}, 1e-11, net_force));
    sim.add_wall(std::make_unique<PlaneWall>(Vec3(0, 0, 0), Vec3(0, 0, 1)));
    sim.add_effect<ContactEffect>(cp);
    const double overlap = 2.0 / 3.0 * cbrt6 * c.critical_overlap;
    sim.add_particle({.position = Vec3(0, 0, rp - overlap), .velocity = Vec3(0, 0, v0), .radius = rp, .density = rho});
    for (int step = 1; step <= 400 && rest_step[tight] == 0; ++step) {
      sim.step();
      if (sim.multi_rate_stats().rested > 0) rest_step[tight] = step;
    }
  }
  INFO("omega = " << omega << " rad/s, period " << 2 * pi / omega << " s, particle step " << params_for(probe, {true, true}, 1e-11).time_step
                  << " s; rested at particle step " << rest_step[0] << " (3 m omega v0), " << rest_step[1] << " (0.03 m omega v0)");
  CHECK(rest_step[0] == 5);  // rest_steps calm steps from the first
  CHECK(rest_step[1] > 10 * rest_step[0]);  // measured: 193 (params_for's rest_force alone would rest it at 5)
}

TEST_CASE("a resting particle struck by another wakes, and the impact goes as in the resolved run") {
  // A particle settles on a plane wall and comes to rest; a second one falls onto it at 0.2 m/s
  // along the wall normal. The struck one must wake before the contact forms (its neighbour is
  // within reach and moving), and the pair must end as in the single-rate run: the height of the
  // top particle after the impact to 1e-3 of r_p (the impacts' own agreement is 1e-7; the resting
  // particle's velocity, zeroed at rest, was below rest_speed = 1e-5 m/s).
  double top[2];
  std::uint64_t struck = 0, rested = 0;
  for (bool mr : {false, true}) {
    const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 0.4};
    const ContactEffect probe(cp);
    Simulation sim(Domain(Vec3(-10e-6, -10e-6, 0), Vec3(10e-6, 10e-6, 20e-6), {true, true, false}),
                   params_for(probe, {mr, true}, 1e-11));
    sim.add_wall(std::make_unique<PlaneWall>(Vec3(0, 0, 0), Vec3(0, 0, 1)));
    sim.add_effect<ContactEffect>(cp);
    sim.add_particle({.position = Vec3(0, 0, rp), .radius = rp, .density = rho});
    sim.run_until(2e-5);  // settles (and rests, under multi-rate stepping)
    if (mr) rested = sim.multi_rate_stats().rested;
    sim.add_particle({.position = Vec3(0, 0, 4 * rp), .velocity = Vec3(0, 0, -0.2), .radius = rp, .density = rho});
    sim.run_until(4e-5);
    double z = 0.0;
    for (const Vec3& x : sim.particles().position()) z = std::max(z, x[2]);
    top[mr] = z;
    if (mr) struck = sim.multi_rate_stats().woken_struck;
  }
  INFO("top particle at " << top[0] / rp << " r_p (resolved), " << top[1] / rp << " r_p (multi-rate); rested "
                          << rested << ", woken by a strike " << struck);
  CHECK(rested > 0);
  CHECK(struck > 0);
  CHECK(std::abs(top[1] - top[0]) < 1e-3 * rp);
}

TEST_CASE("multi-rate settings are checked") {
  const ContactParams cp{.particles = silica(1e-3), .walls = silica(1e-3), .laws = {}, .max_impact_speed = 1.0};
  const ContactEffect probe(cp);
  const Domain d(Vec3(-1e-5, -1e-5, -1e-5), Vec3(1e-5, 1e-5, 1e-5), {false, false, false});
  SimulationParams p = params_for(probe, {true, true}, 1e-12);
  SimulationParams fraction = p;
  fraction.time_step = 2.5 * p.multi_rate.collision_step;
  CHECK_THROWS_WITH(Simulation(d, fraction), Catch::Contains("time_step / collision_step"));
  SimulationParams no_speed = p;
  no_speed.multi_rate.rest_speed = 0.0;
  CHECK_THROWS_WITH(Simulation(d, no_speed), Catch::Contains("rest_speed"));
  SimulationParams reach = p;
  reach.multi_rate.approach_factor = 0.5;
  CHECK_THROWS_WITH(Simulation(d, reach), Catch::Contains("approach_factor"));
  SimulationParams net_force = p;
  net_force.multi_rate.rest_net_force = -1e-12;
  CHECK_THROWS_WITH(Simulation(d, net_force), Catch::Contains("rest_net_force = -1e-12"));
}

TEST_CASE("the contact forces on a collision set are those of the full pair loop") {
  // A dense lattice of touching particles with random velocities and spins around a cylinder
  // (a fiber along z, the lattice's sites inside it left out): evaluated on a collision set (every
  // third particle; > 4096 list slots, so the threaded path runs when OMP_NUM_THREADS > 1; the
  // fiber's contacts from the set's wall candidates), each member must receive exactly the force
  // and torque the full loop gives it (the same pairs and walls, summed in another order: 1e-12 of
  // the largest force).
  const int m = 13;
  const double spacing = 1.98 * rp;
  const Domain d(Vec3::Zero(), Vec3::Constant(m * spacing), {true, true, true});
  ParticleStore p;
  p.enable(OptionalField::torque);
  Rng rng(7);
  const Vec3 axis_point = Vec3::Constant(0.5 * m * spacing);
  const double fiber_radius = 2.97 * rp;  // the nearest sites outside, 2 spacings from the axis, overlap it by 0.01 r_p
  std::size_t touching_the_fiber = 0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        const Vec3 x = spacing * Vec3(i + 0.5, j + 0.5, k + 0.5);
        const double from_axis = std::hypot(x[0] - axis_point[0], x[1] - axis_point[1]);
        if (from_axis < fiber_radius + 0.5 * rp) continue;
        touching_the_fiber += from_axis < fiber_radius + rp;
        p.add({.position = x,
               .velocity = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 1e-2,
               .angular_velocity = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 1e4,
               .radius = rp, .density = rho});
      }
  REQUIRE(touching_the_fiber > 0);
  NeighborList list(0.5 * rp);
  list.build(p, d);
  const std::vector<std::shared_ptr<const Wall>> walls{
      std::make_shared<CylinderWall>(axis_point, Vec3(0, 0, 1), fiber_radius)};
  const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 1.0};
  ContactEffect full_loop(cp), on_set(cp);
  const std::size_t n = p.size();
  std::vector<Vec3> f_full(n, Vec3::Zero()), t_full(n, Vec3::Zero()), f_set(n, Vec3::Zero()), t_set(n, Vec3::Zero());
  const StepContext all{d, &list, walls, 0.0, 0.0, 0};
  full_loop.add_forces(all, p, {f_full, t_full});
  std::vector<std::uint32_t> members;
  std::vector<std::uint8_t> member(n, 0);
  for (std::size_t i = 0; i < n; i += 3) {
    members.push_back(static_cast<std::uint32_t>(i));
    member[i] = 1;
  }
  const CollisionSet set{members, member, 1};
  const StepContext subset{d, &list, walls, 0.0, 0.0, 0, &set};
  on_set.add_forces(subset, p, {f_set, t_set});
  double largest = 0.0, force_error = 0.0, torque_error = 0.0, torque_scale = 0.0;
  for (std::size_t i : members) {
    largest = std::max(largest, f_full[i].norm());
    torque_scale = std::max(torque_scale, t_full[i].norm());
    force_error = std::max(force_error, (f_set[i] - f_full[i]).norm());
    torque_error = std::max(torque_error, (t_set[i] - t_full[i]).norm());
  }
  INFO("largest force " << largest << " N, error " << force_error << "; largest torque " << torque_scale
                        << " N m, error " << torque_error);
  REQUIRE(largest > 0.0);
  CHECK(force_error <= 1e-12 * largest);
  CHECK(torque_error <= 1e-12 * torque_scale);
  std::size_t touched = 0;  // non-members receive nothing
  for (std::size_t i = 0; i < n; ++i) touched += !member[i] && f_set[i] != Vec3::Zero();
  CHECK(touched == 0);

  // With the walls' gaps given (StepContext::wall_gaps, as multi-rate stepping finds them once per
  // particle step) the wall candidates and the sub-step needs come from them instead of asking the
  // walls: the same forces and needs, bit for bit.
  std::vector<double> gaps(n);
  for (std::size_t i = 0; i < n; ++i) gaps[i] = walls[0]->proximity(p.position()[i], d).distance - p.radius()[i];
  const StepContext with_gaps{d, &list, walls, 0.0, 1e-7, 0, &set, gaps};
  const StepContext without_gaps{d, &list, walls, 0.0, 1e-7, 0, &set};
  ContactEffect gapped(cp);
  std::vector<Vec3> f_gaps(n, Vec3::Zero()), t_gaps(n, Vec3::Zero());
  gapped.add_forces({d, &list, walls, 0.0, 0.0, 0, &set, gaps}, p, {f_gaps, t_gaps});
  CHECK(f_gaps == f_set);
  CHECK(t_gaps == t_set);
  const double unlimited = std::numeric_limits<double>::infinity();
  std::vector<double> need_with(n, unlimited), need_without(n, unlimited);
  gapped.limit_collision_steps(with_gaps, p, need_with);
  on_set.limit_collision_steps(without_gaps, p, need_without);
  CHECK(need_with == need_without);
}

TEST_CASE("a particle approaching a wall alone takes its sub-step from the wall, with or without the gaps given") {
  // One sphere 0.1 r_p from a fiber, moving at 1 m/s towards it, no other particle near: its need
  // comes from the wall alone (the Hertz time at 1 m/s over safety_factor, or the neck's range),
  // and the walls' gaps given by the stepper (StepContext::wall_gaps) must not skip it.
  const Domain d(Vec3::Zero(), Vec3::Constant(40 * rp), {true, true, false});
  ParticleStore p;
  p.enable(OptionalField::torque);
  const Vec3 axis_point(20 * rp, 20 * rp, 0);
  p.add({.position = axis_point + Vec3(4.1 * rp, 0, 20 * rp), .velocity = Vec3(-1, 0, 0), .radius = rp, .density = rho});
  NeighborList list(0.5 * rp);
  list.build(p, d);
  const std::vector<std::shared_ptr<const Wall>> walls{std::make_shared<CylinderWall>(axis_point, Vec3(0, 0, 1), 3 * rp)};
  const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 1.0};
  const std::vector<std::uint32_t> members{0};
  const std::vector<std::uint8_t> member{1};
  const CollisionSet set{members, member, 1};
  const std::vector<double> gaps{walls[0]->proximity(p.position()[0], d).distance - rp};
  const double unlimited = std::numeric_limits<double>::infinity();
  std::vector<double> need_with(1, unlimited), need_without(1, unlimited);
  ContactEffect a(cp), b(cp);
  a.limit_collision_steps({d, &list, walls, 0.0, 1e-7, 0, &set, gaps}, p, need_with);
  b.limit_collision_steps({d, &list, walls, 0.0, 1e-7, 0, &set}, p, need_without);
  INFO("gap " << gaps[0] / rp << " r_p; need " << need_with[0] << " s with the gaps, " << need_without[0] << " s without");
  CHECK(gaps[0] == Approx(0.1 * rp).epsilon(1e-9));
  CHECK(std::isfinite(need_without[0]));
  CHECK(need_with[0] == need_without[0]);
}

TEST_CASE("the adaptive sub-step of a contact rolling at a steady overlap follows its normal speed") {
  // Two adhered spheres at the JKR equilibrium overlap, one launched sideways with a spin, so that
  // it rolls and slides round the other at 0.5 m/s without approaching it. Only the speed along
  // the normal drives the normal contact (its touch and break), so the adaptive sub-step is set
  // by the contact's oscillation period, not by the 0.5 m/s, and still reproduces the fixed
  // sub-step (the contact's collision time at max_impact_speed = 1 m/s) to within the first-
  // order error of the force jumps: 1e-3 of the relative displacement, as the impacts above.
  const ContactParams cp{.particles = silica(1e-3), .walls = silica(1e-3), .laws = {}, .max_impact_speed = 1.0};
  const ContactEffect probe(cp);
  const double modulus = 2e8 / (2 * (1 - 0.33 * 0.33)), radius = 0.5 * rp;  // the pair's E* and R*
  const double overlap = overlap_ratio(1.0) * critical_overlap(equilibrium_contact_radius(1e-3, radius, modulus), radius);
  Vec3 final_offset[2];
  std::uint64_t substeps[2];
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    Simulation sim(Domain(Vec3::Constant(-20e-6), Vec3::Constant(20e-6), {false, false, false}),
                   params_for(probe, {true, false, adaptive == 1}, 0.0));
    sim.add_effect<ContactEffect>(cp);
    sim.add_particle({.position = Vec3::Zero(), .radius = rp, .density = rho});
    sim.add_particle({.position = Vec3(2 * rp - overlap, 0, 0), .velocity = Vec3(0, 0.5, 0),
                      .angular_velocity = Vec3(0, 0, 0.5 / rp), .radius = rp, .density = rho});
    sim.run_until(2e-6);
    const auto x = sim.particles().position();
    const std::size_t a = sim.particles().id()[0] == 0 ? 0 : 1;
    final_offset[adaptive] = x[1 - a] - x[a];
    substeps[adaptive] = sim.multi_rate_stats().substeps;
    CHECK(sim.multi_rate_stats().missed_contacts == 0);
  }
  INFO("offset " << final_offset[0].transpose() << " (fixed sub-step, " << substeps[0] << " sub-steps) against "
                 << final_offset[1].transpose() << " (adaptive, " << substeps[1] << ")");
  CHECK((final_offset[1] - final_offset[0]).norm() <= 1e-3 * final_offset[0].norm());
  CHECK(substeps[1] * 3 < substeps[0]);  // measured: 230 against 46 000 (the full speed, 1 m/s, gave the fixed step)
}

namespace {

// A periodic layer of 8 × 8 adhered spheres, settled (on a plane wall, or floating), struck at
// 1 m/s from above at one sphere. Scheme 0: the fixed step Δt_c; 1: one adaptive level; 2: two levels.
struct LayerImpact {
  std::vector<Vec3> before, after;  // the layer's positions before the impact and at the end, by id
  Vec3 momentum = Vec3::Zero();     // Σ m v at the end
  std::uint64_t evaluated = 0, two_level_steps = 0;  // particle sub-steps evaluated in the impact
};
LayerImpact layer_impact(int scheme, double oscillation_steps, bool wall) {
  const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 1.0,
                         .oscillation_steps = oscillation_steps};
  const ContactEffect probe(cp);
  constexpr int side = 8;
  const double spacing = 2 * rp * (1 - 1e-3), half = 0.5 * side * spacing;
  Simulation sim(Domain(Vec3(-half, -half, 0), Vec3(half, half, 20e-6), {true, true, false}),
                 params_for(probe, {true, false, scheme > 0, scheme == 2}, 0.0));
  if (wall) sim.add_wall(std::make_unique<PlaneWall>(Vec3(0, 0, 0), Vec3(0, 0, 1)));
  sim.add_effect<ContactEffect>(cp);
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b)
      sim.add_particle({.position = Vec3((a - 0.5 * (side - 1)) * spacing, (b - 0.5 * (side - 1)) * spacing,
                                         rp * (1 - 1e-3)),
                        .radius = rp, .density = rho});
  LayerImpact out;
  auto layer = [&] {
    std::vector<Vec3> x(side * side);
    for (std::size_t i = 0; i < x.size(); ++i) x[sim.particles().id()[i]] = sim.particles().position()[i];
    return x;
  };
  sim.run_until(1e-5);  // the layer settles
  out.before = layer();
  sim.add_particle({.position = Vec3(-0.5 * spacing, -0.5 * spacing, 4 * rp), .velocity = Vec3(0, 0, -1.0),
                    .radius = rp, .density = rho});
  const std::uint64_t before = sim.multi_rate_stats().collision_substeps;
  sim.run_until(1.8e-5);  // 2 r_p of approach, the impact, the rebound and the layer at rest again
  out.after = layer();
  out.evaluated = sim.multi_rate_stats().collision_substeps - before;
  out.two_level_steps = sim.multi_rate_stats().two_level_steps;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) out.momentum += sim.particles().mass()[i] * sim.particles().velocity()[i];
  CHECK(sim.multi_rate_stats().missed_contacts == 0);
  return out;
}

double largest_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

}  // namespace

TEST_CASE("two-level sub-steps conserve momentum exactly: each pair acts on both members at its own rate") {
  // r-RESPA with pair forces: a pair's force reaches both its members at the same kicks, fine or
  // coarse, so Σ m v is conserved to round-off, as in one level. A floating layer (no wall) struck
  // at 1 m/s: the total momentum stays the impactor's, m × 1 m/s, to 1e-12.
  const LayerImpact two = layer_impact(2, 20.0, false);
  const double m = 4.0 / 3.0 * pi * rp * rp * rp * rho;
  INFO("momentum " << two.momentum.transpose() << " kg m/s against (0, 0, " << -m << "); " << two.two_level_steps
                   << " particle steps in two levels");
  REQUIRE(two.two_level_steps > 0);
  CHECK((two.momentum - Vec3(0, 0, -m)).norm() < 1e-12 * m);
}

TEST_CASE("two-level sub-steps converge to the resolved impact on a settled layer as the coarse step shrinks") {
  // The layer's pairs away from the impact take the coarse sub-step, which resolves their own
  // oscillation (oscillation_steps per period) but not the pulse the impact sends through them:
  // the layer's final rearrangement (~2e-3 r_p) differs from the fixed step's by about itself at
  // 20 steps per period (the default; measured 3.4e-3 r_p), and the difference falls as the
  // coarse step shrinks, roughly as its square (1.4e-3, 4.4e-4, 8.7e-5 r_p at 40, 80, 160). One
  // level, which sub-steps the whole layer at the impact's step, is within 4e-6 r_p. Checked:
  // at 80 steps per period under a quarter of the rearrangement, and at least 4 times closer
  // than at 20; fewer particle sub-steps evaluated than one level at either.
  const LayerImpact fixed = layer_impact(0, 20.0, true);
  const double rearrangement = largest_difference(fixed.after, fixed.before);
  double deviation[2];
  int k = 0;
  for (double oscillation_steps : {20.0, 80.0}) {
    const LayerImpact one = layer_impact(1, oscillation_steps, true), two = layer_impact(2, oscillation_steps, true);
    deviation[k++] = largest_difference(two.after, fixed.after);
    INFO(oscillation_steps << " sub-steps per oscillation: layer rearranged by " << rearrangement / rp
                           << " r_p; two levels differ from the fixed step by " << deviation[k - 1] / rp
                           << " r_p, one level by " << largest_difference(one.after, fixed.after) / rp
                           << " r_p; particle sub-steps evaluated " << two.evaluated << " (two levels) against "
                           << one.evaluated << " (one level), " << two.two_level_steps << " steps in two levels");
    CHECK(largest_difference(one.after, fixed.after) < 1e-5 * rp);
    CHECK(two.two_level_steps > 0);
    CHECK(two.evaluated < one.evaluated);
  }
  CHECK(deviation[1] < 0.25 * rearrangement);
  CHECK(deviation[1] * 4 < deviation[0]);
}

TEST_CASE("multi-rate stepping of a dense pile goes the same on one thread and on two") {
  // From 1 024 particles classify, and from 512 member pairs the sub-step plan and the contact
  // sets, run threaded: a 12 x 12 x 8 lattice of adhered particles (1 056 outside a cylinder
  // wall), 5 % of them launched at up to 0.3 m/s into the others, stepped 30 particle steps with
  // resting and two-level sub-steps on one thread and on two. The decisions (who collides, rests,
  // is struck; the sub-step counts) must be the same, and the positions the same to round-off (the
  // contact sums are added in another order on two threads: 1e-9 r_p). A thread's range of
  // classify shifted by one particle is caught.
  auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 1.0};
    const ContactEffect probe(cp);
    const double spacing = 1.98 * rp;
    SimulationParams p = params_for(probe, {true, true, true, true}, 1.0);  // at rest once slow
    p.multi_rate.rest_speed = 2e-2;
    Simulation sim(Domain(Vec3::Zero(), Vec3(12 * spacing, 12 * spacing, 8 * spacing), {true, true, true}), p);
    sim.add_wall(std::make_unique<CylinderWall>(Vec3(6 * spacing, 6 * spacing, 0), Vec3(0, 0, 1), 2.97 * rp));
    sim.add_effect<ContactEffect>(cp);
    Rng rng(11);
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j)
        for (int k = 0; k < 8; ++k) {
          const Vec3 x = spacing * Vec3(i + 0.5, j + 0.5, k + 0.5);
          if (std::hypot(x[0] - 6 * spacing, x[1] - 6 * spacing) < 3.47 * rp) continue;  // inside the fiber
          const bool striker = rng.uniform(0, 1) < 0.05;
          sim.add_particle({.position = x,
                            .velocity = striker ? Vec3(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 0.3)
                                                : Vec3(Vec3::Zero()),
                            .radius = rp, .density = rho});
        }
    for (int s = 0; s < 30; ++s) sim.step();
    omp_set_num_threads(saved);
    std::vector<Vec3> x(sim.particles().size());
    for (std::size_t i = 0; i < x.size(); ++i) x[sim.particles().id()[i]] = sim.particles().position()[i];
    return std::pair{sim.multi_rate_stats(), x};
  };
  const auto [one, x1] = run(1);
  const auto [two, x2] = run(2);
  INFO("one thread: " << describe(one) << "\ntwo threads: " << describe(two));
  REQUIRE(x1.size() > 1024);
  CHECK(one.rested > 0);
  CHECK(one.woken_struck > 0);
  CHECK(one.two_level_steps > 0);
  CHECK(two.colliding == one.colliding);
  CHECK(two.resting == one.resting);
  CHECK(two.rested == one.rested);
  CHECK(two.woken_struck == one.woken_struck);
  CHECK(two.substeps == one.substeps);
  CHECK(two.collision_substeps == one.collision_substeps);
  CHECK(two.missed_contacts == one.missed_contacts);
  CHECK(largest_difference(x1, x2) < 1e-9 * rp);
}

TEST_CASE("the time steps are chosen from the registered effects: contact for Δt_c, the slow ones for Δt_p") {
  // Δt_c = 0.9 × the contact's stable step (its collision time / safety factor, for the typical
  // particle); Δt_p the largest whole multiple of Δt_c within 0.025 × the slow effect's stable
  // step and within travel / speed; single-rate stepping takes Δt_c alone.
  const ContactParams cp{.particles = silica(12e-3), .walls = silica(12e-3), .laws = {}, .max_impact_speed = 0.4};
  const ContactEffect probe(cp);
  const double stable = probe.collision_time(rp, rho) / probe.params().safety_factor, dt_c = 0.9 * stable;
  const Domain domain(Vec3::Constant(-1e-5), Vec3::Constant(1e-5), {false, false, false});
  for (bool mr : {false, true}) {
    SimulationParams params{.neighbor_skin = 0.5 * rp};
    if (mr) params.multi_rate = {.enabled = true, .rest_speed = 1e-5, .rest_force = 1e-12};
    Simulation sim(domain, params);
    CHECK_THROWS_WITH(sim.choose_time_steps({.radius = rp, .density = rho}), Catch::Contains("no registered effect"));
    sim.add_effect<ContactEffect>(cp);
    sim.add_effect<testing::StableStepOnly>(4000 * stable);  // 0.025 × it = 100 stable steps = 111.1 Δt_c
    sim.add_particle({.position = Vec3::Zero(), .radius = rp, .density = rho});
    CHECK_THROWS_WITH(sim.step(), Catch::Contains("no time step"));
    const double dt_p = sim.choose_time_steps({.radius = rp, .density = rho});
    CHECK(sim.collision_step() == Approx(dt_c).epsilon(1e-15));
    CHECK(dt_p == Approx(mr ? 111 * dt_c : dt_c).epsilon(1e-15));
    CHECK(sim.substeps() == (mr ? 111 : 1));
    if (mr) {  // the travel limit, and an imposed ratio
      CHECK(sim.choose_time_steps({.radius = rp, .density = rho}, {.travel = 50.5 * dt_c * 0.1, .speed = 0.1}) ==
            Approx(50 * dt_c).epsilon(1e-12));
      CHECK(sim.choose_time_steps({.radius = rp, .density = rho}, {.substeps = 7}) == Approx(7 * dt_c).epsilon(1e-15));
    }
    sim.step();
    CHECK_THROWS_WITH(sim.choose_time_steps({.radius = rp, .density = rho}), Catch::Contains("has begun"));
  }
}
