// Example 07 — Stokes flow through a square array of fibers: the drag per unit length and the
// permeability of the classic filter-medium model (Sangani & Acrivos 1982), from one periodic cell
// of clog::fluid.
//
//   clog_cylinder_array --solid-fraction C --cells-per-diameter N [--tolerance 1e-8]   (--help)
//
// prints CSV `solid_fraction,cells_per_diameter,drag_per_length_over_mu_U,permeability_over_a2`.
#include <cmath>
#include <cstdio>
#include <exception>

#include "clog/core/error.hpp"
#include "clog/fluid/cylinder_array.hpp"
#include "clog/io/command_line.hpp"

int main(int argc, char** argv) try {
  double c = 0.1, n = 16, tolerance = 1e-8;
  clog::io::CommandLine cli("clog_cylinder_array", "Stokes flow through a square array of fibers: drag per unit "
                                                   "length and permeability from one periodic cell.");
  cli.add("--solid-fraction", c, "solid area fraction C = pi a^2 / L^2 of the square array")
      .range(1e-4, 0.95 * M_PI / 4).required();
  // 256 cells per diameter is a grid of ~1e6 cells at C = 0.05 already; finer only costs time.
  cli.add("--cells-per-diameter", n, "grid cells across one fiber diameter").range(4, 256).required();
  cli.add("--tolerance", tolerance, "steady-state tolerance (relative velocity change per step)").range(1e-14, 1e-2);
  if (!cli.parse(argc, argv)) return 0;
  // One periodic cell, the flow driven by a mean pressure gradient; U is the superficial velocity
  // (flux per unit width) and F = −⟨∂P/∂x⟩ L² the drag per unit length on the fiber.
  const clog::fluid::CylinderArrayResult r = clog::fluid::solve_cylinder_array(c, n, tolerance);
  if (!r.converged) std::fprintf(stderr, "warning: not converged to %g in %d steps\n", tolerance, r.steps);
  std::fprintf(stderr, "steady state after %d pseudo-time steps; %.3f cells per diameter\n", r.steps,
               r.cells_per_diameter);
  std::printf("solid_fraction,cells_per_diameter,drag_per_length_over_mu_U,permeability_over_a2\n");
  std::printf("%.6g,%.6g,%.8g,%.8g\n", r.solid_fraction, r.cells_per_diameter, r.drag_per_length_over_mu_U,
              r.permeability_over_a2);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
