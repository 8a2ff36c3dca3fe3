#pragma once
/// @file
/// Seeds particles at random on an inlet plane at a target volume fraction (DESIGN.md, the
/// paper's scene: "particles are randomly seeded at the inlet face with a constant volume fraction").

#include <cstdint>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/particle_store.hpp"
#include "clog/core/rng.hpp"

namespace clog {

class BinaryWriter;
class BinaryReader;

/// Parameters of an InletInjector (SI).
struct InletParams {
  int flow_axis = axis_x;        ///< axis normal to the inlet plane; particles move towards +axis
  double plane = 0.0;            ///< coordinate of the inlet plane along flow_axis, m
  double volume_fraction = 0.0;  ///< target solid volume fraction φ of the incoming suspension, (0, 0.3]
  Vec3 velocity = Vec3::Zero();  ///< velocity of injected particles, m/s; component along flow_axis > 0
  double radius_min = 0.0;       ///< radii uniform in [radius_min, radius_max], m (equal: monodisperse)
  double radius_max = 0.0;
  double density = 0.0;          ///< kg/m³
  double charge = 0.0;           ///< C per particle (stored only if the charge field is enabled)
  std::uint64_t seed = 1;        ///< seed of the injector's own random stream
};

/// Injects particles as if a suspension of volume fraction φ flowed through the inlet plane with
/// the given velocity. Each call to inject(dt) covers the interval dt: the volume φ·A·U_n·dt
/// (A the inlet area, U_n the normal velocity) is filled with particles placed uniformly at random
/// in the slab [plane, plane + U_n·dt) — where they would be had they crossed the plane during dt.
/// Any volume left over by the last particle carries to the next call, so the long-run fraction is
/// exact. A new particle never overlaps an existing or a new one (minimum image across periodic
/// seams); positions are redrawn until they fit, and clog::Error is thrown if the slab is too
/// crowded to place one.
class InletInjector {
 public:
  /// Validates the parameters against the domain (clog::Error naming the parameter otherwise).
  InletInjector(const InletParams& params, const Domain& domain);

  /// Adds the particles that crossed the inlet during dt; returns how many.
  std::size_t inject(ParticleStore& particles, const Domain& domain, double dt);

  const InletParams& params() const { return params_; }
  /// Total solid volume injected so far, m³.
  double injected_volume() const { return injected_volume_; }
  std::uint64_t injected_count() const { return injected_count_; }

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  bool overlaps(const Vec3& x, double r, const ParticleStore& particles, const Domain& domain) const;

  InletParams params_;
  double area_ = 0.0;
  double carry_volume_ = 0.0;  // volume still owed to the inlet, m³ (may be slightly negative)
  double injected_volume_ = 0.0;
  std::uint64_t injected_count_ = 0;
  Rng rng_;
  std::vector<std::uint32_t> nearby_;  // scratch: particles close to the slab
};

}  // namespace clog
