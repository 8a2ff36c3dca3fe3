// =================================================================================================
// Example 06 — capture efficiency by test particles, and the effect of Coulomb repulsion
// =================================================================================================
//
// What this example shows
// -----------------------
// The paper measures how well a partly clogged pore captures particles by freezing the deposit
// and the gas and releasing test particles on a regular grid of the inlet plane (Chen, Liu & Li
// 2016, Sec. III B, Figs. 5–6): η = captured / released. Its Series 1 (Table II) keeps one deposit
// and varies the charge parameter κ_q (Eq. 13) of every particle, which isolates the effect of the
// repulsion from that of the structure. This driver does the same with clog::analysis:
//   1. the paper's pore: 300 × 30 × 40 r_p, periodic in y and z, a fiber r_f = 10 r_p along z;
//   2. a frozen deposit: read from a CSV (x,y,z,r; e.g. deposited particles written by a run) or,
//      by default, a synthetic one of N particles on the fiber's upstream half;
//   3. a frozen gas: by default the clean pore's flow solved by clog::fluid and sampled through
//      clog::coupling::GridGasSampler; `--gas potential` takes the analytic potential flow past
//      the fiber row instead (clog::analysis::CylinderPotentialFlow: slip, no boundary layer);
//   4. for each κ_q: the charge of Eq. (13) on every particle, the frozen charges' field with the
//      clogging run's default images (ImageTreatment::open: each charge at its minimum image) and
//      its overlap rule (probe radius r_p), and measure_capture_efficiency() with ARKODE;
//   5. optionally the outcome of every release point as CSV (the map of Fig. 5b).
//
// Builds on: 04_drag (the closure keyword), 05_voronoi (CSV input). Expected output: README.md.
//
// Run: build/bin/clog_capture [--deposit FILE.csv | --deposited N] [--kappa K]... [--tolerance 1e-6]
//        [--closure benyahia] [--gas grid|potential] [--gas-state FILE.gas] [--grid-spacing 1]
//        [--fiber-x 50] [--particle-radius 1] [--grid NY NZ]
//        [--release-grid nodal|cell-centred] [--coulomb-images open|shell|all] [--map FILE.csv] [--trajectories FILE.csv] [--threads T]
//        [--inertialess] [--allow-long]       (--help lists every option with its range)
// =================================================================================================

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <clog/analysis.hpp>  // measure_capture_efficiency, fields, κ_q
#include <clog/coupling.hpp>  // GridGasSampler
#include <clog/fluid.hpp>     // GasSolver: the clean pore's gas
#include <clog/core.hpp>      // Domain, CylinderWall, Rng, Error
#include <clog/drag.hpp>      // closures
#include <clog/io.hpp>        // write_file_atomically

using namespace clog;

// -------------------------------------------------------------------------------------------------
// Step 0: parameters (SI). Table I, smallest particles; the fiber where every example puts it
// (docs/reproduction.md, "fiber position").
// -------------------------------------------------------------------------------------------------
struct Parameters {
  double rp = 1.0e-6;         // r_p, m
  double rho_p = 2500.0;      // ρ_p, kg/m³
  double mu = 1.79e-5;        // μ_f, Pa·s
  double rho_f = 1.25;        // ρ_f, kg/m³
  double eps = 8.85e-12;      // ε_f, F/m
  double U0 = 0.1;            // m/s
  double fiber_x_in_rp = 50;  // fiber axis at x = 50 r_p, y = 0 (the seam), as in every example
  std::string deposit_file;
  int deposited = 100;
  std::vector<double> kappa;  // default: Table II, Series 1
  double tolerance = 1e-6;
  std::string closure = "benyahia";
  std::string gas = "grid";        // grid: the clean pore solved by clog::fluid; potential: analytic
  std::string gas_state;           // --gas-state: a clogging run's own gas (example 08 --snapshots)
  double grid_spacing_in_rp = 1.0;
  int ny = 15, nz = 20;       // the paper's grid
  std::string map_file;
  std::string trajectory_file;     // --trajectories: every test particle's path (Fig. 5a)
  std::string release_grid = "nodal";  // docs/reproduction.md, "release grid"
  std::string coulomb_images = "open";  // open | shell | all, as the clogging run (example 08)
  int threads = 0;
  bool inertia = true;
  bool allow_long = false;
};

Parameters parse(int argc, char** argv, bool& help) {
  Parameters p;
  io::CommandLine cli("clog_capture", "Capture efficiency eta = captured / released of a frozen deposit by test "
                                      "particles released on a grid of the inlet plane (the paper's Sec. III B, Figs. 5-6).");
  cli.add("--deposit", p.deposit_file, "CSV file of the deposit: columns x,y,z,r (m); other columns (q) are ignored").metavar("FILE");
  cli.add("--deposited", p.deposited, "without --deposit: particles of a synthetic deposit on the fiber's upstream half").range(0, 5000);
  cli.add("--kappa", p.kappa, "charge parameters kappa_q (Eq. 13); default: Table II, Series 1 (0,0.035,0.079,0.107,0.14)").range(0.0, 1.0);
  cli.add("--tolerance", p.tolerance, "relative tolerance of ARKODE on each trajectory").range(1e-12, 1e-2);
  cli.add("--closure", p.closure, "drag closure").choices(drag::drag_closure_names());
  cli.add("--gas", p.gas, "the frozen gas: grid (the clean pore solved) or potential (analytic flow past the fibers)")
      .choices({"grid", "potential"});
  cli.add("--gas-state", p.gas_state, "a clogging run's own gas (example 08 --snapshots), with --gas grid").metavar("FILE.gas");
  cli.add("--grid-spacing", p.grid_spacing_in_rp, "gas grid spacing, in r_p").range(0.5, 5.0);
  cli.add("--fiber-x", p.fiber_x_in_rp, "fiber axis x, in r_p").range(30.0, 270.0);
  double radius_um = p.rp * 1e6;
  cli.add("--particle-radius", radius_um, "particle radius r_p, in um").range(0.5, 10.0);
  cli.add_reals("--grid", 2, "release points NY NZ across the inlet plane (the paper: 15 20)", [&](const std::vector<double>& v) {
    for (int k = 0; k < 2; ++k)
      if (!(v[k] >= 1 && v[k] <= 1000 && v[k] == std::floor(v[k])))
        throw Error(fmt::format("clog_capture: option --grid: {} is out of range (valid: an integer in [1, 1000])", v[k]));
    p.ny = int(v[0]), p.nz = int(v[1]);
  }).metavar("NY NZ");
  cli.add("--release-grid", p.release_grid, "where on the grid the test particles start (docs/reproduction.md)")
      .choices({"nodal", "cell-centred"});
  cli.add("--coulomb-images", p.coulomb_images, "images in the frozen charges' field, as the clogging run")
      .choices({"open", "shell", "all"});
  cli.add("--map", p.map_file, "CSV file written: the outcome of every release point (Fig. 5b)").metavar("FILE");
  cli.add("--trajectories", p.trajectory_file, "CSV file written: every test particle's path (Fig. 5a)").metavar("FILE");
  cli.add("--threads", p.threads, "threads of the trajectory loop (0: all cores)").range(0, analysis::max_capture_threads);
  cli.flag("--inertialess", p.inertia, "test particles follow the gas plus the Coulomb drift (no inertia)", false);
  cli.flag("--allow-long", p.allow_long, "run even when the estimated time exceeds a minute");
  help = !cli.parse(argc, argv);
  p.rp = radius_um * 1e-6;
  if (p.kappa.empty()) p.kappa = {0.0, 0.035, 0.079, 0.107, 0.14};
  if (!p.gas_state.empty() && p.gas != "grid")
    throw Error("clog_capture: option --gas-state: a run's gas is a grid gas (do not combine it with --gas potential)");
  if (!p.deposit_file.empty() && cli.given("--deposited"))
    throw Error("clog_capture: options --deposit and --deposited both give the deposit: give one of them");
  return p;
}

// -------------------------------------------------------------------------------------------------
// Step 1: the deposit — from a file, or random sequential addition on the upstream half of the
// fiber at a height above its surface drawn from an exponential law of mean 3 r_p.
// -------------------------------------------------------------------------------------------------
struct Deposit {
  std::vector<Vec3> x;
  std::vector<double> r;
};

Deposit read_deposit(const std::string& path) {
  const auto t = io::CsvTable::read(path, {{"x"}, {"y"}, {"z"}, {"r", true, 1e-300, 1.0, "radius, m, > 0"}},
                                    io::OtherColumns::ignore);
  Deposit d;
  for (std::size_t i = 0; i < t.rows(); ++i) d.x.emplace_back(t.column("x")[i], t.column("y")[i], t.column("z")[i]);
  d.r = t.column("r");
  return d;
}

Deposit synthetic_deposit(const Domain& domain, const Vec3& axis, double rf, double rp, int n) {
  Rng rng(3);
  Deposit d;
  for (int attempt = 0; attempt < 200000 && int(d.x.size()) < n; ++attempt) {
    const double th = rng.uniform(0.5 * units::pi, 1.5 * units::pi);
    const double h = -3.0 * rp * std::log(1.0 - rng.uniform());
    Vec3 c = axis + (rf + rp + h) * Vec3(std::cos(th), std::sin(th), 0.0);
    c[2] = rng.uniform(0.0, domain.length()[2]);
    domain.wrap(c);
    bool free = true;
    for (const Vec3& y : d.x) free = free && domain.displacement(c, y).norm() > 2 * rp;
    if (free) d.x.push_back(c), d.r.push_back(rp);
  }
  return d;
}

int main(int argc, char** argv) try {
  bool help = false;
  const Parameters p = parse(argc, argv, help);
  if (help) return 0;
  const double rp = p.rp, rf = 10 * rp;

  // Step 2: the pore (DESIGN.md "The paper's scene") and its fiber on the y seam.
  const Domain domain(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 40 * rp), {false, true, true});
  const Vec3 axis(p.fiber_x_in_rp * rp, 0.0, 0.0);
  const CylinderWall fiber(axis, Vec3(0, 0, 1), rf);
  const Wall* walls[] = {&fiber};
  const Deposit deposit = p.deposit_file.empty()
                              ? synthetic_deposit(domain, axis, rf, rp, p.deposited)
                              : read_deposit(p.deposit_file);
  // Before the gas solve: the trajectories' estimated time, about seconds_per_trajectory each
  // on one core with the default tolerance (measured on the project's machine, README.md).
  constexpr double seconds_per_trajectory = 0.006;  // κ_q = 0.14 on the grid gas: 1.9 s for 300
  const double releases = double(p.ny) * p.nz * double(p.kappa.size());
  io::confirm_cost("clog_capture", fmt::format("{:.3g} test-particle trajectories ({} x {} releases x {} kappa_q)",
                                               releases, p.ny, p.nz, p.kappa.size()),
                   releases * seconds_per_trajectory * (p.tolerance < 1e-6 ? 1e-6 / p.tolerance : 1.0), p.allow_long,
                   "--allow-long", "or use a coarser --grid");

  // Step 3: the frozen gas and the drag closure. `--gas grid` (default): the clean pore's steady
  // flow solved by clog::fluid (uniform along z, so on a periodic slab two cells thick that the
  // sampler wraps z into) and read through coupling::GridGasSampler; `--gas potential`: the
  // analytic potential flow past the fiber row (slip on the fiber, no boundary layer).
  const double h = p.grid_spacing_in_rp * rp;
  const Domain slab(Vec3::Zero(), Vec3(300 * rp, 30 * rp, 2 * h), {false, true, true});
  std::unique_ptr<fluid::GasSolver> solved;
  std::unique_ptr<drag::GasSampler> sampler;
  if (!p.gas_state.empty()) {
    // A clogging run's own gas at a snapshot (3-D, with its deposit's φ_f and drag): the grid of
    // that run (--grid-spacing, --fiber-x as it had them; a different grid is refused).
    solved = std::make_unique<fluid::GasSolver>(domain, GasProperties{.viscosity = p.mu, .density = p.rho_f},
                                                fluid::FlowBoundaries::inlet_outlet_x(p.U0),
                                                std::vector<const Wall*>{&fiber}, fluid::GasSolverSettings{.spacing = h});
    io::read_gas_state(p.gas_state, *solved);
    fmt::print("Gas: the run's own, {} ({}x{}x{} cells), dP = {:.4g} Pa\n", p.gas_state, solved->grid().cells(0),
               solved->grid().cells(1), solved->grid().cells(2), solved->pressure_drop(0));
    sampler = std::make_unique<coupling::GridGasSampler>(*solved);
  } else if (p.gas == "grid") {
    solved = std::make_unique<fluid::GasSolver>(slab, GasProperties{.viscosity = p.mu, .density = p.rho_f},
                                                fluid::FlowBoundaries::inlet_outlet_x(p.U0),
                                                std::vector<const Wall*>{&fiber}, fluid::GasSolverSettings{.spacing = h});
    const auto steady = solved->solve_steady(1e-7, 5000);
    fmt::print("Gas: clean pore on {}x{}x{} cells, steady after {} steps, dP0 = {:.4g} Pa\n",
               solved->grid().cells(0), solved->grid().cells(1), solved->grid().cells(2), steady.steps,
               solved->pressure_drop(0));
    sampler = std::make_unique<coupling::GridGasSampler>(*solved);
  } else {
    sampler = std::make_unique<analysis::CylinderPotentialFlow>(axis, rf, p.U0, domain.length()[1], 4);
  }
  const drag::GasSampler& gas = *sampler;
  const auto closure = drag::make_drag_closure(p.closure);

  fmt::print("Example 06: capture efficiency, {} deposited particles, {} x {} test particles, "
             "St = {:.3f}, rtol = {:g}{}\n",
             deposit.x.size(), p.ny, p.nz,
             analysis::stokes_number(p.rho_p, rp, p.U0, p.mu, rf), p.tolerance,
             p.inertia ? "" : ", inertialess");
  fmt::print("{:>8} {:>14} {:>12} {:>9} {:>8} {:>8} {:>9} {:>8}\n", "kappa_q", "q, C",
             "sigma, uC/m2", "eta", "escaped", "stalled", "steps", "s");

  // The images of the frozen charges: those of the run the deposit comes from (example 08's
  // --coulomb-images; the dynamics and the measurement must agree, docs/reproduction.md).
  const electrostatics::ImageTreatment images = electrostatics::image_treatment_from_name(p.coulomb_images);
  std::string map = "kappa_q,y,z,outcome\n";
  std::string trajectories = "kappa_q,particle,x,y,z\n";
  for (double kappa : p.kappa) {
    // Step 4: the charge of Eq. (13) on every particle, the frozen charges' field.
    const double q = analysis::charge_for_charge_parameter(kappa, p.mu, p.eps, rp, p.U0);
    const std::vector<double> charge(deposit.x.size(), q);
    const analysis::FrozenChargeField field(domain, deposit.x, charge, deposit.r, p.eps,
                                            {.images = images, .probe_radius = rp});

    analysis::CaptureScene scene;
    scene.domain = &domain;
    scene.walls = walls;
    scene.deposited_position = deposit.x;
    scene.deposited_radius = deposit.r;
    scene.gas = &gas;
    scene.closure = closure.get();
    scene.gas_properties = {.viscosity = p.mu, .density = p.rho_f};
    scene.electric = kappa > 0 ? &field : nullptr;

    analysis::CaptureOptions o;
    o.particle_radius = rp;
    o.particle_density = p.rho_p;
    o.particle_charge = q;
    o.inertia = p.inertia;
    o.release_x = 2 * rp;
    o.outlet_x = axis[0] + 5 * rf;  // past the fiber nothing is captured any more
    o.release_y = p.ny;
    o.release_z = p.nz;
    o.release_grid = p.release_grid == "nodal" ? analysis::ReleaseGrid::nodal : analysis::ReleaseGrid::cell_centred;
    o.keep_trajectories = !p.trajectory_file.empty();
    o.relative_tolerance = p.tolerance;
    o.threads = p.threads;
    // A test particle still in the domain after 5 transit times hovers in front of the charged
    // deposit (drag and repulsion balance): it counts as stalled, not captured.
    o.max_time = 5.0 * (o.outlet_x - o.release_x) / p.U0;
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = analysis::measure_capture_efficiency(scene, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{:>8.3f} {:>14.4e} {:>12.3f} {:>9.4f} {:>8} {:>8} {:>9} {:>8.2f}\n", kappa, q,
               analysis::surface_charge_density(q, rp) / units::microcoulomb, res.efficiency,
               res.escaped, res.stalled, res.steps, s);
    std::fflush(stdout);
    for (const auto& t : res.particles)
      map += fmt::format("{},{:.6g},{:.6g},{}\n", kappa, t.release[1], t.release[2],
                         t.outcome == analysis::TestParticleOutcome::captured  ? "captured"
                         : t.outcome == analysis::TestParticleOutcome::escaped ? "escaped"
                                                                               : "stalled");
    for (std::size_t i = 0; i < res.particles.size(); ++i)
      for (const Vec3& x : res.particles[i].path)
        trajectories += fmt::format("{},{},{:.6g},{:.6g},{:.6g}\n", kappa, i, x[0], x[1], x[2]);
  }
  // Step 5: the map of release points (Fig. 5b) and the trajectories (Fig. 5a), if asked for.
  if (!p.map_file.empty()) {
    io::write_file_atomically(p.map_file, map);
    fmt::print("wrote {}\n", p.map_file);
  }
  if (!p.trajectory_file.empty()) {
    io::write_file_atomically(p.trajectory_file, trajectories);
    fmt::print("wrote {}\n", p.trajectory_file);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
