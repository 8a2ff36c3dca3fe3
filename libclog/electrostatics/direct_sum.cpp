#include "clog/electrostatics/direct_sum.hpp"

#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"

namespace clog::electrostatics {

DirectSum::DirectSum(double permittivity)
    : coulomb_constant_(1.0 / (4.0 * units::pi * permittivity)) {
  require_positive("DirectSum", "permittivity", permittivity);
}

void DirectSum::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  const std::size_t n = c.position.size();
  if (c.charge.size() != n || (!c.radius.empty() && c.radius.size() != n) || field.size() != n ||
      (!potential.empty() && potential.size() != n))
    throw Error(fmt::format("DirectSum::compute: {} positions but {} charges, {} radii, {} field "
                            "and {} potential entries",
                            n, c.charge.size(), c.radius.size(), field.size(), potential.size()));
  const bool spheres = !c.radius.empty();
  const bool want_potential = !potential.empty();
  const double k = coulomb_constant_;
  // ~20 flops per pair: parallel from a few hundred targets.
  parallel_for(n, 256, [&](std::size_t i) {
    const Vec3 xi = c.position[i];
    double ex = 0, ey = 0, ez = 0, phi = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = xi[0] - c.position[j][0], dy = xi[1] - c.position[j][1],
                   dz = xi[2] - c.position[j][2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double s = spheres ? c.radius[i] + c.radius[j] : 0.0;
      double e_over_r, p;  // E = q e_over_r r_vec, φ = q p
      if (r2 >= s * s && r2 > 0.0) {
        const double inv_r = 1.0 / std::sqrt(r2);
        p = inv_r;
        e_over_r = inv_r * inv_r * inv_r;
      } else if (s > 0.0) {  // inside the uniformly charged sphere of radius s
        const double inv_s3 = 1.0 / (s * s * s);
        e_over_r = inv_s3;
        p = 0.5 * (3.0 * s * s - r2) * inv_s3;
      } else {
        continue;  // coincident point charges
      }
      const double qj = c.charge[j];
      ex += qj * e_over_r * dx;
      ey += qj * e_over_r * dy;
      ez += qj * e_over_r * dz;
      phi += qj * p;
    }
    field[i] = k * Vec3(ex, ey, ez);
    if (want_potential) potential[i] = k * phi;
  });
}

}  // namespace clog::electrostatics
