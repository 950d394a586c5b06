// Small geometric helpers shared by every core. Value types only; no middleware.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace erc {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// v scaled down to length max_norm if it is longer (eqs. 15-16); zero stays zero.
inline Vec3 clip_norm(const Vec3& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vec3(v / n * max_norm) : v;
}

// Unit vector perpendicular to a planar direction, pointing to its left (x,y) -> (-y,x).
inline Vec3 left_of(const Vec3& dir) { return Vec3(-dir.y(), dir.x(), 0.0); }

}  // namespace erc
