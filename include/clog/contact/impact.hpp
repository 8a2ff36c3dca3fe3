#pragma once
/// @file
/// A binary impact experiment: two equal spheres head-on, or a sphere on a plane wall of the same
/// material, run through the full engine (Simulation + ContactEffect). Used to calibrate and test
/// contact parameters and by examples/02_collision.

#include "clog/contact/contact_effect.hpp"

namespace clog::contact {

struct ImpactSetup {
  Material material;         ///< of both bodies
  ContactLaws laws;          ///< one law per slot (contact_laws.hpp)
  double radius = 1e-6;      ///< m
  double density = 2500.0;   ///< kg/m³
  double speed = 1.0;        ///< relative approach speed (sphere–sphere) or sphere speed (wall), m/s
  bool wall = false;         ///< sphere on a plane wall instead of two spheres
  double safety_factor = 20.0;  ///< time step = collision time / safety_factor
};

struct ImpactResult {
  double rebound_speed = 0.0;      ///< relative separation speed after the contact breaks, m/s
  double restitution = 0.0;        ///< rebound / approach speed (0 if stuck)
  double contact_time = 0.0;       ///< from touch to break, s (if stuck: to the capture)
  double max_tensile_force = 0.0;  ///< largest attractive contact force during the impact, N
  bool stuck = false;              ///< captured: turned back while attached (or 10⁴ t_c in contact)
  double time_step = 0.0;          ///< the step used, s
};

/// Runs one impact (clog::Error on invalid input).
ImpactResult simulate_impact(const ImpactSetup& setup);

}  // namespace clog::contact
