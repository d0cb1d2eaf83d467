// Analytic ray casting in an axis-aligned rectangular room, for the SLAM tests.
#pragma once

#include <cmath>
#include <limits>

#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/scan_matcher.h"

namespace aos {
namespace slam {
namespace testing {

struct Room {
  double x0, y0, x1, y1;  // walls at x = x0, x1 and y = y0, y1
  // An optional pillar (axis-aligned box) that breaks the symmetry of the room.
  double px0 = 0, py0 = 0, px1 = 0, py1 = 0;
  bool pillar = false;
};

/// Distance along the ray from (ox, oy) with direction (c, s) to the axis-aligned box
/// [bx0, bx1] x [by0, by1]; +inf when missed. inside == true: the ray starts inside and
/// exits (room walls); false: the ray enters from outside (pillar).
inline double rayBox(double ox, double oy, double c, double s, double bx0, double by0,
                     double bx1, double by1, bool inside) {
  const double inf = std::numeric_limits<double>::infinity();
  double tmin = -inf, tmax = inf;
  if (std::fabs(c) < 1e-12) {
    if (ox < bx0 || ox > bx1) return inf;
  } else {
    double a = (bx0 - ox) / c, b = (bx1 - ox) / c;
    if (a > b) std::swap(a, b);
    tmin = std::max(tmin, a);
    tmax = std::min(tmax, b);
  }
  if (std::fabs(s) < 1e-12) {
    if (oy < by0 || oy > by1) return inf;
  } else {
    double a = (by0 - oy) / s, b = (by1 - oy) / s;
    if (a > b) std::swap(a, b);
    tmin = std::max(tmin, a);
    tmax = std::min(tmax, b);
  }
  if (tmin > tmax) return inf;
  if (inside) return tmax;
  return tmin > 0 ? tmin : inf;
}

/// A scan of `beams` beams over 180 deg starting at -90 deg, taken from laser pose `lp`.
inline RangeScan castScan(const Room& room, const Pose2& lp, int beams = 181) {
  RangeScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / (beams - 1);
  for (int i = 0; i < beams; ++i) {
    const double a = lp.theta + scan.angle_min + i * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    double r = rayBox(lp.x, lp.y, c, s, room.x0, room.y0, room.x1, room.y1, true);
    if (room.pillar)
      r = std::min(r, rayBox(lp.x, lp.y, c, s, room.px0, room.py0, room.px1, room.py1, false));
    scan.ranges.push_back(r);
  }
  return scan;
}

}  // namespace testing
}  // namespace slam
}  // namespace aos
