#include "clog/core/wall.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "clog/core/error.hpp"

namespace clog {

namespace {

Vec3 unit_direction(const char* where, const char* parameter, const Vec3& v) {
  const double n = v.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw_out_of_range(where, fmt::format("|{}|", parameter), n, "a finite, non-zero length");
  return v / n;
}

}  // namespace

// --------------------------------------------------------------------------------------------
PlaneWall::PlaneWall(const Vec3& point, const Vec3& normal)
    : point_(point), normal_(unit_direction("PlaneWall", "normal", normal)) {
  for (int a = 0; a < 3; ++a) require_finite("PlaneWall", "point", point[a]);
}

WallProximity PlaneWall::proximity(const Vec3& x, const Domain&) const {
  // Periodic axes are orthogonal to the normal (check_fits), so images do not change the distance.
  return {(x - point_).dot(normal_), normal_, std::numeric_limits<double>::infinity()};
}

void PlaneWall::check_fits(const Domain& domain) const {
  static constexpr const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (domain.periodic(a) && std::abs(normal_[a]) > 1e-12)
      throw_out_of_range("PlaneWall", fmt::format("normal.{}", names[a]), normal_[a],
                         fmt::format("0: the domain is periodic along {}", names[a]));
}

std::string PlaneWall::describe() const {
  return fmt::format("plane through ({:.4g}, {:.4g}, {:.4g}) m, normal ({:.3g}, {:.3g}, {:.3g})",
                     point_[0], point_[1], point_[2], normal_[0], normal_[1], normal_[2]);
}

// --------------------------------------------------------------------------------------------
CylinderWall::CylinderWall(const Vec3& axis_point, const Vec3& axis_direction, double radius)
    : axis_point_(axis_point),
      axis_(unit_direction("CylinderWall", "axis_direction", axis_direction)),
      radius_(radius) {
  require_positive("CylinderWall", "radius", radius);
  for (int a = 0; a < 3; ++a) require_finite("CylinderWall", "axis_point", axis_point[a]);
  for (int a = 0; a < 3; ++a)  // snap a nearly axis-aligned direction onto the axis
    if (std::abs(std::abs(axis_[a]) - 1.0) < 1e-12) axis_ = Vec3::Unit(a);
}

WallProximity CylinderWall::proximity(const Vec3& x, const Domain& domain) const {
  // Every periodic axis is parallel or perpendicular to the cylinder's axis (check_fits), so the
  // nearest image line is given by the minimum image of the displacement: shifts along a
  // perpendicular periodic axis move the line transversally, shifts along the axis not at all.
  const Vec3 r = radial(domain.displacement(x, axis_point_));
  const double rho = r.norm();
  // On the axis itself every direction is as near; pick one perpendicular to the axis.
  const Vec3 n = rho > 0.0 ? Vec3(r / rho) : Vec3(axis_.unitOrthogonal());
  return {rho - radius_, n, radius_};
}

void CylinderWall::check_fits(const Domain& domain) const {
  static constexpr const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!domain.periodic(a)) continue;
    // An axis oblique to a periodic direction would have images at every distance; refused.
    const double along = std::abs(axis_[a]);
    if (along > 1e-12 && along < 1.0 - 1e-12)
      throw_out_of_range("CylinderWall", fmt::format("axis_direction.{}", names[a]), axis_[a],
                         fmt::format("0 or ±1: the domain is periodic along {}", names[a]));
    // The cylinder must not overlap its own periodic image across a transverse periodic axis.
    if (along < 1e-12 && 2.0 * radius_ > domain.length()[a])
      throw_out_of_range("CylinderWall", "radius", radius_,
                         fmt::format("<= half the periodic length along {} ({} m)", names[a],
                                     0.5 * domain.length()[a]));
  }
}

std::string CylinderWall::describe() const {
  return fmt::format("cylinder r = {:.4g} m, axis through ({:.4g}, {:.4g}, {:.4g}) m along "
                     "({:.3g}, {:.3g}, {:.3g})",
                     radius_, axis_point_[0], axis_point_[1], axis_point_[2], axis_[0], axis_[1],
                     axis_[2]);
}

}  // namespace clog
