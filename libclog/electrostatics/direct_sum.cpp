#include "clog/electrostatics/direct_sum.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "clog/core/error.hpp"
#include "clog/core/parallel.hpp"
#include "clog/core/units.hpp"
#include "p2p_kernel.hpp"

namespace clog::electrostatics {

DirectSum::DirectSum(double permittivity)
    : coulomb_constant_(1.0 / (4.0 * units::pi * permittivity)) {
  require_positive("DirectSum", "permittivity", permittivity);
}

void DirectSum::compute(const ChargeSet& c, std::span<Vec3> field, std::span<double> potential) {
  check_charge_set("DirectSum::compute", c, field, potential);
  const std::size_t n = c.position.size();
  const bool spheres = !c.radius.empty();
  if (soa_.size() < 9 * n) soa_.resize(9 * n);
  double* x = soa_.data();
  double *y = x + n, *z = y + n, *q = z + n, *r = q + n, *ex = r + n, *ey = ex + n, *ez = ey + n,
         *phi = ez + n;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = c.position[i][0], y[i] = c.position[i][1], z[i] = c.position[i][2];
    q[i] = c.charge[i];
    r[i] = spheres ? c.radius[i] : 0.0;
  }
  std::fill(ex, ex + 4 * n, 0.0);
  const detail::SourceArrays sources{x, y, z, q, spheres ? r : nullptr};
  // Blocks of 32 targets against all sources (Eq. 9); each block writes only its own sums.
  constexpr std::size_t block = 32;
  const std::size_t blocks = (n + block - 1) / block;
  parallel_for(blocks, 2, [&](std::size_t b) {
    const std::size_t i0 = b * block, nt = std::min(block, n - i0);
    const detail::TargetArrays targets{x + i0, y + i0, z + i0, spheres ? r + i0 : nullptr,
                                       ex + i0, ey + i0, ez + i0, potential.empty() ? nullptr : phi + i0};
    detail::p2p(targets, nt, sources, n, std::ptrdiff_t(i0));
  });
  const double k = coulomb_constant_;
  for (std::size_t i = 0; i < n; ++i) field[i] = k * Vec3(ex[i], ey[i], ez[i]);
  if (!potential.empty())
    for (std::size_t i = 0; i < n; ++i) potential[i] = k * phi[i];
}

}  // namespace clog::electrostatics
