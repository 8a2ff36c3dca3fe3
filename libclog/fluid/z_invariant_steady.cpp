#include "clog/fluid/z_invariant_steady.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog::fluid {
namespace {

constexpr const char* kWhere = "solve_steady_z_invariant";

/// clog::Error unless the scene of `gas` is invariant along z and the gas is clean: the conditions
/// under which its steady state is the slab's, extruded.
void require_z_invariant_clean_gas(const GasSolver& gas) {
  const StaggeredGrid& g = gas.grid();
  if (!g.periodic(2)) throw Error(fmt::format("{}: the domain must be periodic along z (the slab stands for every layer)", kWhere));
  if (gas.settings().body_force[2] != 0.0)
    throw Error(fmt::format("{}: the body force drives the gas along z ({:g} N/m3); the flow would not be the slab's",
                            kWhere, gas.settings().body_force[2]));
  for (int a = 0; a < 2; ++a)
    for (int s = 0; s < 2; ++s)
      if (!g.periodic(a) && gas.boundaries().at(a, s).velocity[2] != 0.0)
        throw Error(fmt::format("{}: the boundary on side {} of axis {} prescribes a z velocity ({:g} m/s)", kWhere, s,
                                a, gas.boundaries().at(a, s).velocity[2]));
  // The obstacles: the same signed distance in every layer as in layer 0, where the stencils are
  // built (cell centres for the solid cells, face centres for the fixed faces and their cuts).
  const ObstacleSet& obstacles = gas.obstacles();
  if (!obstacles.empty()) {
    const double tolerance = 1e-9 * g.spacing();
    auto require_same_as_layer_0 = [&](const Vec3& x, const Vec3& x0) {
      const double d = obstacles.distance(x), d0 = obstacles.distance(x0);
      if (!(std::abs(d - d0) <= tolerance))
        throw Error(fmt::format("{}: the obstacles are not invariant along z: the distance to their surface is {:g} m "
                                "at ({:g}, {:g}, {:g}) m but {:g} m at z = {:g} m",
                                kWhere, d, x[0], x[1], x[2], d0, x0[2]));
    };
    for (std::size_t c = 0; c < g.cell_count(); ++c) {
      const Index3 C = g.cell_coords(c);
      require_same_as_layer_0(g.cell_center(C), g.cell_center({C[0], C[1], 0}));
    }
    for (int d = 0; d < 3; ++d)
      for (std::size_t f = 0; f < g.face_count(d); ++f) {
        const Index3 F = g.face_coords(d, f);
        require_same_as_layer_0(g.face_center(d, F), g.face_center(d, {F[0], F[1], 0}));
      }
  }
  if (std::any_of(gas.gas_fraction().begin(), gas.gas_fraction().end(), [](double phi) { return phi != 1.0; }))
    throw Error(fmt::format("{}: the gas holds particles (gas fraction below 1); the slab stands for the clean gas only",
                            kWhere));
  for (int d = 0; d < 3; ++d)
    if (std::any_of(gas.interphase_momentum()[d].begin(), gas.interphase_momentum()[d].end(),
                    [](double i) { return i != 0.0; }))
      throw Error(fmt::format("{}: the gas carries interphase momentum I_fp; the slab stands for the clean gas only",
                              kWhere));
}

}  // namespace

SteadyReport solve_steady_z_invariant(GasSolver& gas, const ZInvariantSteadySettings& settings) {
  require_positive(kWhere, "slab_tolerance", settings.slab_tolerance);
  require_positive(kWhere, "tolerance", settings.tolerance);
  require_positive(kWhere, "max_steps", settings.max_steps);
  require_z_invariant_clean_gas(gas);
  const StaggeredGrid& g = gas.grid();
  const Domain& domain = g.domain();
  const double h = g.spacing();
  const Domain slab_domain(domain.lo(), Vec3(domain.hi()[0], domain.hi()[1], domain.lo()[2] + 2 * h),
                           domain.periodic());
  GasSolver slab(slab_domain, gas.properties(), gas.boundaries(), gas.obstacles().walls(), gas.settings());
  const SteadyReport slab_steady = slab.solve_steady(settings.slab_tolerance, settings.max_steps);
  if (!slab_steady.converged)
    throw Error(fmt::format("{}: the gas on the z slab ({}x{}x2 cells) did not reach a steady state: velocity change "
                            "{:.3g} per step after {} steps (slab_tolerance {:g}); raise max_steps",
                            kWhere, g.cells(0), g.cells(1), slab_steady.velocity_change, slab_steady.steps,
                            settings.slab_tolerance));
  // The extrusion: every z layer takes the slab's layer 0; w = 0 (no driving along z).
  const StaggeredGrid& sg = slab.grid();
  for (int d = 0; d < 2; ++d)
    for (std::size_t f = 0; f < g.face_count(d); ++f) {
      const Index3 F = g.face_coords(d, f);
      gas.velocity()[d][f] = slab.velocity()[d][sg.face_index(d, F[0], F[1], 0)];
    }
  std::fill(gas.velocity()[2].begin(), gas.velocity()[2].end(), 0.0);
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    const Index3 C = g.cell_coords(c);
    gas.pressure()[c] = slab.pressure()[sg.cell_index(C[0], C[1], 0)];
  }
  SteadyReport steady = gas.solve_steady(settings.tolerance, settings.max_steps);
  steady.steps += slab_steady.steps;
  return steady;
}

}  // namespace clog::fluid
