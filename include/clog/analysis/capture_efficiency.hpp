#pragma once
/// @file
/// Capture efficiency by test particles (Sec. III B, Figs. 5–6): with the deposited particles and
/// the gas frozen, test particles released on a regular grid of the inlet plane are followed with
/// SUNDIALS ARKODE until they touch an obstacle (captured) or reach the outlet plane (escaped);
/// η = captured / released.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "clog/analysis/electric_field.hpp"
#include "clog/core/domain.hpp"
#include "clog/core/vec3.hpp"
#include "clog/core/wall.hpp"
#include "clog/drag/drag_closure.hpp"
#include "clog/drag/drag_law.hpp"
#include "clog/drag/gas_sampler.hpp"

namespace clog::analysis {

/// The frozen scene the test particles move through. Everything is borrowed (not copied) and must
/// outlive the measurement; the gas sampler and the field are called from several threads.
struct CaptureScene {
  const Domain* domain = nullptr;          ///< periodic axes are periodic for the test particles
  std::span<const Wall* const> walls{};      ///< fibers (CylinderWall) and planes: contact = capture
  std::span<const Vec3> deposited_position{};  ///< frozen deposited particles, m
  std::span<const double> deposited_radius{};  ///< m, one per deposited particle
  const drag::GasSampler* gas = nullptr;     ///< frozen gas velocity and gas fraction
  const drag::DragClosure* closure = nullptr;  ///< f(Re_p, φ_f) of Eq. (5)
  GasProperties gas_properties{};  ///< μ_f, ρ_f (Table I by default)
  /// Field of the frozen charges (null: no Coulomb force, e.g. the paper's Series 2).
  const ElectricFieldSource* electric = nullptr;
};

/// Where the release points lie in their range [lo, hi) along y and z (n points per axis).
enum class ReleaseGrid : std::uint8_t {
  /// lo + (j + ½)(hi − lo)/n: cell centres, symmetric in the range. In the paper's pore (Y = 30 r_p,
  /// n = 15) the points nearest the stagnation line y = 0 lie at ±1 r_p, outside the clean fiber's
  /// interception band (docs/reproduction.md, "release grid").
  cell_centred,
  /// lo + j (hi − lo)/n: nodes, the first on lo (the periodic seam, where the paper's fiber axis
  /// lies); hi is the periodic image of lo and is not repeated.
  nodal,
};

/// The most OpenMP threads a measurement accepts (each holds an ARKODE integrator and a stack;
/// 1e5 threads overflowed the process's memory for stacks).
inline constexpr int max_capture_threads = 1024;

/// The test particle and the numerics of a measurement.
struct CaptureOptions {
  double particle_radius = 1e-6;     ///< r_p, m
  double particle_density = 2500.0;  ///< ρ_p, kg/m³ (used when `inertia`)
  double particle_charge = 0.0;      ///< q, C (its own charge, felt in the frozen field)
  /// true: m dv/dt = F_drag + qE (positions and velocities, released with the gas velocity);
  /// false: inertialess, dx/dt = v_f + qE / (3π μ_f d_p f(0, φ_f)) (the St → 0 limit, in which
  /// f is taken at Re_p → 0).
  bool inertia = true;
  double release_x = 0.0;  ///< inlet plane, m
  double outlet_x = 0.0;   ///< escape plane (x >= outlet_x), m; > release_x
  int release_y = 15;      ///< grid points along y (the paper's 15 × 20)
  int release_z = 20;      ///< grid points along z
  /// Ranges of the release grid; empty range (lo >= hi): the domain's extent.
  double release_y_lo = 0.0, release_y_hi = 0.0;
  double release_z_lo = 0.0, release_z_hi = 0.0;
  ReleaseGrid release_grid = ReleaseGrid::nodal;  ///< see ReleaseGrid (docs/reproduction.md)
  /// Keep every trajectory (the position after each ARKODE step, Fig. 5a) in
  /// TestParticleResult::path. The steps are the same as without it, so η and the end points are
  /// unchanged; memory: 24 bytes per step.
  bool keep_trajectories = false;
  /// ARKODE relative tolerance (the accuracy knob). Absolute tolerances: rtol × particle_radius on
  /// positions, rtol × velocity_scale on velocities.
  double relative_tolerance = 1e-6;
  double velocity_scale = 0.0;  ///< m/s; 0: |gas velocity| at the centre of the release grid
  /// Longest trajectory time, s; 0: 20 (outlet_x − release_x) / velocity_scale. A particle that
  /// hovers where drag and repulsion balance is followed until then (at the step cap, ~40 000
  /// steps per stalled particle with the defaults): the main cost of strongly charged scenes.
  double max_time = 0.0;
  long max_steps = 200000;  ///< ARKODE steps per trajectory
  /// Longest distance a test particle may travel in one ARKODE step, m; 0: particle_radius / 2.
  /// Root finding sees sign changes at step ends only, so a step longer than the chord through an
  /// obstacle (≥ 2 √(r_p (r_p + r_j)) for a particle aimed a distance r_p inside the contact
  /// radius) could jump over it; particles grazing closer than that to the contact circle can
  /// still be missed, which is an error at the edge of the captured area only.
  double max_step_length = 0.0;
  int threads = 0;          ///< OpenMP threads, 0 … max_capture_threads; 0: all available
};

/// What happened to one test particle.
enum class TestParticleOutcome : std::uint8_t {
  captured,  ///< touched a deposited particle or a wall
  escaped,   ///< reached the outlet plane
  stalled,   ///< neither within max_time/max_steps (a stagnation point), or ARKODE failed
};

struct TestParticleResult {
  Vec3 release = Vec3::Zero();  ///< release point, m
  Vec3 end = Vec3::Zero();      ///< position at the end (unwrapped), m
  double time = 0.0;            ///< s
  TestParticleOutcome outcome = TestParticleOutcome::stalled;
  long steps = 0;               ///< ARKODE steps
  std::vector<Vec3> path;       ///< release, then after every step (unwrapped), if keep_trajectories
};

struct CaptureResult {
  double efficiency = 0.0;  ///< η = captured / released
  std::size_t released = 0, captured = 0, escaped = 0, stalled = 0;
  long steps = 0;  ///< ARKODE steps, all trajectories
  std::vector<TestParticleResult> particles;  ///< in grid order, y fastest
};

/// Releases release_y × release_z test particles at x = release_x and follows each one with
/// ARKODE's adaptive explicit Runge–Kutta (ERKStep, default order 4 with embedded error control).
/// Root finding on g_1 = min(gap to every wall and deposited particle) and g_2 = outlet_x − x
/// stops a trajectory exactly at contact (gap = 0, captured) or at the outlet (escaped). A particle
/// released already touching an obstacle counts as captured. Trajectories run in parallel
/// (OpenMP, dynamic schedule); each is independent, so the result does not depend on the thread
/// count. clog::Error for a missing scene part or invalid options.
CaptureResult measure_capture_efficiency(const CaptureScene& scene, const CaptureOptions& options);

}  // namespace clog::analysis
