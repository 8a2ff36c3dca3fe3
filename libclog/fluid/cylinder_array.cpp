#include "clog/fluid/cylinder_array.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "clog/core/error.hpp"
#include "clog/fluid/gas_solver.hpp"

namespace clog::fluid {

CylinderArrayResult solve_cylinder_array(double solid_fraction, double cells_per_diameter, double tolerance) {
  const double pi = std::numbers::pi;
  require_in_range("solve_cylinder_array", "solid_fraction", solid_fraction, 1e-4, 0.95 * pi / 4);
  require_in_range("solve_cylinder_array", "cells_per_diameter", cells_per_diameter, 4, 1e3);
  // Cell of side L = 1 mm (the problem is scale free at Re = 0); the radius follows from c.
  const double L = 1e-3, a = L * std::sqrt(solid_fraction / pi);
  // L/h rounded to the nearest integer, but never to fewer cells per diameter than asked for the
  // minimum of 4 (the solver refuses radii below 2 cells).
  int n = std::max(4, static_cast<int>(std::lround(L / (2 * a / cells_per_diameter))));
  if (cells_per_diameter <= 4.0) n = static_cast<int>(std::ceil(L / (2 * a / 4.0)));
  const double h = L / n;
  const double mu = 1.79e-5, gradient = 1.0;  // Pa s; N/m³, the mean pressure gradient −∂P/∂x
  Domain domain({0, 0, 0}, {L, L, 2 * h}, {true, true, true});
  CylinderWall fiber(Vec3(L / 2, L / 2, 0), Vec3(0, 0, 1), a);
  GasSolverSettings settings{.spacing = h, .advection = false, .body_force = Vec3(gradient, 0, 0)};
  GasSolver gas(domain, {.viscosity = mu, .density = 1.25}, FlowBoundaries{}, {&fiber}, settings);
  const SteadyReport steady = gas.solve_steady(tolerance, 2000);
  const double U = gas.flow_rate(0, 0) / (L * 2 * h);  // superficial velocity
  const double F = gradient * L * L;                   // drag per unit length: n F = −∇P
  return {pi * a * a / (L * L), 2 * a / h, F / (mu * U), mu * U / gradient / (a * a), steady.steps,
          steady.converged};
}

}  // namespace clog::fluid
