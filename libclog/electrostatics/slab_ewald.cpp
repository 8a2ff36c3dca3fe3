#include "clog/electrostatics/slab_ewald.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/units.hpp"
#include "clog/electrostatics/ewald.hpp"
#include "clog/electrostatics/particle_mesh_ewald.hpp"

namespace clog::electrostatics {

SlabEwald::SlabEwald(const SlabParams& p) : params_(p) {
  require_finite("SlabEwald", "x_min", p.x_min);
  require_finite("SlabEwald", "x_max", p.x_max);
  if (!(p.x_max > p.x_min))
    throw Error(fmt::format("SlabEwald: x_max = {} must exceed x_min = {}", p.x_max, p.x_min));
  require_positive("SlabEwald", "period_y", p.period_y);
  require_positive("SlabEwald", "period_z", p.period_z);
  require_positive("SlabEwald", "permittivity", p.permittivity);
  require_accuracy("SlabEwald", p.accuracy);
  require_non_negative("SlabEwald", "gap", p.gap);
  const double thickness = p.x_max - p.x_min;
  // The error budget: a third for the images' structure, which decays as e^{−2π g/L} (Arnold,
  // de Joannis & Holm 2002), a third for the 3D solver.
  gap_ = p.gap > 0.0 ? p.gap
                     : std::max(p.period_y, p.period_z) * std::log(3.0 / p.accuracy) / (2.0 * units::pi) +
                           0.25 * thickness;
  box_x_ = thickness + gap_;
  // (floored at the finest request the 3D solvers take: at accuracy < 3e-12 the solver's third of
  // the budget is 1e-12, which Ewald and PME meet with margin)
  EwaldParams e{.box = Vec3(box_x_, p.period_y, p.period_z), .permittivity = p.permittivity,
                .accuracy = std::max(p.accuracy / 3.0, min_accuracy)};
  if (p.mesh) inner_ = std::make_unique<ParticleMeshEwald>(PmeParams{.ewald = e});
  else inner_ = std::make_unique<Ewald>(e);
}

SlabEwald::~SlabEwald() = default;

void SlabEwald::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("SlabEwald::compute", c, field, potential);
  const std::size_t n = c.position.size();
  // x measured from the slab's lower face, the gap split on both sides.
  shifted_.resize(n);
  double Q = 0.0, M = 0.0, S = 0.0;  // Σq, Σ q x, Σ q x²
  const double x0 = params_.x_min - 0.5 * gap_;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = c.position[i][0];
    if (!(x >= params_.x_min && x <= params_.x_max))
      throw Error(fmt::format("SlabEwald: charge {} at x = {} is outside [x_min, x_max] = [{}, {}]",
                              i, x, params_.x_min, params_.x_max));
    shifted_[i] = Vec3(x - x0, c.position[i][1], c.position[i][2]);
    const double q = c.charge[i], u = x - x0;
    Q += q, M += q * u, S += q * u * u;
  }
  potential_.resize(n);
  inner_->compute({shifted_, c.charge, c.radius}, field, potential_);
  // Ballenegger, Arnold & Cerdà (2009): dipole and net-charge correction of the layered sum.
  const double V = box_x_ * params_.period_y * params_.period_z;
  const double k4pi_V = 1.0 / (params_.permittivity * V);  // 4π k / V
  for (std::size_t i = 0; i < n; ++i) {
    const double u = shifted_[i][0];
    field[i][0] -= k4pi_V * (M - Q * u);
    if (!potential.empty())
      potential[i] = potential_[i] + k4pi_V * (M * u - 0.5 * (Q * u * u + S) - Q * box_x_ * box_x_ / 12.0);
  }
}

}  // namespace clog::electrostatics
