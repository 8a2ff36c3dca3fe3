#pragma once
/// @file
/// Local volume fraction by Voronoi tessellation (Sec. III D, Fig. 8): φ_L = V_p / W_i, with W_i
/// the particle's cell in the radical (power) tessellation of voro++, which honours unequal radii.

#include <cstddef>
#include <span>
#include <vector>

#include "clog/core/domain.hpp"
#include "clog/core/vec3.hpp"

namespace clog::analysis {

/// A fiber (solid infinite cylinder) that bounds the cells: the paper's fiber, axis any direction.
struct VoronoiFiber {
  Vec3 axis_point = Vec3::Zero();            ///< a point on the axis, m
  Vec3 axis_direction = Vec3(0.0, 0.0, 1.0);  ///< need not be unit length
  double radius = 0.0;                       ///< m, > 0
};

/// Settings of voronoi_cell_volumes().
struct VoronoiOptions {
  /// Fibers cutting the cells; each periodic axis of the domain must be parallel or perpendicular
  /// to a fiber (as for CylinderWall), and its periodic images are taken into account.
  std::vector<VoronoiFiber> fibers;
  /// Points per axis of the midpoint-rule grid that measures the part of a cell inside a fiber
  /// (>= 4). Error of that part ~ 1/n of it; 32 keeps a touching particle's W within ~1%.
  int fiber_quadrature = 32;
};

/// The cells of the radical Voronoi tessellation: their volumes, and which reach the box.
struct VoronoiCells {
  std::vector<double> volume;  ///< W_i, m³ (as voronoi_cell_volumes)
  /// 1 where the cell has a face on the box along an open axis: the particle is on the free
  /// surface of its deposit and owns the gas out to the box (the inlet or outlet plane of the
  /// paper's scene), so its φ_L describes the void, not the deposit; 0 inside the deposit.
  std::vector<unsigned char> reaches_box;
};

/// The cells of spheres (x_i, r_i) in the domain, with the rules and checks of
/// voronoi_cell_volumes() below.
VoronoiCells voronoi_cells(const Domain& domain, std::span<const Vec3> position, std::span<const double> radius,
                           const VoronoiOptions& options = {});

/// Cell volumes W_i (m³) of the radical Voronoi tessellation of spheres (x_i, r_i) in the domain.
///
/// - Periodic axes of the domain are periodic for the tessellation (voro++ container_poly);
///   along open axes the box faces bound the cells, as walls.
/// - A fiber bounds the cells it meets: the cell of particle i is first cut by the plane through
///   the fiber axis perpendicular to the direction from the axis to x_i (so no cell reaches round
///   the back of a fiber), then the volume of the fiber inside what remains is subtracted
///   (midpoint rule on a fiber_quadrature³ grid over the cell's bounding box). W_i is then the gas
///   volume nearer (in the power distance) to particle i than to any other, on its side of the
///   fiber. Space behind a fiber that no particle faces belongs to no cell.
/// clog::Error when sizes differ, a radius is not positive or exceeds half the box's shortest
/// edge, two centres coincide, a centre lies outside the box along an open axis or inside a
/// fiber, or a fiber is invalid (non-finite, radius not positive, oblique to a periodic axis).
std::vector<double> voronoi_cell_volumes(const Domain& domain, std::span<const Vec3> position,
                                         std::span<const double> radius,
                                         const VoronoiOptions& options = {});

/// φ_L,i = (4/3 π r_i³) / W_i for every particle (Sec. III D), same checks as above. Disjoint
/// spheres always have 0 < φ_L <= 1; overlapping ones may exceed 1, and a sphere swallowed by a
/// larger overlapping one may have an empty power cell (W = 0, φ_L = +inf).
std::vector<double> local_volume_fraction(const Domain& domain, std::span<const Vec3> position,
                                          std::span<const double> radius,
                                          const VoronoiOptions& options = {});

/// φ_L,i = (4/3 π r_i³) / W_i from cell volumes W_i already computed (voronoi_cells().volume);
/// W = 0 gives +inf. clog::Error when the sizes differ.
std::vector<double> local_volume_fraction(std::span<const double> volume, std::span<const double> radius);

/// Distribution of φ_L in bins [k w, (k+1) w), k = 0 … ⌈1/w⌉ − 1 (Fig. 8a: w = 0.1); values >= 1
/// (overlapping spheres, +inf for an empty cell) go to the last bin; the mean is over finite values.
struct VolumeFractionHistogram {
  double bin_width = 0.1;
  std::vector<std::size_t> counts;  ///< particles per bin
  double mean = 0.0;                ///< mean φ_L (the dashed lines of Fig. 8a)
  std::size_t total = 0;
  /// Fraction of the particles in bin k.
  double fraction(std::size_t k) const { return total ? double(counts[k]) / double(total) : 0.0; }
};

/// The histogram of `phi` in bins of `bin_width` (0 < bin_width <= 1) and its mean.
VolumeFractionHistogram volume_fraction_histogram(std::span<const double> phi,
                                                  double bin_width = 0.1);

}  // namespace clog::analysis
