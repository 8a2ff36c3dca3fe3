// The drag Effect in the engine: relaxation to the gas velocity and spin with the analytic time
// constants of Eq. (5), and the effect's input checks.
#include <cmath>
#include <memory>

#include <catch2/catch.hpp>
#include <clog/core.hpp>
#include <clog/drag.hpp>

using namespace clog;
using namespace clog::drag;
using Approx = Catch::Detail::Approx;

namespace {

const GasProperties air{.viscosity = 1.79e-5, .density = 1.25};  // Table I
constexpr double rp = 1e-6, rho_p = 2500.0;

Simulation make_scene(double dt) {
  const Domain domain(Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3), {true, true, true});
  SimulationParams numerics;
  numerics.time_step = dt;
  return Simulation(domain, numerics);
}

}  // namespace

TEST_CASE("a particle released at rest in uniform flow relaxes with the Stokes time") {
  const Vec3 U(0.1, -0.02, 0.05);
  ParticleStore probe;
  probe.add({.radius = rp, .density = rho_p});
  const double tau = translational_relaxation_time(probe.mass()[0], air.viscosity, 2 * rp);
  // Analytic: τ_p = m/(3π μ d) = 2 ρ_p r²/(9 μ) = 31.0 μs for Table I's smallest particle.
  REQUIRE(tau == Approx(2.0 * rho_p * rp * rp / (9.0 * air.viscosity)).epsilon(1e-12));

  Simulation sim = make_scene(tau / 1000.0);
  sim.add_effect(std::make_unique<DragEffect>(air, std::make_shared<UniformGas>(U),
                                              std::make_unique<StokesDrag>()));
  sim.add_particle({.position = Vec3(5e-4, 5e-4, 5e-4), .radius = rp, .density = rho_p});
  for (double t_over_tau : {0.5, 1.0, 3.0}) {
    sim.run_until(t_over_tau * tau);
    const double t = sim.time();
    // v(t) = U (1 − e^{−t/τ}); the Verlet scheme evaluates drag at the half-step velocity, first
    // order in Δt/τ = 1e-3 (integrator.hpp), so 2e-3 of |U| bounds the error.
    const Vec3 expected = U * (1.0 - std::exp(-t / tau));
    CHECK((sim.particles().velocity()[0] - expected).norm() < 2e-3 * U.norm());
  }
}

TEST_CASE("the friction factor shortens the relaxation time by 1/f") {
  // Dense gas fraction φ_f = 0.6 with Wen–Yu at Re_p ≈ 1e-3 (μm particle, slip ≤ 0.01 m/s):
  // f = (1 + 0.15 Re^0.687) 0.6^{−3.65} = 6.46 (1 + < 2e-3) (model B: the total force, Wen & Yu's
  // model-A 0.6^{−2.65} over φ_f), τ = τ_Stokes / f.
  const Vec3 U(0.01, 0.0, 0.0);
  const double phi = 0.6;
  ParticleStore probe;
  probe.add({.radius = rp, .density = rho_p});
  const double f = std::pow(phi, -3.65);
  const double tau = translational_relaxation_time(probe.mass()[0], air.viscosity, 2 * rp, f);
  Simulation sim = make_scene(tau / 1000.0);
  sim.add_effect(std::make_unique<DragEffect>(air, std::make_shared<UniformGas>(U, phi),
                                              std::make_unique<WenYuDrag>()));
  sim.add_particle({.position = Vec3(5e-4, 5e-4, 5e-4), .radius = rp, .density = rho_p});
  sim.run_until(tau);
  // Tolerance: 2e-3 (scheme, as above) + 2e-3 (the Re-dependence of f neglected in τ).
  CHECK(sim.particles().velocity()[0][0] ==
        Approx(U[0] * (1.0 - std::exp(-sim.time() / tau))).epsilon(4e-3));
}

TEST_CASE("rotational drag spins a particle up to half the gas vorticity") {
  // M = −π μ d³ (Ω − ω_f/2): Ω(t) = ω_f/2 + (Ω0 − ω_f/2) e^{−t/τ_Ω}, τ_Ω = I/(π μ d³).
  const Vec3 vorticity(0.0, 0.0, 2000.0), spin0(300.0, 0.0, 0.0);
  ParticleStore probe;
  probe.add({.radius = rp, .density = rho_p});
  const double tau = rotational_relaxation_time(probe.inertia()[0], air.viscosity, 2 * rp);
  // For a solid sphere τ_Ω = (3/10) τ_p (drag_law.hpp).
  CHECK(tau == Approx(0.3 * translational_relaxation_time(probe.mass()[0], air.viscosity, 2 * rp)));
  Simulation sim = make_scene(tau / 1000.0);
  sim.add_effect(std::make_unique<DragEffect>(
      air, std::make_shared<UniformGas>(Vec3::Zero(), 1.0, vorticity), std::make_unique<StokesDrag>()));
  sim.add_particle({.position = Vec3(5e-4, 5e-4, 5e-4), .angular_velocity = spin0, .radius = rp,
                    .density = rho_p});
  sim.run_until(tau);
  const Vec3 expected = 0.5 * vorticity + (spin0 - 0.5 * vorticity) * std::exp(-sim.time() / tau);
  // First order in Δt/τ = 1e-3 as the translation (integrator.hpp); 2e-3 of the initial offset.
  CHECK((sim.particles().angular_velocity()[0] - expected).norm() <
        2e-3 * (spin0 - 0.5 * vorticity).norm());
}

TEST_CASE("the drag effect reports its stable time step and skips deposited particles on request") {
  ParticleStore p;
  p.add({.radius = rp, .density = rho_p});
  DragEffect rot(air, std::make_shared<UniformGas>(Vec3::Zero()), std::make_unique<StokesDrag>());
  DragEffect trans(air, std::make_shared<UniformGas>(Vec3::Zero()), std::make_unique<StokesDrag>(),
                   {.rotational = false});
  const double tau_p = translational_relaxation_time(p.mass()[0], air.viscosity, 2 * rp);
  CHECK(*trans.stable_time_step(p) == Approx(2.0 * tau_p));
  CHECK(*rot.stable_time_step(p) == Approx(2.0 * 0.3 * tau_p));  // τ_Ω = 0.3 τ_p is shorter

  DragEffect frozen(air, std::make_shared<UniformGas>(Vec3(1, 0, 0)), std::make_unique<StokesDrag>(),
                    {.rotational = false, .skip_deposited = true});
  p.add({.radius = rp, .density = rho_p});
  p.flags()[1] |= flag_deposited;
  std::vector<Vec3> force(2, Vec3::Zero());
  const Domain domain(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true});
  const StepContext ctx{domain, nullptr, {}, 0.0, 1e-6, 0};
  frozen.add_forces(ctx, p, {force, {}});
  // Stokes: F = 3π μ d U on the free particle, none on the deposited one.
  CHECK(force[0][0] == Approx(3.0 * units::pi * air.viscosity * 2 * rp));
  CHECK(force[1].norm() == 0.0);
  // The forces are kept for the coupling's drag reaction (Eq. 3), in the same order.
  REQUIRE(frozen.last_drag_forces().size() == 2);
  CHECK(frozen.last_drag_forces()[0] == force[0]);
  CHECK(frozen.last_drag_forces()[1].norm() == 0.0);
  CHECK(frozen.last_friction_factors()[0] == 1.0);
}

TEST_CASE("bad drag input is refused naming parameter, value and range") {
  auto gas = std::make_shared<UniformGas>(Vec3::Zero());
  CHECK_THROWS_WITH(DragEffect({.viscosity = -1e-5, .density = 1.25}, gas, std::make_unique<StokesDrag>()),
                    Catch::Contains("viscosity = -1e-05") && Catch::Contains("0 < viscosity"));
  CHECK_THROWS_WITH(DragEffect(air, nullptr, std::make_unique<StokesDrag>()),
                    Catch::Contains("sampler"));
  CHECK_THROWS_WITH(DragEffect(air, gas, std::make_unique<StokesDrag>(), {.resample_distance = -1e-9}),
                    Catch::Contains("resample_distance = -1e-09") && Catch::Contains("0 <= resample_distance"));
  CHECK_THROWS_WITH(UniformGas(Vec3::Zero(), 1.2),
                    Catch::Contains("gas_fraction = 1.2") && Catch::Contains("0 < gas_fraction <= 1"));

  // A sampler returning an impossible gas fraction stops the evaluation naming the particle.
  class BadGas final : public GasSampler {
   public:
    GasSample sample_at(const Vec3&) const override { return {Vec3::Zero(), Vec3::Zero(), -0.5}; }
  };
  DragEffect drag(air, std::make_shared<BadGas>(), std::make_unique<BenyahiaDrag>());
  ParticleStore p;
  p.add({.radius = rp, .density = rho_p});
  std::vector<Vec3> force(1, Vec3::Zero());
  const Domain domain(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true});
  const StepContext ctx{domain, nullptr, {}, 0.0, 1e-6, 0};
  CHECK_THROWS_WITH(drag.add_forces(ctx, p, {force, {}}),
                    Catch::Contains("particle id 0") && Catch::Contains("gas_fraction = -0.5"));
}

namespace {

// A linear shear flow v_f = (G y, 0, 0) that counts its samples; its revision is set by the test.
class CountingShear final : public GasSampler {
 public:
  explicit CountingShear(double shear) : shear_(shear) {}
  GasSample sample_at(const Vec3& x) const override {
    ++samples;
    return {Vec3(shear_ * x[1], 0.0, 0.0), Vec3(0.0, 0.0, -shear_), 1.0};
  }
  std::optional<std::uint64_t> revision() const override { return revision_; }
  mutable std::size_t samples = 0;
  std::optional<std::uint64_t> revision_ = 1;

 private:
  double shear_;
};

}  // namespace

TEST_CASE("drag samples are reused only while the gas and the particle stay put") {
  const double G = 1e4;  // 1/s: v_f = 0.01 m/s one micrometre off the axis
  auto gas = std::make_shared<CountingShear>(G);
  const Domain domain(Vec3::Zero(), Vec3(1, 1, 1), {true, true, true});
  const StepContext ctx{domain, nullptr, {}, 0.0, 1e-6, 0};
  ParticleStore p;
  for (int i = 0; i < 4; ++i) p.add({.position = Vec3(0.1, 0.1 + 1e-5 * i, 0.1), .radius = rp, .density = rho_p});
  std::vector<Vec3> force(4), torque(4);
  auto evaluate = [&](DragEffect& drag) {
    force.assign(p.size(), Vec3::Zero());
    torque.assign(p.size(), Vec3::Zero());
    drag.add_forces(ctx, p, {force, torque});
  };
  // Stokes drag in the shear at the particle's own position: F_x = 3π μ d (G y − v_x).
  auto stokes_x = [&](std::size_t i) { return 3.0 * units::pi * air.viscosity * 2 * rp * G * p.position()[i][1]; };

  SECTION("resample distance 0: a particle that has not moved keeps its sample, exactly") {
    DragEffect drag(air, gas, std::make_unique<StokesDrag>());
    evaluate(drag);
    CHECK(gas->samples == 4);
    p.position()[2][1] += 1e-12;  // one particle moves, by anything
    evaluate(drag);
    CHECK(gas->samples == 5);
    for (std::size_t i = 0; i < 4; ++i) CHECK(force[i][0] == Approx(stokes_x(i)).epsilon(1e-12));
    gas->revision_ = 2;  // the gas changed: every sample is taken anew
    evaluate(drag);
    CHECK(gas->samples == 9);
    gas->revision_ = std::nullopt;  // a sampler without a revision: never reused
    evaluate(drag);
    evaluate(drag);
    CHECK(gas->samples == 17);
  }

  SECTION("a resample distance d keeps a sample within d, off by at most |grad v_f| d") {
    const double d = 1e-3 * rp;
    DragEffect drag(air, gas, std::make_unique<StokesDrag>(), {.resample_distance = d});
    evaluate(drag);
    p.position()[0][1] += 0.9 * d;  // kept: the force is that of the old point
    p.position()[1][1] += 1.1 * d;  // sampled anew
    evaluate(drag);
    CHECK(gas->samples == 5);
    const double per_metre = 3.0 * units::pi * air.viscosity * 2 * rp * G;  // |∂F_x/∂y|
    CHECK(std::abs(force[0][0] - stokes_x(0)) == Approx(0.9 * d * per_metre).epsilon(1e-6));
    CHECK(std::abs(force[0][0] - stokes_x(0)) <= d * per_metre);
    CHECK(force[1][0] == Approx(stokes_x(1)).epsilon(1e-12));
    // The torque from the kept vorticity too (uniform here): −π μ d³ (0 − ω_f/2).
    CHECK(torque[0][2] == Approx(-units::pi * air.viscosity * std::pow(2 * rp, 3) * G / 2).epsilon(1e-12));
  }

  SECTION("an injected particle, or one moved in the store, is sampled anew") {
    DragEffect drag(air, gas, std::make_unique<StokesDrag>(), {.resample_distance = 1e-3 * rp});
    evaluate(drag);
    p.add({.position = Vec3(0.1, 0.2, 0.1), .radius = rp, .density = rho_p});  // appended
    evaluate(drag);
    CHECK(gas->samples == 5);
    CHECK(force[4][0] == Approx(stokes_x(4)).epsilon(1e-12));
    const std::vector<std::uint32_t> reversed{4, 3, 2, 1, 0};
    p.permute(reversed);  // every index but the middle one now holds another particle
    evaluate(drag);
    CHECK(gas->samples == 9);
    for (std::size_t i = 0; i < 5; ++i) CHECK(force[i][0] == Approx(stokes_x(i)).epsilon(1e-12));
  }
}
