#pragma once
/// @file
/// Wall geometry that contact laws act on: half-space planes and infinite solid cylinders (the
/// fibers). Geometry only; the forces are in clog::contact.

#include <limits>
#include <string>

#include "clog/core/domain.hpp"
#include "clog/core/vec3.hpp"

namespace clog {

/// The nearest point of a wall's surface as seen from a particle centre.
struct WallProximity {
  double distance;  ///< from the centre to the surface along `normal`, m (< 0: centre inside the solid)
  Vec3 normal;      ///< unit vector from the surface towards the centre
  double surface_radius;  ///< radius of curvature of the surface there, m (inf for a plane)
};

/// A rigid, immobile solid body bounding the particles. Every query honours the domain's
/// periodicity: the distance is to the nearest periodic image of the body.
class Wall {
 public:
  virtual ~Wall() = default;
  /// Nearest surface point of the body (or of its nearest periodic image) to the point x.
  virtual WallProximity proximity(const Vec3& x, const Domain& domain) const = 0;
  /// Checks that the wall is meaningful in this domain (clog::Error otherwise).
  virtual void check_fits(const Domain& domain) const = 0;
  virtual std::string describe() const = 0;
};

/// The half-space (x − point)·normal < 0 is solid; particles live on the side the normal points to.
/// The normal may not have a component along a periodic axis (a plane cannot cross a periodic
/// seam consistently).
class PlaneWall final : public Wall {
 public:
  /// `normal` need not be unit length; clog::Error if it is zero or not finite.
  PlaneWall(const Vec3& point, const Vec3& normal);
  WallProximity proximity(const Vec3& x, const Domain& domain) const override;
  void check_fits(const Domain& domain) const override;
  std::string describe() const override;
  const Vec3& point() const { return point_; }
  const Vec3& normal() const { return normal_; }

 private:
  Vec3 point_, normal_;
};

/// A solid, infinitely long circular cylinder of radius R whose axis passes through `axis_point`
/// along `axis_direction`: the fiber of the paper (Sec. II A). With periodic axes the cylinder has
/// periodic images and the nearest one is returned; each periodic axis must then be parallel or
/// perpendicular to the cylinder (an oblique one would put images at every distance).
class CylinderWall final : public Wall {
 public:
  /// clog::Error if radius <= 0 or the direction is zero or not finite.
  CylinderWall(const Vec3& axis_point, const Vec3& axis_direction, double radius);
  WallProximity proximity(const Vec3& x, const Domain& domain) const override;
  void check_fits(const Domain& domain) const override;
  std::string describe() const override;
  const Vec3& axis_point() const { return axis_point_; }
  const Vec3& axis_direction() const { return axis_; }
  double radius() const { return radius_; }

 private:
  /// The part of a displacement d from the axis point that is perpendicular to the axis.
  Vec3 radial(const Vec3& d) const { return d - axis_ * axis_.dot(d); }
  Vec3 axis_point_, axis_;
  double radius_;
};

}  // namespace clog
