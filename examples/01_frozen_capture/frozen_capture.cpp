// =================================================================================================
// Example 01 — frozen capture of particles on a fiber in the paper's pore
// =================================================================================================
//
// What this example shows
// -----------------------
// How a scene is composed with clog::core and written out with clog::io:
//   1. a Domain with the paper's dimensions, periodic in y and z (Chen, Liu & Li 2016, Sec. II A);
//   2. the fiber as a CylinderWall (its periodic image in y is the second fiber of the pore);
//   3. an InletInjector seeding particles at a constant volume fraction;
//   4. the gas: the clean pore's flow solved by clog::fluid (uniform inlet U0, no slip on the
//      fiber, outflow; Eqs. 1–2 on a staggered grid) and read at the particles through
//      clog::coupling::GridGasSampler by the drag effect of clog::drag (Eq. 5, Benyahia closure);
//   5. an Effect written here, in the example, to show how new physics plugs in:
//        - SoftRepulsion: a linear spring between overlapping bodies (a stand-in for the JKR
//          contact law of clog::contact);
//   6. the "frozen" capture rule of early filtration models: a particle that touches the fiber or
//      a deposited particle sticks where it is. The paper replaces exactly this rule by adhesive
//      contact mechanics (its Sec. I); here it gives dendrites on the fiber at very little cost;
//   7. ParaView output (.pvd + .vtp particles, .vti gas), a CSV time series, a checkpoint, progress
//      and the timing table.
//
// Builds on: nothing (first example). Expected output: README.md beside this file.
//
// Run: build/bin/clog_frozen_capture [--t-end 120] [--volume-fraction 0.005] [--frames 60]
//        [--seed 1] [--grid-spacing 1] [--output out/01_frozen_capture] [--restart FILE] [--quiet]
//      (--help lists every option with its range; every option is checked before any work)
// =================================================================================================

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <clog/core.hpp>      // Domain, walls, particles, effects, Simulation
#include <clog/coupling.hpp>  // GridGasSampler: the gas grid seen from the particles
#include <clog/drag.hpp>      // DragEffect, closures (Eq. 5)
#include <clog/fluid.hpp>     // GasSolver (Eqs. 1–2)
#include <clog/io.hpp>        // ParticleSeriesWriter, gas .vti, CsvSeries, checkpoints

using namespace clog;

// -------------------------------------------------------------------------------------------------
// Step 0: the parameters (SI). Table I of the paper, smallest particles.
// -------------------------------------------------------------------------------------------------
struct Parameters {
  double particle_radius = 1.0e-6;      // r_p, m
  double particle_density = 2500.0;     // ρ_p, kg/m³
  double gas_viscosity = 1.79e-5;       // μ_f, Pa·s
  double gas_density = 1.25;            // ρ_f, kg/m³
  double grid_spacing_in_rp = 1.0;      // gas grid spacing h / r_p
  double inlet_velocity = 0.1;          // U0, m/s
  double fiber_radius_in_rp = 10.0;     // r_f / r_p
  double fiber_x_in_rp = 50.0;          // fiber axis along x / r_p (docs/reproduction.md, "fiber position")
  double volume_fraction = 0.005;       // φ at the inlet (paper: "lower than 1%")
  double t_end_tilde = 120.0;           // end time in units of r_f / U0 (Fig. 2 shows t̃ = 120)
  int frames = 60;                      // ParaView frames over the run
  std::uint64_t seed = 1;
  std::string output = "out/01_frozen_capture";
  std::string restart;                  // checkpoint to continue from
  bool quiet = false;

  double fiber_radius() const { return fiber_radius_in_rp * particle_radius; }
  double time_unit() const { return fiber_radius() / inlet_velocity; }  // r_f / U0, s
};

// -------------------------------------------------------------------------------------------------
// Step 1: an effect that uses the neighbour list and the walls — a linear spring on overlaps.
// -------------------------------------------------------------------------------------------------
// F = k δ n for an overlap δ > 0 along the unit normal n; k is chosen from a tolerated overlap
// under the drag force. It acts on free particles only (deposited ones are frozen).
class SoftRepulsion final : public Effect {
 public:
  explicit SoftRepulsion(double stiffness) : k_(stiffness) {}
  std::string name() const override { return "soft repulsion"; }
  bool needs_neighbors() const override { return true; }

  // A spring of stiffness k on mass m needs Δt well below the contact time π √(m*/k); 1/20 of it.
  std::optional<double> stable_time_step(const ParticleStore& p) const override {
    double m_min = std::numeric_limits<double>::infinity();
    for (double m : p.mass()) m_min = std::min(m_min, m);
    return std::isfinite(m_min) ? std::optional(units::pi * std::sqrt(0.5 * m_min / k_) / 20.0)
                                : std::nullopt;
  }

  void add_forces(const StepContext& c, const ParticleStore& p, ForceSink sink) override {
    const auto x = p.position();
    const auto r = p.radius();
    const auto flags = p.flags();
    const auto offsets = c.neighbors->offsets();
    const auto neighbors = c.neighbors->neighbors();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool i_free = !(flags[i] & flag_deposited);
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = neighbors[k];
        const Vec3 d = c.domain.displacement(x[i], x[j]);
        const double dist = d.norm();
        const double overlap = r[i] + r[j] - dist;
        if (overlap <= 0.0) continue;
        const Vec3 f = (k_ * overlap / dist) * d;
        if (i_free) sink.force[i] += f;
        if (!(flags[j] & flag_deposited)) sink.force[j] -= f;
      }
      if (!i_free) continue;
      for (const auto& wall : c.walls) {
        const WallProximity w = wall->proximity(x[i], c.domain);
        if (w.distance < r[i]) sink.force[i] += k_ * (r[i] - w.distance) * w.normal;
      }
    }
  }

 private:
  double k_;
};

// -------------------------------------------------------------------------------------------------
// Step 2: the capture rule, applied by the driver after each step.
// -------------------------------------------------------------------------------------------------
// A free particle touching the fiber or a deposited particle becomes deposited (and, receiving no
// force from the effects above, stays put). Returns the number of particles captured now.
std::size_t capture_touching(Simulation& sim) {
  auto& p = sim.particles();
  const auto x = p.position();
  const auto r = p.radius();
  auto flags = p.flags();
  auto v = p.velocity();
  std::size_t captured = 0;
  auto capture = [&](std::size_t i) {
    flags[i] |= flag_deposited | flag_in_contact;
    v[i] = Vec3::Zero();
    ++captured;
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(flags[i] & flag_deposited))
      for (const auto& wall : sim.walls())
        if (wall->proximity(x[i], sim.domain()).distance <= r[i]) capture(i);
  // Chains grow through the neighbour list: pairs (i, j) where one is deposited and both touch.
  const NeighborList& list = *sim.neighbors();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j : list.neighbors_of(i)) {
      const bool di = flags[i] & flag_deposited, dj = flags[j] & flag_deposited;
      if (di == dj) continue;
      const double touch = r[i] + r[j];
      if (sim.domain().displacement(x[i], x[j]).squaredNorm() > touch * touch) continue;
      capture(di ? j : i);
    }
  return captured;
}

// -------------------------------------------------------------------------------------------------
// Command line.
// -------------------------------------------------------------------------------------------------
Parameters parse(int argc, char** argv, bool& help) {
  Parameters p;
  io::CommandLine cli("clog_frozen_capture", "Frozen capture of particles on a fiber in the paper's pore: a particle "
                                             "touching the fiber or a deposit sticks where it is.");
  cli.add("--t-end", p.t_end_tilde, "end time, in r_f / U0").range(0.0, 1e4).above(0.0);
  cli.add("--volume-fraction", p.volume_fraction, "particle volume fraction at the inlet").range(0.0, 0.3).above(0.0);
  cli.add("--frames", p.frames, "ParaView frames over the run").range(1, 100000);
  cli.add("--seed", p.seed, "seed of the inlet's random positions");
  cli.add("--grid-spacing", p.grid_spacing_in_rp, "gas grid spacing, in r_p (dividing 300, 30 and 40)").range(0.5, 5.0);
  cli.add("--output", p.output, "output folder").metavar("DIR");
  cli.add("--restart", p.restart, "checkpoint to continue from").metavar("FILE");
  cli.flag("--quiet", p.quiet, "no progress line");
  help = !cli.parse(argc, argv);
  return p;
}

int main(int argc, char** argv) try {
  bool help = false;
  const Parameters par = parse(argc, argv, help);
  if (help) return 0;
  const double rp = par.particle_radius;

  // Step 3: the domain — X = 300 r_p, Y = 30 r_p, Z = 40 r_p; open along the flow (x), periodic in
  // y and z; the pore gap between the fiber and its image is Y − 2 r_f = 10 r_p.
  const Domain domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true});

  // Step 4: the gas. The clean pore's flow is uniform along the fiber axis z, so it is solved on a
  // slab two cells thick, periodic in z, and the sampler wraps every particle's z into it: the same
  // field as on the full 40 r_p at a twentieth of the cost. The steady state is reached by pseudo
  // time steps (GasSolver::solve_steady); ΔP0 gives the clean-pore permeability k0 = μ U0 X / ΔP0.
  // The fiber axis lies on the y = 0 seam, so the pore between it and its image is centred at Y/2.
  const Vec3 fiber_axis_point(par.fiber_x_in_rp * rp, 0.0, 0.0);
  const double h = par.grid_spacing_in_rp * rp;
  const Domain gas_domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 2 * h), {false, true, true});
  // One fiber for the gas (no-slip obstacle) and the particles (Step 5's Simulation shares it).
  const auto fiber = std::make_shared<const CylinderWall>(fiber_axis_point, Vec3(0, 0, 1), par.fiber_radius());
  fluid::GasSolver gas(gas_domain, {.viscosity = par.gas_viscosity, .density = par.gas_density},
                       fluid::FlowBoundaries::inlet_outlet_x(par.inlet_velocity), {fiber.get()}, {.spacing = h});
  const fluid::SteadyReport steady = gas.solve_steady(1e-7, 5000);
  const double dp0 = gas.pressure_drop(0);
  fmt::print("Gas: {}×{}×{} cells of {:.3g} m, steady after {} steps{}; clean-pore ΔP0 = {:.4g} Pa, "
             "P0* = ΔP0 r_f/(μ U0) = {:.4g}, k0 = μ U0 X/ΔP0 = {:.4g} m²\n",
             gas.grid().cells(0), gas.grid().cells(1), gas.grid().cells(2), h, steady.steps,
             steady.converged ? "" : " (NOT converged)", dp0,
             dp0 * par.fiber_radius() / (par.gas_viscosity * par.inlet_velocity),
             par.gas_viscosity * par.inlet_velocity * 300 * rp / dp0);
  io::write_gas_vti(par.output + "/gas.vti", gas, 0.0);
  auto sampler = std::make_shared<coupling::GridGasSampler>(gas);

  // Step 5: the effects: drag from the gas (frozen particles excluded, so they never move again)
  // and the soft repulsion, whose stiffness allows a 5% overlap under the full drag force.
  const double drag_scale = 6.0 * units::pi * par.gas_viscosity * rp * par.inlet_velocity;  // N
  SimulationParams numerics;
  numerics.neighbor_skin = rp;  // m: rebuilds every ~12 steps at U0
  Simulation sim(domain, numerics);
  sim.add_wall(fiber);
  sim.add_effect<drag::DragEffect>(GasProperties{.viscosity = par.gas_viscosity, .density = par.gas_density}, sampler,
                                   drag::make_drag_closure("benyahia"),
                                   drag::DragOptions{.rotational = false, .skip_deposited = true});
  sim.add_effect<SoftRepulsion>(drag_scale / (0.05 * rp));
  // The time step: 90% of the smallest stable step the effects report for a particle of the
  // injected kind (Simulation::choose_time_steps).
  const double dt = sim.choose_time_steps({.radius = rp, .density = par.particle_density});

  // Step 6: the inlet — particles enter at x = r_p with the gas velocity.
  InletParams inlet;
  inlet.plane = rp;
  inlet.volume_fraction = par.volume_fraction;
  inlet.velocity = Vec3(par.inlet_velocity, 0, 0);
  inlet.radius_min = inlet.radius_max = rp;
  inlet.density = par.particle_density;
  inlet.seed = par.seed;
  sim.set_inlet(inlet, 20);

  // Step 7: outputs — ParaView frames, a CSV row at each frame, a checkpoint at the end and on
  // SIGINT/SIGTERM (io::RunRecorder).
  const double t_end = par.t_end_tilde * par.time_unit();
  io::RunRecorder recorder({.folder = par.output, .program = "clog_frozen_capture",
                            .columns = {"time_s", "time_tilde", "particles", "deposited", "passed", "injected"},
                            .comment = fmt::format("libclog example 01 (frozen capture); phi = {}, seed = {}",
                                                   par.volume_fraction, par.seed),
                            .end_time = t_end, .frames = par.frames, .tolerance = 0.5 * dt, .quiet = par.quiet,
                            .time_name = "t~", .time_unit = par.time_unit()},
                           sim, nullptr);
  if (!par.restart.empty()) recorder.restart(par.restart);  // the series continues from its instant
  std::size_t deposited = 0;
  for (auto f : sim.particles().flags()) deposited += (f & flag_deposited) != 0;
  auto record = [&] {
    recorder.add_row({sim.time(), sim.time() / par.time_unit(), double(sim.particles().size()), double(deposited),
                      double(sim.outlet().count(axis_x, 1)), double(sim.inlet()->injected_count())});
  };

  fmt::print("Example 01: frozen capture, X×Y×Z = 300×30×40 r_p, r_p = {:.3g} m, r_f = {:.3g} m\n",
             rp, par.fiber_radius());
  fmt::print("  t_end = {} r_f/U0 = {:.4g} s in {} steps of {:.4g} s\n", par.t_end_tilde, t_end,
             std::llround((t_end - sim.time()) / dt), dt);

  // Step 8: the time loop; capture after every step.
  if (!recorder.restarted()) record();  // the row of t = 0 (a restart has its checkpoint's row)
  recorder.begin();
  while (sim.time() < t_end - 0.5 * dt) {
    sim.step();
    deposited += capture_touching(sim);
    if (recorder.frame_due()) record();
    if (!recorder.advance()) return recorder.stop();
  }
  record();
  recorder.finish();

  fmt::print("  injected {}, deposited {}, passed the outlet {}, in the domain {}\n",
             sim.inlet()->injected_count(), deposited, sim.outlet().count(axis_x, 1),
             sim.particles().size());
  fmt::print("  {}\n", recorder.summary());
  fmt::print("  neighbour list: {} builds\n", sim.neighbors()->build_count());
  fmt::print("\nTiming:\n{}", sim.timers().format());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
