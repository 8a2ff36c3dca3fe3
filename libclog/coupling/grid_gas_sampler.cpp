#include "clog/coupling/grid_gas_sampler.hpp"

#include <algorithm>
#include <cmath>

namespace clog::coupling {

GridGasSampler::GridGasSampler(const fluid::GasSolver& gas) : gas_(gas) { refresh(); }

void GridGasSampler::refresh() {
  ++refreshes_;
  std::vector<Vec3>& w = cell_vorticity_;
  gas_.cell_vorticity(w);
  for (int a = 0; a < 3; ++a) {
    vorticity_[static_cast<std::size_t>(a)].resize(w.size());
    for (std::size_t c = 0; c < w.size(); ++c) vorticity_[static_cast<std::size_t>(a)][c] = w[c][a];
  }
}

GridGasSampler::Stencil GridGasSampler::stencil(const fluid::Index3& nodes, int shift_axis, const Vec3& x) const {
  const fluid::StaggeredGrid& g = gas_.grid();
  const double inv_h = 1.0 / g.spacing();
  std::size_t lo[3], hi[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double s = (x[a] - g.domain().lo()[a]) * inv_h - 0.5 + (a == shift_axis ? 0.5 : 0.0);
    const int n = nodes[a];
    int i0 = static_cast<int>(std::floor(s));
    t[a] = s - i0;
    if (g.periodic(a)) {  // wrap without a division (x lies within a period or two of the box)
      while (i0 < 0) i0 += n;
      while (i0 >= n) i0 -= n;
      lo[a] = std::size_t(i0);
      hi[a] = i0 + 1 == n ? 0 : std::size_t(i0) + 1;
    } else if (i0 < 0) {
      lo[a] = hi[a] = 0;
    } else if (i0 >= n - 1) {
      lo[a] = hi[a] = std::size_t(n - 1);
    } else {
      lo[a] = std::size_t(i0);
      hi[a] = std::size_t(i0) + 1;
    }
  }
  const std::size_t nx = std::size_t(nodes[0]), nxy = nx * std::size_t(nodes[1]);
  Stencil st;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
    st.index[c] = (dx ? hi[0] : lo[0]) + nx * (dy ? hi[1] : lo[1]) + nxy * (dz ? hi[2] : lo[2]);
    st.weight[c] = (dx ? t[0] : 1 - t[0]) * (dy ? t[1] : 1 - t[1]) * (dz ? t[2] : 1 - t[2]);
  }
  return st;
}

double GridGasSampler::Stencil::apply(std::span<const double> field) const {
  double v = 0.0;
  for (int c = 0; c < 8; ++c) v += weight[c] * field[index[c]];
  return v;
}

double GridGasSampler::interpolate(std::span<const double> field, const fluid::Index3& nodes, int shift_axis,
                                   const Vec3& x) const {
  return stencil(nodes, shift_axis, x).apply(field);
}

// Four stencils per particle: one per velocity component (its own faces) and one of the cell
// centres for the three vorticity components and φ_f.
drag::GasSample GridGasSampler::sample_at(const Vec3& x) const {
  const fluid::StaggeredGrid& g = gas_.grid();
  drag::GasSample s;
  for (int d = 0; d < 3; ++d) s.velocity[d] = interpolate(gas_.velocity()[d], g.faces(d), d, x);
  const Stencil centres = stencil(g.cells(), -1, x);
  for (int d = 0; d < 3; ++d) s.vorticity[d] = centres.apply(vorticity_[static_cast<std::size_t>(d)]);
  // A convex combination of values in (0, 1]; the clamp removes the round-off above 1.
  s.gas_fraction = std::min(1.0, centres.apply(gas_.gas_fraction()));
  return s;
}

}  // namespace clog::coupling
