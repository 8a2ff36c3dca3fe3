// =================================================================================================
// Example 08 — the paper's clogging scene: adhesive, charged particles in a two-way coupled gas
// =================================================================================================
//
// What this example shows
// -----------------------
// The full model of Chen, Liu & Li (2016) composed from the library's modules:
//   1. the pore (Sec. II A): 300 × 30 × 40 r_p, periodic in y and z, a fiber r_f = 10 r_p on the
//      y = 0 seam (it and its image are the fiber pair), uniform inlet U0, outflow;
//   2. the gas (Eqs. 1–3, clog::fluid + clog::coupling): the clean pore solved to steady state,
//      then advanced with the particles' volume (φ_f) and drag reaction (I_fp) deposited on it;
//   3. the particles (Eq. 4): JKR contact with damping, sliding, twisting and rolling resistance
//      (Eqs. 6–8, clog::contact), drag and drag torque from the interpolated gas (Eq. 5,
//      Benyahia closure, clog::drag), Coulomb repulsion in the periodic-yz geometry (Eqs. 9–10,
//      clog::electrostatics, refreshed every few steps);
//   4. the measurements (clog::analysis): k(t)/k0 from ΔP (Fig. 2c), N* and N_dep, a clogging
//      criterion, with the deposit identified as the slow particles connected to the fiber
//      through contacts;
//   5. ParaView output of particles (.vtp) and gas (.vti) as .pvd series, a CSV time series and
//      the timing table of every registered effect.
//
// Builds on: 01 (scene composition), 02 (contact), 03 (field methods), 04 (drag), 07 (gas).
//
// Run: build/bin/clog_clogging [--t-end 10] [--kappa-q 0.079] [--surface-energy 0.01]
//        [--volume-fraction 0.005] [--grid-spacing 2] [--frames 20] [--seed 1]
//        [--output out/08_clogging] [--quiet]
// The paper's runs reach t̃ = 120–300, i.e. 10⁶–10⁷ contact-resolving steps: hours on one core.
// =================================================================================================

#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <clog/analysis.hpp>
#include <clog/contact.hpp>
#include <clog/core.hpp>
#include <clog/coupling.hpp>
#include <clog/drag.hpp>
#include <clog/electrostatics.hpp>
#include <clog/fluid.hpp>
#include <clog/io.hpp>

using namespace clog;

// Step 0: the parameters (SI), Table I of the paper.
struct Parameters {
  double rp = 1.0e-6, rho_p = 2500.0;         // particle radius (m), density (kg/m³)
  double youngs_modulus = 2e8, poisson = 0.33, restitution = 0.7, friction = 0.3;
  double surface_energy = 10e-3;              // γ, J/m²
  double kappa_q = 0.079;                     // charge parameter, Eq. (13) (0: uncharged)
  double mu = 1.79e-5, rho_f = 1.25, eps = 8.85e-12, U0 = 0.1;
  double volume_fraction = 0.005;             // φ at the inlet
  double grid_spacing_in_rp = 2.0;            // gas grid
  double kernel_in_rp = 3.0;                  // deposition kernel half-width
  int coulomb_refresh = 20;                   // Coulomb field every k particle steps
  double t_end_tilde = 10.0;                  // in r_f / U0
  int frames = 20;
  std::uint64_t seed = 1;
  std::string output = "out/08_clogging";
  bool quiet = false;
  double rf() const { return 10 * rp; }
  double time_unit() const { return rf() / U0; }
};

Parameters parse(int argc, char** argv) {
  Parameters p;
  for (int a = 1; a < argc; ++a) {
    const std::string_view key = argv[a];
    auto value = [&]() -> std::string_view {
      if (a + 1 >= argc) throw Error(fmt::format("option {} needs a value", key));
      return argv[++a];
    };
    auto number = [&](std::string_view s) {
      double d = 0;
      const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
      if (ec != std::errc() || end != s.data() + s.size())
        throw Error(fmt::format("option {}: '{}' is not a number", key, s));
      return d;
    };
    if (key == "--t-end") p.t_end_tilde = number(value());
    else if (key == "--kappa-q") p.kappa_q = number(value());
    else if (key == "--surface-energy") p.surface_energy = number(value());
    else if (key == "--volume-fraction") p.volume_fraction = number(value());
    else if (key == "--grid-spacing") p.grid_spacing_in_rp = number(value());
    else if (key == "--frames") p.frames = int(number(value()));
    else if (key == "--seed") p.seed = std::uint64_t(number(value()));
    else if (key == "--output") p.output = value();
    else if (key == "--quiet") p.quiet = true;
    else throw Error(fmt::format("unknown option '{}' (see the header of clogging.cpp)", key));
  }
  require_positive("--t-end", "t_end_tilde", p.t_end_tilde);
  require_non_negative("--kappa-q", "kappa_q", p.kappa_q);
  require_in_range("--frames", "frames", p.frames, 1, 100000);
  return p;
}

// Step 4 helper: the deposit is what is held on the fiber — particles slower than 1% of U0 that
// touch the fiber, or touch (within the JKR range) a particle that is itself deposited. Flags are
// recomputed each time, so a particle swept off again stops counting.
std::size_t mark_deposit(Simulation& sim, double speed_limit) {
  auto& p = sim.particles();
  auto flags = p.flags();
  const auto x = p.position();
  const auto v = p.velocity();
  const auto r = p.radius();
  // Union–find over touching pairs of slow particles (each pair once, from the neighbour list).
  std::vector<std::uint32_t> parent(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) parent[i] = static_cast<std::uint32_t>(i);
  auto root = [&](std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const NeighborList& list = *sim.neighbors();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (v[i].norm() > speed_limit) continue;
    for (std::uint32_t j : list.neighbors_of(i)) {
      if (v[j].norm() > speed_limit) continue;
      const double touch = 1.01 * (r[i] + r[j]);
      if (sim.domain().displacement(x[i], x[j]).squaredNorm() <= touch * touch)
        parent[root(static_cast<std::uint32_t>(i))] = root(j);
    }
  }
  std::vector<std::uint8_t> held(p.size(), 0);  // per root: does the cluster touch a fiber?
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (v[i].norm() > speed_limit) continue;
    for (const auto& wall : sim.walls())
      if (wall->proximity(x[i], sim.domain()).distance <= 1.01 * r[i]) held[root(static_cast<std::uint32_t>(i))] = 1;
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool d = v[i].norm() <= speed_limit && held[root(static_cast<std::uint32_t>(i))];
    flags[i] = static_cast<std::uint8_t>(d ? (flags[i] | flag_deposited) : (flags[i] & ~flag_deposited));
    n += d;
  }
  return n;
}

int main(int argc, char** argv) try {
  const Parameters par = parse(argc, argv);
  const double rp = par.rp;

  // Step 1: the pore and its fiber.
  const Domain domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true});
  const Vec3 axis(100 * rp, 0.0, 0.0);
  const CylinderWall gas_fiber(axis, Vec3(0, 0, 1), par.rf());

  // Step 2: the gas, steady in the clean pore; k0 = μ U0 X / ΔP0.
  fluid::GasSolver gas(domain, {par.rho_f, par.mu}, fluid::FlowBoundaries::inlet_outlet_x(par.U0), {&gas_fiber},
                       {.spacing = par.grid_spacing_in_rp * rp});
  const fluid::SteadyReport steady = gas.solve_steady(1e-6, 5000);
  const double dp0 = gas.pressure_drop(0);
  fmt::print("Example 08: the clogging scene, r_p = {:.3g} m, kappa_q = {}, gamma = {} J/m2, phi = {}\n", rp,
             par.kappa_q, par.surface_energy, par.volume_fraction);
  fmt::print("  gas: {}x{}x{} cells, clean pore steady after {} steps, dP0 = {:.4g} Pa, P0* = {:.4g}\n",
             gas.grid().cells(0), gas.grid().cells(1), gas.grid().cells(2), steady.steps, dp0,
             dp0 * par.rf() / (par.mu * par.U0));

  // Step 3: the particle effects.
  const double q = par.kappa_q > 0 ? analysis::charge_for_charge_parameter(par.kappa_q, par.mu, par.eps, rp, par.U0) : 0.0;
  contact::Material material{.youngs_modulus = par.youngs_modulus, .poisson_ratio = par.poisson,
                             .restitution = par.restitution, .friction = par.friction,
                             .surface_energy = par.surface_energy};
  auto sampler = std::make_shared<coupling::GridGasSampler>(gas);
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<contact::ContactEffect>(
      contact::ContactParams{.particles = material, .walls = material, .laws = {}, .max_impact_speed = 4 * par.U0}));
  effects.push_back(std::make_unique<drag::DragEffect>(drag::GasProperties{par.mu, par.rho_f}, sampler,
                                                       drag::make_drag_closure("benyahia")));
  if (q != 0.0) {
    electrostatics::FieldMethodParams field{.method = "auto", .periodicity = electrostatics::Periodicity::yz,
                                            .box_lo = domain.lo(), .box_hi = domain.hi(), .accuracy = 1e-4,
                                            .permittivity = par.eps, .expected_charges = 2000};
    effects.push_back(std::make_unique<electrostatics::CoulombEffect>(field, par.coulomb_refresh));
  }
  ParticleStore probe;
  probe.add({.radius = rp, .density = par.rho_p});
  double stable = std::numeric_limits<double>::infinity();
  for (const auto& e : effects) stable = std::min(stable, e->stable_time_step(probe).value_or(stable));
  Simulation sim(domain, {.time_step = 0.9 * stable, .neighbor_skin = 0.5 * rp});
  sim.add_wall(std::make_unique<CylinderWall>(axis, Vec3(0, 0, 1), par.rf()));
  const drag::DragEffect* drag_effect = nullptr;
  for (auto& e : effects) {
    Effect& added = sim.add_effect(std::move(e));
    if (auto* d = dynamic_cast<const drag::DragEffect*>(&added)) drag_effect = d;
  }
  sim.set_inlet({.plane = rp, .volume_fraction = par.volume_fraction, .velocity = Vec3(par.U0, 0, 0),
                 .radius_min = rp, .radius_max = rp, .density = par.rho_p, .charge = q, .seed = par.seed},
                50);
  coupling::TwoWayCoupling coupling(gas, sim, sampler, *drag_effect, {.kernel_half_width = par.kernel_in_rp * rp});

  // Step 4: measurements and output.
  analysis::ClogMonitor monitor({}, par.mu, par.U0, domain.length()[0]);
  monitor.set_clean_permeability(par.mu * par.U0 * domain.length()[0] / dp0);
  io::ParticleSeriesWriter particle_frames(par.output, "particles");
  io::GasSeriesWriter gas_frames(par.output, "gas");
  io::CsvSeries series(par.output + "/series.csv",
                       {"time_s", "time_tilde", "k_over_k0", "pressure_drop_pa", "deposited", "passed", "injected", "in_domain"},
                       fmt::format("libclog example 08 (clogging scene); kappa_q = {}, gamma = {}, phi = {}, seed = {}",
                                   par.kappa_q, par.surface_energy, par.volume_fraction, par.seed));
  const double t_end = par.t_end_tilde * par.time_unit();
  fmt::print("  particle step {:.3g} s (contact-resolving), charge {:.3g} C, t_end = {} r_f/U0 = {:.3g} s\n",
             sim.time_step(), q, par.t_end_tilde, t_end);

  // Step 5: the coupled loop; the fluid step follows the gas's advective limit.
  ProgressReporter progress(t_end, par.quiet ? ProgressReporter::Mode::off : ProgressReporter::Mode::automatic);
  const double frame_interval = t_end / par.frames;
  double next_frame = 0.0;
  std::size_t deposited = 0;
  while (sim.time() < t_end) {
    if (sim.time() >= next_frame) {
      particle_frames.write(sim.particles(), sim.time());
      gas_frames.write(gas, sim.time());
      next_frame += frame_interval;
    }
    coupling.advance();
    deposited = mark_deposit(sim, 0.01 * par.U0);
    const double dp = gas.pressure_drop(0);
    if (dp > 0) monitor.record(sim.time(), dp, sim.outlet().count(axis_x, 1), deposited);
    series.add_row({sim.time(), sim.time() / par.time_unit(), monitor.permeability_ratio(), dp, double(deposited),
                    double(sim.outlet().count(axis_x, 1)), double(sim.inlet()->injected_count()),
                    double(sim.particles().size())});
    progress.update(sim.time(), sim.step_count());
  }
  progress.finish(sim.time(), sim.step_count());
  particle_frames.write(sim.particles(), sim.time());
  gas_frames.write(gas, sim.time());
  series.flush();
  fmt::print("  injected {}, deposited {}, passed the outlet {}, k/k0 = {:.3f}{}\n", sim.inlet()->injected_count(),
             deposited, sim.outlet().count(axis_x, 1), monitor.permeability_ratio(),
             monitor.clogged() ? fmt::format(", clogged at t~ = {:.1f} (N* = {})", *monitor.clog_time() / par.time_unit(),
                                             monitor.penetrated_before_clogging())
                               : "");
  fmt::print("  wrote {}, {}, {}\n", particle_frames.collection_path().string(), gas_frames.collection_path().string(),
             series.path().string());
  fmt::print("\nTiming:\n{}", sim.timers().format());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
