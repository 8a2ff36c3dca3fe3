// Gas → particle interpolation and particle → gas deposition, and the momentum balance of the
// two-way exchange.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "clog/coupling.hpp"

using namespace clog;
using namespace clog::coupling;
using Approx = Catch::Detail::Approx;

namespace {
constexpr double kRp = 1e-6;
}

TEST_CASE("Trilinear interpolation reproduces a linear gas velocity exactly", "[coupling][interpolation]") {
  // Walls on every side (no periodic wrap) so that a linear field is admissible on the grid.
  Domain domain({0, 0, 0}, {20 * kRp, 16 * kRp, 12 * kRp}, {false, false, false});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries{}, {}, {.spacing = kRp});
  const Vec3 a(0.1, -0.2, 0.05);
  const Eigen::Matrix3d b = (Eigen::Matrix3d() << 1e3, 2e3, -5e2, 3e2, -1e3, 4e2, 7e2, 1e2, 2e3).finished();
  for (int d = 0; d < 3; ++d)
    for (std::size_t f = 0; f < gas.grid().face_count(d); ++f) {
      const Vec3 x = gas.grid().face_center(d, gas.grid().face_coords(d, f));
      gas.velocity()[d][f] = a[d] + b.row(d).dot(x);
    }
  GridGasSampler sampler(gas);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    // Points at least one cell inside, where all eight nodes of every component exist.
    const Vec3 x(kRp * (1 + 18 * u(rng)), kRp * (1 + 14 * u(rng)), kRp * (1 + 10 * u(rng)));
    const drag::GasSample s = sampler.sample_at(x);
    for (int d = 0; d < 3; ++d) CHECK(s.velocity[d] == Approx(a[d] + b.row(d).dot(x)).margin(1e-15));
    CHECK(s.gas_fraction == Approx(1.0).epsilon(1e-15));
    // Uniform velocity gradient: ω = ∇ × v exactly (central differences are exact for linear fields
    // away from the walls).
    if (x.minCoeff() > 2 * kRp && x[0] < 18 * kRp && x[1] < 14 * kRp && x[2] < 10 * kRp) {
      const Vec3 curl(b(2, 1) - b(1, 2), b(0, 2) - b(2, 0), b(1, 0) - b(0, 1));
      for (int d = 0; d < 3; ++d) CHECK(s.vorticity[d] == Approx(curl[d]).epsilon(1e-9));
    }
  }
}

TEST_CASE("The grid sampler's revision changes with every gas step, gas fraction and refresh, and only then",
          "[coupling][interpolation]") {
  // What the drag's reused samples rely on (DragOptions::resample_distance): a sample taken at one
  // revision is the gas of every later call with the same revision.
  Domain domain({0, 0, 0}, {8 * kRp, 8 * kRp, 8 * kRp}, {false, true, true});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = 2 * kRp});
  GridGasSampler sampler(gas);
  const Vec3 x(3 * kRp, 4 * kRp, 4 * kRp);
  auto revision = [&] { return sampler.revision().value(); };
  const std::uint64_t r0 = revision();
  const drag::GasSample before = sampler.sample_at(x);
  CHECK(revision() == r0);  // sampling changes nothing
  std::vector<double> phi(gas.grid().cell_count(), 0.9);
  gas.set_gas_fraction(phi, phi);
  const std::uint64_t r1 = revision();
  CHECK(r1 != r0);
  CHECK(sampler.sample_at(x).gas_fraction == Approx(0.9).epsilon(1e-14));  // the new φ_f, seen live
  CHECK(before.gas_fraction == 1.0);
  gas.step(1e-6);
  const std::uint64_t r2 = revision();
  CHECK(r2 != r1);
  sampler.refresh();
  CHECK(revision() != r2);
}

TEST_CASE("Deposition conserves what it deposits and is smooth on grids finer than the kernel",
          "[coupling][deposition]") {
  Domain domain({0, 0, 0}, {40 * kRp, 30 * kRp, 8 * kRp}, {false, true, true});
  CylinderWall fiber(Vec3(20 * kRp, 0, 0), Vec3(0, 0, 1), 10 * kRp);  // across the y seam
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {&fiber}, {.spacing = 0.5 * kRp});
  const auto& g = gas.grid();
  std::vector<std::uint8_t> active(g.cell_count());
  for (std::size_t c = 0; c < g.cell_count(); ++c) active[c] = gas.solid_cell(c) ? 0 : 1;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> q;
  while (x.size() < 300) {  // particles anywhere outside the fiber, including on the seams and the fiber surface
    const Vec3 p(40 * kRp * u(rng), 30 * kRp * u(rng), 8 * kRp * u(rng));
    if (fiber.proximity(p, domain).distance < kRp) continue;
    x.push_back(p);
    q.push_back(u(rng) - 0.3);
  }
  DepositionKernel kernel(2 * kRp);
  std::vector<double> field(g.cell_count(), 0.0);
  REQUIRE(kernel.deposit(g, -1, x, q, active, field) == 0);
  double deposited = 0.0, given = 0.0;
  for (double v : field) deposited += v * g.cell_volume();
  for (double v : q) given += v;
  CHECK(deposited == Approx(given).epsilon(1e-12));  // normalised kernel: round-off only
  for (std::size_t c = 0; c < g.cell_count(); ++c)
    if (!active[c]) CHECK(field[c] == 0.0);
  // One particle on grids of h = w/2 and w/8: the peak is the kernel at the nearest node, k(Δx)
  // k(Δy) k(Δz) / w³, because the discrete normalisation Σ_i k(s_i) h = w holds to better than 1%
  // even at h = w/2 (a smooth periodic-like kernel sampled uniformly): the field does not depend on
  // the grid beyond sampling it.
  for (double h : {1.0 * kRp, 0.25 * kRp}) {
    Domain box({0, 0, 0}, {16 * kRp, 16 * kRp, 16 * kRp}, {true, true, true});
    fluid::GasSolver fine(box, {}, fluid::FlowBoundaries{}, {}, {.spacing = h});
    std::vector<std::uint8_t> all(fine.grid().cell_count(), 1);
    std::vector<double> one(fine.grid().cell_count(), 0.0);
    const std::vector<Vec3> p{Vec3(8 * kRp + 0.1 * h, 8 * kRp, 8 * kRp)};
    const std::vector<double> v{1.0};
    kernel.deposit(fine.grid(), -1, p, v, all, one);
    const double peak = *std::max_element(one.begin(), one.end());
    const double w = kernel.half_width();
    auto k = [&](double s) { return 0.5 * (1 + std::cos(std::numbers::pi * s / w)); };
    const double expected = k(0.4 * h) * k(0.5 * h) * k(0.5 * h) / (w * w * w);  // nearest cell centre
    INFO("h / w = " << h / w);
    CHECK(peak == Approx(expected).epsilon(0.01));
  }
}

TEST_CASE("A fixed bed: the pressure drop balances the summed drag and the exchange conserves momentum",
          "[coupling][momentum]") {
  // A bed of fixed particles in a channel with periodic y, z: uniform inflow U0, outflow. The gas
  // feels −I_fp; in steady state the pressure force ΔP A on the gas balances Σ_faces I_fp V, which
  // equals the particles' summed drag to round-off. Two fixed-point passes (drag from the gas,
  // gas from the drag) make it a consistent coupled state.
  const double h = 1 * kRp;
  Domain domain({0, 0, 0}, {32 * kRp, 12 * kRp, 12 * kRp}, {false, true, true});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {},
                       {.spacing = h, .velocity_tolerance = 1e-12, .pressure_tolerance = 1e-12});
  Simulation sim(domain, {.time_step = 1e-8, .neighbor_skin = 0.5 * kRp});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 15; ++n)  // φ ≈ 4% in the bed: dilute, so the coupled fixed point converges
    sim.add_particle({.position = Vec3((10 + 12 * u(rng)) * kRp, 12 * kRp * u(rng), 12 * kRp * u(rng)),
                      .velocity = Vec3::Zero(), .radius = kRp, .density = 2500});
  auto sampler = std::make_shared<GridGasSampler>(gas);
  const GasProperties props = gas.properties();
  auto& drag_effect = sim.add_effect<drag::DragEffect>(props, sampler, drag::make_drag_closure("benyahia"));
  TwoWayCoupling coupling(gas, sim, sampler, drag_effect, {.kernel_half_width = 4 * kRp});
  coupling.update_gas_fraction();
  const ParticleStore& p = sim.particles();
  Vec3 drag_sum = Vec3::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    REQUIRE(gas.solve_steady(1e-7, 4000).converged);
    sampler->refresh();
    std::vector<drag::GasSample> s(p.size());
    sampler->sample(p.position(), s);
    drag_sum.setZero();
    auto& reaction = gas.interphase_momentum();
    reaction.fill(0.0);
    DepositionKernel kernel(4 * kRp);  // wide enough that a particle does not drag its own gas back
    std::vector<double> values(p.size());
    for (int d = 0; d < 3; ++d) {
      std::vector<std::uint8_t> active(gas.grid().face_count(d));
      for (std::size_t f = 0; f < active.size(); ++f) active[f] = gas.stencil(d).unknown(f) >= 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double f = drag::make_drag_closure("benyahia")->friction_factor(
            drag::particle_reynolds(props, s[i].gas_fraction, s[i].velocity.norm(), 2 * kRp), s[i].gas_fraction);
        values[i] = drag::translational_drag(props.viscosity, 2 * kRp, Vec3::Zero(), s[i].velocity, f)[d];
        drag_sum[d] += values[i];
      }
      kernel.deposit(gas.grid(), d, p.position(), values, active, reaction[d]);
    }
  }
  REQUIRE(gas.solve_steady(1e-8, 4000).converged);
  Vec3 on_grid = Vec3::Zero();
  for (int d = 0; d < 3; ++d)
    for (double v : gas.interphase_momentum()[d]) on_grid[d] += v * gas.grid().cell_volume();
  CHECK((on_grid - drag_sum).norm() <= 1e-12 * drag_sum.norm());  // exchange: round-off
  const double area = 12 * kRp * 12 * kRp;
  INFO("dP A = " << gas.pressure_drop(0) * area << " N, summed drag " << drag_sum[0] << " N");
  // Steady momentum balance of the gas along x; the viscous stress on inlet and outlet planes
  // vanishes to O(h²) for a flow uniform there (the bed ends 10 r_p from both).
  CHECK(gas.pressure_drop(0) * area == Approx(drag_sum[0]).epsilon(2e-3));
  CHECK(drag_sum[0] > 0);
}

TEST_CASE("Coupled steps: the drag reaction reaches the gas exactly and the rates follow the stability limits",
          "[coupling][step]") {
  Domain domain({0, 0, 0}, {32 * kRp, 12 * kRp, 12 * kRp}, {false, true, true});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = kRp});
  Simulation sim(domain, {.time_step = 2e-7, .neighbor_skin = 0.5 * kRp});
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 20; ++n)  // released at rest in the gas stream
    sim.add_particle({.position = Vec3((6 + 8 * u(rng)) * kRp, 12 * kRp * u(rng), 12 * kRp * u(rng)),
                      .velocity = Vec3::Zero(), .radius = kRp, .density = 2500});
  auto sampler = std::make_shared<GridGasSampler>(gas);
  const GasProperties props = gas.properties();
  auto& drag_effect = sim.add_effect<drag::DragEffect>(props, sampler, drag::make_drag_closure("stokes"));
  TwoWayCoupling coupling(gas, sim, sampler, drag_effect, {.kernel_half_width = 4 * kRp});
  coupling.update_gas_fraction();
  for (int step = 0; step < 5; ++step) {
    const CoupledStepReport r = coupling.advance();
    // Δt_f from the advective limit h / (2 |v|max), a whole number of particle steps.
    CHECK(r.fluid_time_step <= 0.5 * kRp / 0.1 * 1.0001);
    CHECK(r.particle_steps == std::lround(r.fluid_time_step / sim.time_step()));
    CHECK(r.momentum_to_gas < 1e-12);  // Σ I_fp V = Σ F over the sub-steps: exact to round-off
    CHECK(r.gas.pressure.converged);
  }
  // The particles accelerate towards the gas (τ_p = 2ρ r²/(9μ) = 31 μs; 5 steps of 5 μs).
  for (const Vec3& v : sim.particles().velocity()) {
    CHECK(v[0] > 0.02);
    CHECK(v[0] < 0.12);
  }
}

TEST_CASE("Particles entering a uniform flow change the pressure drop by their drag only, and inject no gas volume",
          "[coupling][inlet][continuity]") {
  // The paper's inlet (Sec. II A): particles seeded on the inlet face with the gas velocity U0, in a
  // channel without obstacles (periodic y, z), so the clean pressure drop is zero. Independent
  // references: (1) the gas's momentum balance, ΔP A = Σ F_drag,x (as in the fixed bed above),
  // and (2) the gas's volume balance: a particle brings its own volume across the inlet plane, so
  // the gas that leaves through the outlet is the gas that came in, Q_out = Q_in. A particle's
  // volume appearing at the inlet within one fluid step must not act as a source ∂φ_f/∂t that the
  // incompressible gas expels through the outlet in that step: that would be a flow pulse
  // V_p/Δt_f and a pressure pulse ρ_f X V_p/(A Δt_f²) ≈ 7 Pa here (the k/k0 = 1.09 read by the
  // first clogging driver with only 14 particles in the pore).
  const double U0 = 0.1;
  Domain domain({0, 0, 0}, {48 * kRp, 12 * kRp, 12 * kRp}, {false, true, true});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(U0), {}, {.spacing = 2 * kRp});
  const double dt_p = 5e-8, dt_f = 10 * dt_p;  // Δt_f as in the clogging scene (≈ 4.6e-7 s)
  Simulation sim(domain, {.time_step = dt_p, .neighbor_skin = 0.5 * kRp});
  auto sampler = std::make_shared<GridGasSampler>(gas);
  const GasProperties props = gas.properties();
  auto& drag_effect = sim.add_effect<drag::DragEffect>(props, sampler, drag::make_drag_closure("benyahia"));
  sim.set_inlet({.plane = kRp, .volume_fraction = 0.02, .velocity = Vec3(U0, 0, 0), .radius_min = kRp,
                 .radius_max = kRp, .density = 2500, .seed = 3});
  TwoWayCoupling coupling(gas, sim, sampler, drag_effect, {.kernel_half_width = 3 * kRp});
  coupling.update_gas_fraction();
  const double area = 12 * kRp * 12 * kRp, q0 = U0 * area;
  const double single_drag = 6 * std::numbers::pi * props.viscosity * kRp * U0;  // one particle at rest, N
  double worst_dp = 0.0, worst_q = 0.0;
  const fluid::StaggeredGrid& g = gas.grid();
  for (int step = 0; step < 200; ++step) {
    // The gas that enters: U0 φ_f h² through each inlet face, φ_f of the first cell layer as the
    // step sees it (set by the previous deposit).
    double q_in = 0.0;
    for (std::size_t c = 0; c < g.cell_count(); ++c)
      if (g.cell_coords(c)[0] == 0) q_in += U0 * gas.gas_fraction()[c] * g.spacing() * g.spacing();
    coupling.advance(dt_f);
    double drag_x = 0.0;
    for (const Vec3& f : drag_effect.last_drag_forces()) drag_x += f[0];
    worst_dp = std::max(worst_dp, std::abs(gas.pressure_drop(0) * area - drag_x));
    worst_q = std::max(worst_q, std::abs(gas.flow_rate(0, gas.grid().cells(0)) - q_in));
  }
  INFO("injected " << sim.inlet()->injected_count() << ", worst |dP A - sum F| = " << worst_dp
                   << " N (one particle's Stokes drag at rest: " << single_drag << " N), worst |Q_out - Q_in| / (U0 A) = "
                   << worst_q / q0);
  REQUIRE(sim.inlet()->injected_count() >= 3);
  // Tolerance: 1.5 × the inertia of the inlet's gas flux change. The gas enters at U0 φ_f of the
  // first cell layer, so a particle appearing there lowers the inflow by U0 V_p / h, and the gas
  // column of length X decelerates within one step: ρ_f X U0 V_p / (h Δt_f) = 2.6e-11 N here (the
  // volume-source pulse times the Courant number U0 Δt_f / h = 0.025). An unbalanced volume source
  // gives ρ_f X V_p / Δt_f² = 1.0e-9 N, 40 times more; one particle's Stokes drag is 3.4e-11 N.
  const double v_p = 4.0 / 3.0 * std::numbers::pi * kRp * kRp * kRp;
  const double inlet_inertia = props.density * 48 * kRp * U0 * v_p / (g.spacing() * dt_f);
  CHECK(worst_dp <= 1.5 * inlet_inertia);
  // Tolerance: 1e-3 Q_in — particles moving with the gas displace gas inside the channel only
  // (∇·(φ_f v) balances ∂φ_f/∂t of their motion to the discretisation error); one particle's volume
  // appearing within one step would be V_p/Δt_f = 0.58 Q_in.
  CHECK(worst_q <= 1e-3 * q0);
}

TEST_CASE("Coupled steps longer than the gas's drag relaxation time stay stable and reach the fixed-bed balance",
          "[coupling][implicit]") {
  // Near a resting particle the gas in the kernel (mass ~ρ_f w³) is reversed by the drag reaction
  // within ρ_f w³ / (3π μ_f d_p) ≈ 1e-7 s; with I_fp explicit, Δt_f above a few of those diverges.
  // GasSolver::interphase_coefficient makes the drag's response to the gas velocity implicit.
  // Reference: the fixed bed's steady momentum balance ΔP A = Σ F_drag,x (first test above).
  const double U0 = 0.1;
  auto run = [&](bool implicit_drag) {
    Domain domain({0, 0, 0}, {32 * kRp, 12 * kRp, 12 * kRp}, {false, true, true});
    fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(U0), {}, {.spacing = 2 * kRp});
    const double dt_f = 2.5e-6;  // Courant number U0 Δt_f / h = 0.125, 25 relaxation times
    Simulation sim(domain, {.time_step = dt_f / 10, .neighbor_skin = 0.5 * kRp});
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int n = 0; n < 5; ++n)  // so heavy that they stay at rest: a fixed bed
      sim.add_particle({.position = Vec3((12 + 8 * u(rng)) * kRp, 12 * kRp * u(rng), 12 * kRp * u(rng)),
                        .velocity = Vec3::Zero(), .radius = kRp, .density = 1e15});
    auto sampler = std::make_shared<GridGasSampler>(gas);
    const GasProperties props = gas.properties();
    auto& drag_effect = sim.add_effect<drag::DragEffect>(props, sampler, drag::make_drag_closure("stokes"));
    TwoWayCoupling coupling(gas, sim, sampler, drag_effect,
                            {.kernel_half_width = 3 * kRp, .implicit_drag = implicit_drag});
    coupling.update_gas_fraction();
    double dp = 0.0, drag_x = 0.0;
    for (int step = 0; step < 200 && std::isfinite(dp) && std::abs(dp) < 1e3; ++step) {
      coupling.advance(dt_f);
      dp = gas.pressure_drop(0);
      drag_x = 0.0;
      for (const Vec3& f : drag_effect.last_drag_forces()) drag_x += f[0];
    }
    return std::pair{dp * 12 * kRp * 12 * kRp, drag_x};
  };
  const auto [force_implicit, drag_implicit] = run(true);
  INFO("implicit: dP A = " << force_implicit << " N, summed drag " << drag_implicit << " N");
  CHECK(drag_implicit > 0);
  // Tolerance 2e-3 as the fixed bed (O(h²) viscous stress at the end planes; the bed ends 12 r_p
  // from both); the implicit part vanishes in steady state (it multiplies v^{n+1} − v^n).
  CHECK(force_implicit == Approx(drag_implicit).epsilon(2e-3));
  const auto [force_explicit, drag_explicit] = run(false);
  INFO("explicit: dP A = " << force_explicit << " N, summed drag " << drag_explicit << " N");
  CHECK_FALSE(force_explicit == Approx(drag_explicit).epsilon(2e-3));  // the explicit exchange diverges here
}

TEST_CASE("The coupled runner ends on t_end in equal fluid steps of whole particle steps, and stops when asked",
          "[coupling][runner]") {
  // Δt_f = 3.3 μs asked, t_end = 20 μs, Δt_p = 0.2 μs: ⌈20/3.3⌉ = 7 equal steps of 100/7 ≈ 14.3
  // particle steps, rounded to whole ones (14 or 15 × 0.2 μs), the last one ending on t_end.
  Domain domain({0, 0, 0}, {32 * kRp, 12 * kRp, 12 * kRp}, {false, true, true});
  fluid::GasSolver gas(domain, {}, fluid::FlowBoundaries::inlet_outlet_x(0.1), {}, {.spacing = kRp});
  Simulation sim(domain, {.time_step = 2e-7, .neighbor_skin = 0.5 * kRp});
  sim.add_particle({.position = Vec3(8 * kRp, 6 * kRp, 6 * kRp), .radius = kRp, .density = 2500});
  auto sampler = std::make_shared<GridGasSampler>(gas);
  const GasProperties props = gas.properties();
  auto& drag_effect = sim.add_effect<drag::DragEffect>(props, sampler, drag::make_drag_closure("stokes"));
  CoupledSimulation runner(gas, sim, sampler, drag_effect, {.kernel_half_width = 4 * kRp}, {.fluid_step = 3.3e-6});
  runner.coupling().update_gas_fraction();
  std::vector<double> steps;
  const bool reached = runner.run_until(20e-6, [&](const CoupledStepReport& r) {
    steps.push_back(r.fluid_time_step);
    CHECK(r.particle_steps == std::lround(r.fluid_time_step / sim.time_step()));
    return true;
  });
  CHECK(reached);
  CHECK(sim.time() == Approx(20e-6).epsilon(1e-12));
  CHECK(steps.size() == 7);
  for (double dt : steps) {
    CHECK(dt >= 14 * 2e-7 * (1 - 1e-9));
    CHECK(dt <= 15 * 2e-7 * (1 + 1e-9));
    CHECK(dt <= 3.3e-6);
  }
  // An observer that says stop ends the run after that step.
  int calls = 0;
  CHECK_FALSE(runner.run_until(40e-6, [&](const CoupledStepReport&) { return ++calls < 2; }));
  CHECK(calls == 2);
  CHECK(sim.time() < 40e-6);
  // The timing table holds the particle stages and the gas's.
  bool gas_row = false;
  const TimerTable table = runner.timers();
  for (const auto& e : table.entries()) gas_row = gas_row || e.name.starts_with("gas step");
  CHECK(gas_row);
  CHECK_THROWS_WITH(CoupledSimulation(gas, sim, sampler, drag_effect, {.kernel_half_width = 4 * kRp},
                                      {.fluid_step = -1.0}),
                    Catch::Contains("fluid_step"));
}
