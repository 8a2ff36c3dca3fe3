#include "clog/contact/material.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::contact {

void Material::validate(std::string_view who) const {
  require_positive(who, "youngs_modulus", youngs_modulus);
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    throw_out_of_range(who, "poisson_ratio", poisson_ratio, "-1 < poisson_ratio < 0.5");
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw_out_of_range(who, "restitution", restitution, "0 < restitution <= 1");
  require_non_negative(who, "friction", friction);
  require_non_negative(who, "surface_energy", surface_energy);
  require_non_negative(who, "rolling_angle", rolling_angle);
}

namespace {
// Harmonic combination 1/(1/x + 1/y) with x or y possibly infinite.
double harmonic(double x, double y) {
  if (std::isinf(x)) return y;
  if (std::isinf(y)) return x;
  return x * y / (x + y);
}
}  // namespace

PairProperties combine(const Material& a, double radius_a, double mass_a, const Material& b,
                       double radius_b, double mass_b) {
  const double Ga = a.shear_modulus(), Gb = b.shear_modulus();
  PairProperties p;
  p.radius = harmonic(radius_a, radius_b);
  p.mass = harmonic(mass_a, mass_b);
  p.elastic_modulus = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                             (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  p.shear_modulus = 1.0 / ((2.0 - a.poisson_ratio) / Ga + (2.0 - b.poisson_ratio) / Gb);
  p.surface_energy = 0.5 * (a.surface_energy + b.surface_energy);
  p.restitution = 0.5 * (a.restitution + b.restitution);
  p.friction = 0.5 * (a.friction + b.friction);
  p.rolling_angle = 0.5 * (a.rolling_angle + b.rolling_angle);
  return p;
}

}  // namespace clog::contact
