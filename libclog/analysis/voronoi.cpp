#include "clog/analysis/voronoi.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <voro++/voro++.hh>

#include "clog/core/error.hpp"
#include "clog/core/units.hpp"

namespace clog::analysis {

namespace {

// A fiber image: its axis through `point` along unit `axis`.
struct FiberImage {
  Vec3 point, axis;
  double radius;
};

// Every periodic image of the fibers that can reach into the box (offsets −1, 0, 1 along each
// periodic axis perpendicular to the fiber).
std::vector<FiberImage> fiber_images(const Domain& domain, const VoronoiOptions& o) {
  std::vector<FiberImage> images;
  for (const auto& f : o.fibers) {
    require_positive("voronoi_cell_volumes", "fiber radius", f.radius);
    for (int k = 0; k < 3; ++k) require_finite("voronoi_cell_volumes", "fiber axis_point", f.axis_point[k]);
    const double len = f.axis_direction.norm();
    if (!(len > 0.0) || !std::isfinite(len))
      throw Error("voronoi_cell_volumes: fiber axis_direction must be finite and non-zero");
    const Vec3 a = f.axis_direction / len;
    int range[3];
    for (int k = 0; k < 3; ++k) {
      const bool perpendicular = std::abs(a[k]) < 1e-12;
      const bool parallel = std::abs(std::abs(a[k]) - 1.0) < 1e-12;
      if (domain.periodic(k) && !perpendicular && !parallel)
        throw Error(fmt::format("voronoi_cell_volumes: a fiber is oblique to periodic axis {} "
                                "(valid: parallel or perpendicular)", k));
      range[k] = domain.periodic(k) && perpendicular ? 1 : 0;
    }
    for (int i = -range[0]; i <= range[0]; ++i)
      for (int j = -range[1]; j <= range[1]; ++j)
        for (int k = -range[2]; k <= range[2]; ++k) {
          const Vec3 shift(i * domain.length()[0], j * domain.length()[1], k * domain.length()[2]);
          images.push_back({f.axis_point + shift, a, f.radius});
        }
  }
  return images;
}

// Radial vector from the axis of `f` to the point y.
Vec3 radial(const FiberImage& f, const Vec3& y) {
  const Vec3 d = y - f.point;
  return d - f.axis * f.axis.dot(d);
}

// Largest distance of a vertex of the cell from its particle.
double cell_reach(voro::voronoicell_base& c) {
  std::vector<double> v;
  c.vertices(v);
  double r2 = 0.0;
  for (std::size_t k = 0; k + 2 < v.size(); k += 3)
    r2 = std::max(r2, v[k] * v[k] + v[k + 1] * v[k + 1] + v[k + 2] * v[k + 2]);
  return std::sqrt(r2);
}

// Volume of (cell ∩ fiber) by the midpoint rule on n³ points over the cell's bounding box; `x`
// is the particle centre (the cell's vertices are relative to it).
double volume_inside_fiber(voro::voronoicell_base& c, const Vec3& x, const FiberImage& f, int n) {
  std::vector<double> v, normals;
  std::vector<int> faces;
  c.vertices(v);
  c.normals(normals);
  c.face_vertices(faces);
  // Half-spaces n_f · p <= n_f · v_f of the faces.
  std::vector<Vec3> nrm;
  std::vector<double> off;
  for (std::size_t k = 0, face = 0; k < faces.size(); k += std::size_t(faces[k]) + 1, ++face) {
    const Vec3 nf(normals[3 * face], normals[3 * face + 1], normals[3 * face + 2]);
    if (nf.squaredNorm() < 0.5) continue;  // degenerate face
    const int vi = faces[k + 1];
    nrm.push_back(nf);
    off.push_back(nf.dot(Vec3(v[3 * vi], v[3 * vi + 1], v[3 * vi + 2])));
  }
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t k = 0; k + 2 < v.size(); k += 3) {
    const Vec3 p(v[k], v[k + 1], v[k + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 h = (hi - lo) / n;
  const Vec3 rad0 = radial(f, x);
  const double r2 = f.radius * f.radius;
  long inside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 p = lo + Vec3((i + 0.5) * h[0], (j + 0.5) * h[1], (k + 0.5) * h[2]);
        const Vec3 rp = rad0 + p - f.axis * f.axis.dot(p);
        if (rp.squaredNorm() >= r2) continue;
        bool in_cell = true;
        for (std::size_t q = 0; q < nrm.size() && in_cell; ++q) in_cell = nrm[q].dot(p) <= off[q];
        inside += in_cell;
      }
  return double(inside) * h.prod();
}

// Two centres closer than 1e-9 mean spacings (voro++'s own tolerance is 1e-11 of them) have no
// plane between them: their cells are degenerate (φ_L = inf). Sweep along x after sorting.
void require_distinct_centres(const std::vector<Vec3>& y) {
  constexpr double tolerance = 1e-9;
  std::vector<std::size_t> order(y.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a][0] < y[b][0]; });
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t m = k + 1; m < order.size() && y[order[m]][0] - y[order[k]][0] < tolerance; ++m)
      if ((y[order[m]] - y[order[k]]).norm() < tolerance)
        throw Error(fmt::format("voronoi_cell_volumes: particles {} and {} have the same centre (valid: distinct "
                                "centres)", std::min(order[k], order[m]), std::max(order[k], order[m])));
}

}  // namespace

VoronoiCells voronoi_cells(const Domain& domain, std::span<const Vec3> x, std::span<const double> r,
                           const VoronoiOptions& o) {
  if (x.size() != r.size())
    throw Error(fmt::format("voronoi_cell_volumes: {} radii for {} positions (valid: as many)",
                            r.size(), x.size()));
  if (o.fiber_quadrature < 4)
    throw_out_of_range("voronoi_cell_volumes", "fiber_quadrature", o.fiber_quadrature,
                       "fiber_quadrature >= 4");
  const std::size_t n = x.size();
  VoronoiCells cells{std::vector<double>(n, 0.0), std::vector<unsigned char>(n, 0)};
  if (n == 0) return cells;
  // voro++ works with absolute tolerances (1e-11 on vertex–plane tests, config.hh), so it is given
  // lengths in units of s = (V_box/N)^{1/3} (the mean spacing), measured from the box's lower corner.
  const double s = std::cbrt(domain.volume() / double(n));
  Domain scaled(Vec3::Zero(), domain.length() / s, domain.periodic());
  std::vector<FiberImage> images = fiber_images(domain, o);
  for (auto& f : images) {
    f.point = (f.point - domain.lo()) / s;
    f.radius /= s;
  }
  const Vec3 L = scaled.length();
  std::vector<Vec3> wrapped(n);  // the centres as voro++ gets them

  // Blocks of ~5 particles (voro++'s recommendation), at least one per axis.
  const double per_block = std::cbrt(5.0);
  int blocks[3];
  for (int k = 0; k < 3; ++k) blocks[k] = std::clamp(int(L[k] / per_block), 1, 1000);
  voro::container_poly con(0.0, L[0], 0.0, L[1], 0.0, L[2], blocks[0], blocks[1], blocks[2],
                           domain.periodic(0), domain.periodic(1), domain.periodic(2), 8);
  for (std::size_t i = 0; i < n; ++i) {
    require_positive("voronoi_cell_volumes", "radius", r[i]);
    for (int k = 0; k < 3; ++k) require_finite("voronoi_cell_volumes", "position", x[i][k]);
    if (!domain.contains(x[i]))
      throw Error(fmt::format("voronoi_cell_volumes: particle {} at ({}, {}, {}) is outside the box "
                              "along an open axis", i, x[i][0], x[i][1], x[i][2]));
    Vec3 y = (x[i] - domain.lo()) / s;
    scaled.wrap(y);
    for (const auto& f : images)
      if (radial(f, y).norm() < f.radius)
        throw Error(fmt::format("voronoi_cell_volumes: particle {} has its centre inside a fiber "
                                "(valid: outside every fiber)", i));
    if (!(2.0 * r[i] <= domain.length().minCoeff()))
      throw Error(fmt::format("voronoi_cell_volumes: particle {} has radius {} m (valid: a diameter at most the "
                              "box's shortest edge, {} m)", i, r[i], domain.length().minCoeff()));
    wrapped[i] = y;
    con.put(int(i), y[0], y[1], y[2], r[i] / s);
  }
  require_distinct_centres(wrapped);

  const double s3 = s * s * s;
  voro::c_loop_all loop(con);
  voro::voronoicell_neighbor cell;  // tracks which face is which: voro++ numbers the box faces −1 … −6
  constexpr int fiber_plane = -7;    // the id of the cut through a fiber axis
  std::vector<int> neighbours;
  if (loop.start()) do {
      if (!con.compute_cell(cell, loop)) continue;
      const int id = loop.pid();
      double px, py, pz;
      loop.pos(px, py, pz);
      const Vec3 p(px, py, pz);
      double cut_away = 0.0;
      bool empty = false;
      for (const auto& f : images) {
        const Vec3 rad = radial(f, p);
        const double D = rad.norm();
        if (D - f.radius >= cell_reach(cell)) continue;  // the cell does not reach the fiber
        // Keep the side of the plane through the axis that faces the particle: p·(−n) < D.
        const Vec3 back = -2.0 * rad;
        if (!cell.nplane(back[0], back[1], back[2], fiber_plane)) {  // cannot happen for a centre outside
          empty = true;
          break;
        }
        if (D - f.radius < cell_reach(cell))
          cut_away += volume_inside_fiber(cell, p, f, o.fiber_quadrature);
      }
      cells.volume[std::size_t(id)] = empty ? 0.0 : std::max(cell.volume() - cut_away, 0.0) * s3;
      cell.neighbors(neighbours);
      cells.reaches_box[std::size_t(id)] = !empty && std::any_of(neighbours.begin(), neighbours.end(), [](int j) {
        return j < 0 && j != fiber_plane;  // a box face (periodic axes have none)
      });
    } while (loop.inc());
  return cells;
}

std::vector<double> voronoi_cell_volumes(const Domain& domain, std::span<const Vec3> x,
                                         std::span<const double> r, const VoronoiOptions& o) {
  return voronoi_cells(domain, x, r, o).volume;
}

std::vector<double> local_volume_fraction(std::span<const double> volume, std::span<const double> r) {
  if (volume.size() != r.size())
    throw Error(fmt::format("local_volume_fraction: {} radii for {} cells (valid: as many)", r.size(), volume.size()));
  std::vector<double> phi(volume.size());
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double vp = 4.0 / 3.0 * units::pi * r[i] * r[i] * r[i];
    phi[i] = volume[i] > 0.0 ? vp / volume[i] : INFINITY;
  }
  return phi;
}

std::vector<double> local_volume_fraction(const Domain& domain, std::span<const Vec3> x,
                                          std::span<const double> r, const VoronoiOptions& o) {
  return local_volume_fraction(voronoi_cell_volumes(domain, x, r, o), r);
}

VolumeFractionHistogram volume_fraction_histogram(std::span<const double> phi, double w) {
  if (!(w > 0.0 && w <= 1.0))
    throw_out_of_range("volume_fraction_histogram", "bin_width", w, "0 < bin_width <= 1");
  VolumeFractionHistogram h;
  h.bin_width = w;
  const auto bins = std::size_t(std::ceil(1.0 / w - 1e-9));
  h.counts.assign(bins, 0);
  double sum = 0.0;
  std::size_t finite = 0;
  for (double v : phi) {
    if (!(v >= 0.0))
      throw_out_of_range("volume_fraction_histogram", "phi_local", v, "phi_local >= 0");
    const auto k = std::isfinite(v) ? std::min(std::size_t(v / w), bins - 1) : bins - 1;
    ++h.counts[k];
    if (std::isfinite(v)) sum += v, ++finite;
  }
  h.total = phi.size();
  h.mean = finite ? sum / double(finite) : 0.0;
  return h;
}

}  // namespace clog::analysis
