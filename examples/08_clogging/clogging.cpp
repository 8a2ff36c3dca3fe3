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
//      particles entering at the inlet bring their own volume (no gas source), and the drag's
//      response to the gas velocity is implicit in the gas step, so the fluid step is set by
//      accuracy (--fluid-step, 0.05 r_f/U0) rather than by the particles' contact step;
//   3. the particles (Eq. 4): JKR contact with damping, sliding, twisting and rolling resistance
//      (Eqs. 6–8, clog::contact), drag and drag torque from the interpolated gas (Eq. 5,
//      Benyahia closure, clog::drag; the gas sampled anew once a particle moved
//      --drag-resample-distance), Coulomb repulsion (Eqs. 9–10, clog::electrostatics) over
//      the images --coulomb-images selects (default open: the domain's particles at their minimum
//      image, as the paper's open FMM), refreshed when some charge has moved --coulomb-refresh-distance,
//      the deposit's own field cached and updated charge by charge (--coulomb-cache-distance);
//   4. the measurements (clog::analysis): k(t)/k0 from ΔP (Fig. 2c), N* (particles through the
//      gap between the fiber and its image) and N_dep, the clogging instant (the last passage
//      before --clog-window without one), with the deposit identified as the slow particles
//      connected to the fiber through contacts;
//   5. ParaView output of particles (.vtp) and gas (.vti) as .pvd series, a CSV time series, a
//      restart file holding particles, gas and the measurements, progress and a clean stop on
//      SIGINT (io::RunRecorder), and the timing table of every stage;
//   6. the schedule: coupling::CoupledSimulation runs the fluid steps, each sub-stepped by the
//      particles at their own rates (clog/core/multi_rate.hpp), and this driver observes it.
//
// Builds on: 01 (scene composition), 02 (contact), 03 (field methods), 04 (drag), 07 (gas).
// Expected output and what is reduced relative to the paper: README.md beside this file.
//
// Run: build/bin/clog_clogging --help   (every option with its range and default), or
//      build/bin/clog_clogging [--t-end 120] [--kappa-q 0.079] [--surface-energy 0.012]
//        [--volume-fraction 0.005] [--grid-spacing 2] [--fiber-x 50] [--coulomb-refresh 200] [--coulomb-refresh-distance 0.05]
//        [--coulomb-method auto] [--coulomb-images open] [--coulomb-cache-distance 0.01] [--coulomb-no-cache]
//        [--drag-resample-distance 0.001]
//        [--max-substeps 10000] [--clog-window 10]
//        [--frames 24] [--seed 1] [--output out/08_clogging] [--restart FILE] [--quiet]
//        [--particle-radius 1] [--adhesion-parameter AD] [--snapshots N,N,...] [--kernel-width 3]
//        [--one-way] [--explain-permeability] [--checkpoint-every 10] [--overwrite]
//        [--stepping multi-rate] [--fluid-step 0.05] [--particle-step N] [--collision-step two-level]
//        [--oscillation-steps 20] [--rest-speed 1e-3] [--rest-force 0.05] [--rest-net-force 0.5]
// =================================================================================================

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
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

// -------------------------------------------------------------------------------------------------
// Step 0: the parameters (SI), Table I of the paper, smallest particles.
// -------------------------------------------------------------------------------------------------
struct Parameters {
  double rp = 1.0e-6, rho_p = 2500.0;         // particle radius (m), density (kg/m³)
  double youngs_modulus = 2e8, poisson = 0.33, restitution = 0.7, friction = 0.3;
  double surface_energy = 12e-3;              // γ, J/m²: Ad = 480 at r_p = 1 μm (Series 2; silica, Sec. II A)
  double adhesion = 0.0;                      // --adhesion-parameter: Ad of Eq. (14), sets γ (0: unset)
  double kappa_q = 0.079;                     // charge parameter, Eq. (13) (0: uncharged)
  double mu = 1.79e-5, rho_f = 1.25, eps = 8.85e-12, U0 = 0.1;
  double volume_fraction = 0.005;             // φ at the inlet (paper: "lower than 1%")
  double grid_spacing_in_rp = 2.0;            // gas grid h / r_p
  double kernel_in_rp = 3.0;                  // deposition kernel half-width / r_p
  bool two_way = true;                        // --one-way: the particles do not act on the gas
  bool explain = false;                       // --explain-permeability: the k/k0 budget at the end
  double checkpoint_minutes = 10.0;           // a checkpoint every so many minutes of wall time
  bool overwrite = false;                     // --overwrite: replace another run's output folder
  double fiber_x_in_rp = 50.0;                // fiber axis along x / r_p (the paper leaves it open; README)
  int coulomb_refresh = 200;                  // with --coulomb-refresh-distance 0: the field every k collision steps
  double coulomb_refresh_distance = 0.05;     // --coulomb-refresh-distance: when a charge moved this far (r_p; README)
  std::string coulomb_method = "auto";        // slab method in yz: auto (by expected charges), ewald, pme
  std::string coulomb_images = "open";        // which images the Coulomb sum includes: open, shell, all (README)
  bool coulomb_cache = true;                  // --coulomb-no-cache: sum the deposit's own field at every evaluation
  double coulomb_cache_distance = 0.01;       // the deposit's cached field updated where a charge moved this far (r_p)
  double drag_resample_distance = 1e-3;       // --drag-resample-distance: a drag sample kept until its particle moved this far (r_p)
  int max_substeps = 10000;                   // cap on particle steps per fluid step
  std::string stepping = "multi-rate";        // multi-rate (per-particle rates) or single-rate (the reference)
  int particle_step_in_collision = 0;         // --particle-step: Δt_p / Δt_c (0: from drag and travel, README)
  double fluid_step_tilde = 0.05;             // --fluid-step: Δt_f in r_f/U0 (0: the gas's Courant limit; README)
  double gas_tolerance = 1e-6;                // --gas-tolerance: relative residual of a gas step's linear solves
  std::string gas_coarse_space = "interpolating";  // --gas-coarse-space: coarse space of the gas's multigrid
  bool adaptive_collision_step = true;        // --collision-step two-level or adaptive (from the pairs' speeds), or fixed
  bool two_level_substeps = true;             // --collision-step two-level: impacts apart from the settled contacts
  double oscillation_steps = 20.0;            // --oscillation-steps: adaptive sub-steps per contact oscillation period
  double rest_speed_in_U0 = 1e-3;             // multi-rate: a calm particle is slower than this × U0
  double rest_force_in_stokes = 0.05;         // multi-rate: a resting one wakes when its load changes by this × 6π μ r_p U0
  double rest_net_force_in_stokes = 0.5;      // multi-rate: a calm particle's net force is below this × 6π μ r_p U0
  double clog_window_tilde = 10.0;            // clogged: nothing through the gap for this long (t~)
  std::vector<int> snapshots;                 // N_dep at which to save the deposit and the gas (Figs. 6, 9)
  int stop_at_deposit = 0;                    // --stop-at-deposit: end the run once N_dep reaches it (0: never)
  bool stop_when_clogged = false;             // --stop-when-clogged: end the run once it is clogged
  double t_end_tilde = 120.0;                 // in r_f / U0: the window of the paper's Fig. 2
  int frames = 24;
  std::uint64_t seed = 1;
  std::string output = "out/08_clogging";
  std::string restart;
  bool quiet = false;
  double rf() const { return 10 * rp; }
  bool caches_deposit() const { return coulomb_cache && coulomb_images != "all"; }  // the lattice sum has no cache
  double time_unit() const { return rf() / U0; }  // r_f / U0, s
};

// -------------------------------------------------------------------------------------------------
// Command line: every option is checked, and a bad one names the option, the value and the range.
// -------------------------------------------------------------------------------------------------
Parameters parse(int argc, char** argv, bool& help) {
  Parameters p;
  io::CommandLine cli("clog_clogging", "The paper's clogging scene: charged adhesive particles carried by the gas "
                                       "into the pore between two fibers (Chen, Liu & Li 2016, Figs. 2-9).");
  cli.add("--t-end", p.t_end_tilde, "end time, in r_f / U0 (Fig. 2: 120)").range(1e-3, 1e4);
  cli.add("--kappa-q", p.kappa_q, "charge parameter kappa_q of Eq. 13 (0: uncharged)").range(0.0, 1.0);
  cli.add("--surface-energy", p.surface_energy, "surface energy gamma, J/m2").range(1e-4, 0.1);
  cli.add("--adhesion-parameter", p.adhesion, "adhesion parameter Ad of Eq. 14, sets gamma (0: unset)");
  double radius_um = p.rp * 1e6;
  cli.add("--particle-radius", radius_um, "particle radius r_p, in um").range(0.5, 10.0);
  cli.add("--volume-fraction", p.volume_fraction, "particle volume fraction at the inlet").range(1e-5, 0.05);
  cli.add("--grid-spacing", p.grid_spacing_in_rp, "gas grid spacing h, in r_p (dividing 300, 30 and 40)").range(0.5, 5.0);
  cli.add("--fiber-x", p.fiber_x_in_rp, "fiber axis x, in r_p").range(30.0, 270.0);
  cli.add("--coulomb-refresh", p.coulomb_refresh, "Coulomb field every k particle steps").range(1, 1e6);
  cli.add("--coulomb-refresh-distance", p.coulomb_refresh_distance,
          "Coulomb field when some charge has moved this far, in r_p (0: every --coulomb-refresh steps)").range(0.0, 1.0);
  cli.add("--coulomb-method", p.coulomb_method, "slab method with --coulomb-images all").choices({"auto", "ewald", "pme"});
  cli.add("--coulomb-images", p.coulomb_images, "images in the Coulomb sum (README)").choices({"open", "shell", "all"});
  cli.flag("--coulomb-no-cache", p.coulomb_cache, "sum the deposit's own Coulomb field anew at each evaluation", false);
  cli.add("--coulomb-cache-distance", p.coulomb_cache_distance,
          "the deposit's cached Coulomb field is updated for a charge that moved this far, in r_p").range(0.0, 1.0);
  cli.add("--drag-resample-distance", p.drag_resample_distance,
          "the gas sampled anew for the drag once a particle moved this far, in r_p (0: once it moved)").range(0.0, 0.1);
  cli.add("--max-substeps", p.max_substeps, "cap on particle steps per fluid step").range(1, 1e6);
  cli.add("--stepping", p.stepping, "per-particle rates, or the fully resolved reference").choices({"multi-rate", "single-rate"});
  cli.add("--particle-step", p.particle_step_in_collision, "particle step in collision steps (0: from drag and travel)").range(0, 1e5);
  cli.add("--fluid-step", p.fluid_step_tilde, "fluid step in r_f / U0 (0: the gas's Courant limit)").range(0.0, 1.0);
  cli.add("--gas-tolerance", p.gas_tolerance, "relative residual of each linear solve of a gas step").range(1e-12, 1e-3);
  cli.add("--gas-coarse-space", p.gas_coarse_space, "coarse space of the gas solves' multigrid")
      .choices({"aggregation", "interpolating"});
  std::string collision_step = "two-level";
  cli.add("--collision-step", collision_step, "collision sub-steps from the pairs' speeds in two groups or one, or fixed")
      .choices({"two-level", "adaptive", "fixed"});
  cli.add("--oscillation-steps", p.oscillation_steps, "adaptive: sub-steps per oscillation period of a contact").range(4.0, 1000.0);
  cli.add("--rest-speed", p.rest_speed_in_U0, "multi-rate: a calm particle is slower than this, in U0").range(1e-8, 0.1);
  cli.add("--rest-force", p.rest_force_in_stokes, "multi-rate: a resting particle wakes when its load changes by this, in 6 pi mu r_p U0").range(1e-6, 10.0);
  cli.add("--rest-net-force", p.rest_net_force_in_stokes, "multi-rate: a calm particle's net force is below this, in 6 pi mu r_p U0 (0: --rest-force)").range(0.0, 10.0);
  cli.add("--clog-window", p.clog_window_tilde, "clogged: nothing through the gap for this long, in r_f / U0").range(0.1, 1e4);
  cli.add("--kernel-width", p.kernel_in_rp, "deposition kernel half-width, in r_p").range(1.0, 10.0);
  cli.flag("--one-way", p.two_way, "the particles do not act on the gas", false);
  cli.flag("--explain-permeability", p.explain, "print the k/k0 budget at the end");
  cli.add("--checkpoint-every", p.checkpoint_minutes, "a checkpoint every so many minutes of wall time").range(0.1, 1e4);
  cli.flag("--overwrite", p.overwrite, "replace another run's output folder");
  cli.add("--snapshots", p.snapshots, "N_dep at which to save the deposit and the gas (0: the clean pore)").range(0, 1e6);
  cli.add("--stop-at-deposit", p.stop_at_deposit, "end the run once N_dep reaches this (0: at --t-end)").range(0, 1e6);
  cli.flag("--stop-when-clogged", p.stop_when_clogged, "end the run once it is clogged (see --clog-window)");
  cli.add("--frames", p.frames, "ParaView frames over the run").range(1, 10000);
  cli.add("--seed", p.seed, "seed of the inlet's random positions").range(0, 9e15);
  cli.add("--output", p.output, "output folder").metavar("DIR");
  cli.add("--restart", p.restart, "checkpoint to continue from").metavar("FILE");
  cli.flag("--quiet", p.quiet, "no progress line");
  help = !cli.parse(argc, argv);
  if (help) return p;
  p.rp = radius_um * 1e-6;
  p.adaptive_collision_step = collision_step != "fixed";
  p.two_level_substeps = collision_step == "two-level";
  const bool surface_energy_given = cli.given("--surface-energy");
  if (p.adhesion != 0.0 && surface_energy_given)
    throw Error("options --adhesion-parameter and --surface-energy both set γ: give one of them");
  if (p.adhesion != 0.0) {  // the paper's cases are stated in Ad (docs/reproduction.md, "cases")
    require_in_range("--adhesion-parameter", "adhesion parameter Ad", p.adhesion, 1.0, 1e4);
    p.surface_energy = analysis::surface_energy_for_adhesion_parameter(p.adhesion, p.rho_p, p.U0, p.rp);
  }
  require_in_range("--surface-energy", "surface energy (J/m2)", p.surface_energy, 1e-4, 0.1);
  // h must divide X, Y, Z = 300, 30, 40 r_p and resolve r_f = 10 r_p by at least two cells.
  const double h = p.grid_spacing_in_rp;
  auto divides = [&](double length) { return std::abs(length / h - std::round(length / h)) < 1e-9; };
  if (!divides(300) || !divides(30) || !divides(40))
    throw_out_of_range("--grid-spacing", "gas grid spacing (in r_p)", h,
                       "in [0.5, 5] and dividing 300, 30 and 40, e.g. 1, 2, 2.5 or 5");
  if (p.coulomb_images != "all" && p.coulomb_method != "auto")
    throw Error(fmt::format("option --coulomb-method {} needs --coulomb-images all (open and shell are "
                            "direct image sums)", p.coulomb_method));
  if (p.fluid_step_tilde != 0.0)
    require_in_range("--fluid-step", "fluid step (in r_f/U0; 0: the Courant limit)", p.fluid_step_tilde, 1e-4, 1.0);
  if (p.output.empty()) throw Error("option --output: the folder name is empty");
  return p;
}

// -------------------------------------------------------------------------------------------------
// Step 4 helper: the run's identity, every parameter that changes the physics or the numbers (not
// the end time or the output options), kept in the output folder's run.txt (io::claim_run_folder).
// -------------------------------------------------------------------------------------------------
std::string run_identity(const Parameters& p) {
  return fmt::format("r_p = {} m, kappa_q = {}, gamma = {} J/m2, phi = {}, h = {} r_p, kernel = {} r_p, fiber_x = {} r_p, "
                     "coulomb_refresh = {}, coulomb_method = {}, coulomb_images = {}, max_substeps = {}, two_way = {}, "
                     "clog_window = {}, seed = {}, stepping = {}, particle_step = {}, fluid_step = {}, adaptive = {}, "
                     "rest = {} U0 {} F_St{}{}{}{}{}{}{}{}",
                     p.rp, p.kappa_q, p.surface_energy, p.volume_fraction, p.grid_spacing_in_rp, p.kernel_in_rp,
                     p.fiber_x_in_rp, p.coulomb_refresh, p.coulomb_method, p.coulomb_images, p.max_substeps, p.two_way,
                     p.clog_window_tilde, p.seed, p.stepping, p.particle_step_in_collision, p.fluid_step_tilde,
                     p.adaptive_collision_step, p.rest_speed_in_U0, p.rest_force_in_stokes,
                     // Runs from before these options (gas solves to 1e-8, 20 sub-steps per contact
                     // oscillation) have no such field: their values keep the identity.
                     p.gas_tolerance == 1e-8 ? std::string() : fmt::format(", gas_tolerance = {}", p.gas_tolerance),
                     p.oscillation_steps == 20.0 ? std::string() : fmt::format(", oscillation_steps = {}", p.oscillation_steps),
                     p.two_level_substeps && p.stepping == "multi-rate" ? ", two_level_substeps = true" : "",
                     p.coulomb_refresh_distance == 0.0 ? std::string()
                                                       : fmt::format(", coulomb_refresh_distance = {} r_p", p.coulomb_refresh_distance),
                     // The deposit's cached Coulomb field (default since the fifteenth session) moves
                     // the numbers within the refresh distance's own error, as a thread count does:
                     // named only when it is not the default, so that older runs resume under it.
                     !p.coulomb_cache ? std::string(", coulomb_cache = off")
                     : p.coulomb_cache_distance == 0.01
                         ? std::string()
                         : fmt::format(", coulomb_cache_distance = {} r_p", p.coulomb_cache_distance),
                     // Likewise the drag's reused samples (default since the seventeenth session).
                     p.drag_resample_distance == 1e-3 ? std::string()
                         : fmt::format(", drag_resample_distance = {} r_p", p.drag_resample_distance),
                     // And the gas solves' coarse space (interpolating since the eighteenth session),
                     // whose solutions agree to the tolerance.
                     p.gas_coarse_space == "interpolating" ? std::string() : ", gas_coarse_space = " + p.gas_coarse_space,
                     // And the rest test's net force (0.5 since the twenty-first session; before, --rest-force).
                     p.rest_net_force_in_stokes == 0.5 ? std::string()
                         : fmt::format(", rest_net_force = {} F_St", p.rest_net_force_in_stokes));
}

int main(int argc, char** argv) try {
  bool help = false;
  const Parameters par = parse(argc, argv, help);
  if (help) return 0;
  // The folder holds one run: another run's folder is refused before the first expensive step.
  io::claim_run_folder({.folder = par.output, .identity = run_identity(par), .restart = !par.restart.empty(),
                        .overwrite = par.overwrite,
                        .outputs = {"series.csv", "final.ckpt", "particles*.vtp", "particles*.pvd", "gas*.vti",
                                    "gas*.pvd", "snapshot_ndep_*.csv", "snapshot_ndep_*.gas"}});
  const double rp = par.rp;

  // Step 1: the pore and its fiber: one wall, the gas's no-slip obstacle and the particles'
  // contact wall (the gas holds a pointer to it, the Simulation shares its ownership).
  const Domain domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true});
  const Vec3 axis(par.fiber_x_in_rp * rp, 0.0, 0.0);
  const auto fiber = std::make_shared<const CylinderWall>(axis, Vec3(0, 0, 1), par.rf());

  // Step 2: the gas, steady in the clean pore; k0 = μ U0 X / ΔP0. The linear solves of the time
  // steps stop at --gas-tolerance relative residual (benchmarks/README.md: its price in k/k0).
  fluid::GasSolver gas(domain, {.viscosity = par.mu, .density = par.rho_f}, fluid::FlowBoundaries::inlet_outlet_x(par.U0), {fiber.get()},
                       {.spacing = par.grid_spacing_in_rp * rp, .velocity_tolerance = par.gas_tolerance,
                        .pressure_tolerance = par.gas_tolerance,
                        .coarse_space = par.gas_coarse_space == "interpolating" ? fluid::MultigridCG::CoarseSpace::interpolating
                                                                               : fluid::MultigridCG::CoarseSpace::aggregation});
  // The clean flow is uniform along the fiber axis z (as in example 01), so it is solved on a slab
  // two cells thick — a tenth of the cost — copied into every z layer, and polished in 3-D.
  TimerTable gas_timers;
  fluid::SteadyReport steady;
  {
    ScopedTimer timer(gas_timers, gas_timers.add("gas: clean pore steady state"));
    steady = fluid::solve_steady_z_invariant(gas, {.slab_tolerance = 1e-7, .tolerance = 1e-6, .max_steps = 5000});
  }
  const double dp0 = gas.pressure_drop(0);
  fmt::print("Example 08: the clogging scene, r_p = {:.3g} m, kappa_q = {}, gamma = {} J/m2 (Ad = {:.3g}), phi = {}\n",
             rp, par.kappa_q, par.surface_energy, analysis::adhesion_parameter(par.surface_energy, par.rho_p, par.U0, rp),
             par.volume_fraction);
  fmt::print("  gas: {}x{}x{} cells of {} r_p, clean pore steady after {} steps{}, dP0 = {:.4g} Pa "
             "(dP0 r_f/(mu U0) = {:.4g}), P0* = dP0/(rho_f U0^2) = {:.4g}\n",
             gas.grid().cells(0), gas.grid().cells(1), gas.grid().cells(2), par.grid_spacing_in_rp, steady.steps,
             steady.converged ? "" : " (NOT converged)", dp0, dp0 * par.rf() / (par.mu * par.U0),
             analysis::clean_pressure_drop_parameter(dp0, par.rho_f, par.U0));

  // Step 3: the particle effects.
  const double q = par.kappa_q > 0 ? analysis::charge_for_charge_parameter(par.kappa_q, par.mu, par.eps, rp, par.U0) : 0.0;
  contact::Material material{.youngs_modulus = par.youngs_modulus, .poisson_ratio = par.poisson,
                             .restitution = par.restitution, .friction = par.friction,
                             .surface_energy = par.surface_energy};
  auto sampler = std::make_shared<coupling::GridGasSampler>(gas);
  const bool multi_rate = par.stepping == "multi-rate";
  SimulationParams stepping{.neighbor_skin = 0.5 * rp};  // the steps are chosen from the effects below
  if (multi_rate) {
    const double stokes_drag = 6 * units::pi * par.mu * rp * par.U0;
    stepping.multi_rate = {.enabled = true, .adaptive_collision_step = par.adaptive_collision_step,
                           .two_level_substeps = par.two_level_substeps,
                           .rest_speed = par.rest_speed_in_U0 * par.U0,
                           .rest_force = par.rest_force_in_stokes * stokes_drag,
                           .rest_net_force = par.rest_net_force_in_stokes * stokes_drag};
  }
  Simulation sim(domain, stepping);
  sim.add_wall(fiber);
  sim.add_effect<contact::ContactEffect>(contact::ContactParams{.particles = material, .walls = material, .laws = {},
                                                                .max_impact_speed = 4 * par.U0,
                                                                .oscillation_steps = par.oscillation_steps});
  auto& drag_effect = sim.add_effect<drag::DragEffect>(GasProperties{.viscosity = par.mu, .density = par.rho_f},
                                                       sampler, drag::make_drag_closure("benyahia"),
                                                       drag::DragOptions{.resample_distance = par.drag_resample_distance * rp});
  // The rates (DESIGN.md, "One coupled step"; README): Δt_c resolves the JKR contact (0.9 × its
  // stable step); multi-rate stepping moves free particles at Δt_p = n Δt_c, the shorter of a
  // twentieth of the drag's relaxation time and the time to travel 0.05 r_p at 4 U0.
  const double dt_p = sim.choose_time_steps({.radius = rp, .density = par.rho_p},
                                            {.travel = 0.05 * rp, .speed = 4 * par.U0,
                                             .substeps = par.particle_step_in_collision});
  const double dt_c = sim.collision_step(), substeps = sim.substeps();
  // The Coulomb field is refreshed every --coulomb-refresh collision steps' worth of time.
  const int coulomb_period = std::max(1, int(std::lround(par.coulomb_refresh / substeps)));
  if (q != 0.0) {
    electrostatics::FieldMethodParams field{.method = par.coulomb_method, .periodicity = electrostatics::Periodicity::yz,
                                            .images = electrostatics::image_treatment_from_name(par.coulomb_images),
                                            .box_lo = domain.lo(), .box_hi = domain.hi(), .accuracy = 1e-4,
                                            .permittivity = par.eps, .expected_charges = 2000,
                                            .cache_deposited = par.caches_deposit(),
                                            .cache_tolerance = par.coulomb_cache_distance * rp};
    sim.add_effect<electrostatics::CoulombEffect>(field, coulomb_period, par.coulomb_refresh_distance * rp);
  }
  // The inlet: particles seeded at x = r_p with the gas velocity, injected every 50 collision
  // steps' worth of time (every particle step under multi-rate stepping).
  sim.set_inlet({.plane = rp, .volume_fraction = par.volume_fraction, .velocity = Vec3(par.U0, 0, 0),
                 .radius_min = rp, .radius_max = rp, .density = par.rho_p, .charge = q, .seed = par.seed},
                std::max(1, int(std::lround(50 / substeps))));
  drag::DragEffect drag_probe(drag_effect.gas(), sampler, drag::make_drag_closure(drag_effect.closure().name()),
                              {.rotational = false});  // the k/k0 budget's drag (analysis/permeability_budget.hpp)
  coupling::CoupledSimulation runner(
      gas, sim, sampler, drag_effect, {.kernel_half_width = par.kernel_in_rp * rp, .two_way = par.two_way},
      {.fluid_step = par.fluid_step_tilde * par.time_unit(), .max_substeps = par.max_substeps});

  // Step 4: measurements and output. N* counts the particles through the gap between the fiber
  // and its image (the plane of the fiber axis); the pore is clogged at the last such passage
  // after which none passes for --clog-window (docs/reproduction.md, "N* and the clogging instant").
  analysis::PoreClogging measured(sim, {.constriction_x = axis[0], .clean_pressure_drop = dp0, .gas_viscosity = par.mu,
                                        .inlet_velocity = par.U0, .clog_window = par.clog_window_tilde * par.time_unit(),
                                        .deposit_speed = 0.01 * par.U0});
  io::DepositSnapshots snapshots(
      {.folder = par.output, .counts = par.snapshots, .quiet = par.quiet, .time_name = "t~", .time_unit = par.time_unit()});
  // The recorder writes the frames, the series row by row, a checkpoint every --checkpoint-every
  // minutes (with the measurements' state) and, on SIGINT/SIGTERM, a checkpoint and the command
  // that resumes the run: an interruption loses nothing.
  const double t_end = par.t_end_tilde * par.time_unit();
  io::RunRecorder recorder(
      {.folder = par.output, .program = "clog_clogging",
       .columns = {"time_s", "time_tilde", "k_over_k0", "pressure_drop_pa", "deposited", "passed_constriction",
                   "passed_outlet", "injected", "in_domain", "fluid_step_s", "drag_share_deposit", "drag_share_on_fiber",
                   "drag_share_free"},
       .comment = fmt::format("libclog example 08 (clogging scene); kappa_q = {}, gamma = {}, phi = {}, seed = {}, "
                              "h = {} r_p, fiber_x = {} r_p, coulomb_refresh = {}, dP0 = {:.6g} Pa",
                              par.kappa_q, par.surface_energy, par.volume_fraction, par.seed, par.grid_spacing_in_rp,
                              par.fiber_x_in_rp, par.coulomb_refresh, dp0),
       .end_time = t_end, .frames = par.frames, .checkpoint_minutes = par.checkpoint_minutes, .tolerance = 0.5 * dt_p,
       .quiet = par.quiet, .time_name = "t~", .time_unit = par.time_unit()},
      sim, &gas,
      {.tag = "example 08",
       .save = [&](BinaryWriter& out) { measured.save(out), snapshots.save(out); },
       .load = [&](BinaryReader& in) { measured.load(in), snapshots.load(in); }});
  if (!par.restart.empty()) {
    recorder.restart(par.restart);  // particles, gas and measurements as the run left them
    runner.coupling().resume_deposit();  // the gas fractions came with the checkpoint
    fmt::print("  restarted from {} at t~ = {:.3f}\n", par.restart, sim.time() / par.time_unit());
  } else {
    runner.coupling().update_gas_fraction();
  }
  fmt::print("  {} stepping: particle step {:.3g} s, collision step {:.3g} s, charge {:.3g} C, t_end = {} r_f/U0 = "
             "{:.3g} s (every setting in {}/run.txt)\n",
             par.stepping, dt_p, dt_c, q, par.t_end_tilde, t_end, par.output);

  // Step 5: the coupled loop; after every fluid step the deposit, N*, snapshots, ΔP, the series
  // row, and the early ends of --stop-at-deposit and --stop-when-clogged.
  measured.observe(sim);
  double dp = gas.pressure_drop(0), last_dt_f = 0.0;
  std::vector<Vec3> probe_force;
  auto record = [&] {
    measured.record(sim, dp);
    const analysis::DragBudget b = analysis::drag_budget(drag_probe, *sampler, sim, dp0, par.U0, probe_force);
    recorder.add_row({sim.time(), sim.time() / par.time_unit(), measured.monitor().permeability_ratio(), dp,
                      double(measured.deposited()), double(measured.passed()), double(sim.outlet().count(axis_x, 1)),
                      double(sim.inlet()->injected_count()), double(sim.particles().size()), last_dt_f, b.deposit,
                      b.on_fiber, b.free});
  };
  if (!recorder.restarted()) record();  // the row of t = 0 (a restart has the row of its checkpoint)
  recorder.begin();
  std::string stopped_early;  // why the run ended before t_end (empty: it did not)
  auto observe = [&](const coupling::CoupledStepReport& report) {
    last_dt_f = report.fluid_time_step;
    measured.observe(sim);
    const std::size_t deposited = measured.deposited();
    snapshots.observe(deposited, sim, gas);
    dp = gas.pressure_drop(0);
    record();  // a pressure drop that is not physical stops the run here, before its row is written
    if (par.stop_at_deposit > 0 && deposited >= std::size_t(par.stop_at_deposit))
      stopped_early = fmt::format("N_dep = {} reached --stop-at-deposit {}", deposited, par.stop_at_deposit);
    else if (par.stop_when_clogged && measured.monitor().clogged())
      stopped_early = "clogged (--stop-when-clogged)";
    return recorder.advance() && stopped_early.empty();
  };
  runner.run_until(t_end, observe);
  if (recorder.stop_requested()) return recorder.stop();
  if (!stopped_early.empty()) fmt::print("  stopped at t~ = {:.2f}: {}\n", sim.time() / par.time_unit(), stopped_early);
  recorder.finish();

  if (par.explain)  // the k/k0 budget of the final state (docs/reproduction.md, "the k/k0 drop")
    fmt::print("  {} (the final state)\n",
               describe(analysis::drag_budget(drag_probe, *sampler, sim, dp0, par.U0, probe_force),
                        analysis::steady_pressure_budget(gas, dp0), measured.monitor().permeability_ratio()));
  fmt::print("  {}\n", measured.describe(sim, par.time_unit(), "t~"));
  fmt::print("  {}\n", recorder.summary());
  fmt::print("  gas: {}\n", runner.gas_steps().describe(par.gas_tolerance));
  if (multi_rate) fmt::print("  multi-rate stepping: {}\n", describe(sim.multi_rate_stats()));
  fmt::print("\nTiming:\n{}", runner.timers().merge(gas_timers).format());  // the particle stages, then the gas
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
