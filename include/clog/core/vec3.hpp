#pragma once
/// @file
/// The 3-vector of libclog: Eigen's fixed-size vector (no alignment requirement, so it can live in
/// std::vector and in plain structs).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products, rotations

namespace clog {

using Vec3 = Eigen::Vector3d;

/// Axis indices, so that code reads `x[axis_x]` rather than `x[0]`.
inline constexpr int axis_x = 0;
inline constexpr int axis_y = 1;
inline constexpr int axis_z = 2;

}  // namespace clog
