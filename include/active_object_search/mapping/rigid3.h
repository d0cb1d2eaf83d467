// 3D rigid transforms and points for the mapping core (no ROS types).
#pragma once

#include <array>
#include <cmath>

#include "active_object_search/slam/pose2.h"

namespace aos {
namespace mapping {

struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// p_parent = R p_child + t (row-major R).
struct Rigid3 {
  std::array<double, 9> r{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  std::array<double, 3> t{{0, 0, 0}};

  Point3 apply(const Point3& p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z + t[0],
            r[3] * p.x + r[4] * p.y + r[5] * p.z + t[1],
            r[6] * p.x + r[7] * p.y + r[8] * p.z + t[2]};
  }
  /// Rotation only (directions).
  Point3 rotate(const Point3& p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z, r[3] * p.x + r[4] * p.y + r[5] * p.z,
            r[6] * p.x + r[7] * p.y + r[8] * p.z};
  }
};

/// a * b: b given in a's child frame, expressed in a's parent frame.
inline Rigid3 operator*(const Rigid3& a, const Rigid3& b) {
  Rigid3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c.r[3 * i + j] = a.r[3 * i] * b.r[j] + a.r[3 * i + 1] * b.r[3 + j] + a.r[3 * i + 2] * b.r[6 + j];
  const Point3 t = a.apply({b.t[0], b.t[1], b.t[2]});
  c.t = {t.x, t.y, t.z};
  return c;
}

/// A planar pose as a 3D transform (rotation about z).
inline Rigid3 fromPose2(const slam::Pose2& p) {
  Rigid3 t;
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  t.r = {c, -s, 0, s, c, 0, 0, 0, 1};
  t.t = {p.x, p.y, 0.0};
  return t;
}

/// From a unit quaternion (x, y, z, w) and a translation.
inline Rigid3 fromQuaternion(double qx, double qy, double qz, double qw, double tx, double ty,
                             double tz) {
  Rigid3 t;
  t.r = {1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
         2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
         2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)};
  t.t = {tx, ty, tz};
  return t;
}

inline bool finite(const Point3& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

}  // namespace mapping
}  // namespace aos
