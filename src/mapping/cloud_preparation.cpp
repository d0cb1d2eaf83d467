#include "active_object_search/mapping/cloud_preparation.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace aos {
namespace mapping {

std::vector<Point3> voxelDownsample(const std::vector<Point3>& points, double leaf) {
  if (!(leaf > 0.0)) return points;
  struct Acc {
    double x = 0, y = 0, z = 0;
    std::size_t n = 0, order = 0;
  };
  const double inv = 1.0 / leaf;
  std::unordered_map<std::uint64_t, Acc> voxels;
  voxels.reserve(points.size());
  std::vector<std::uint64_t> order;
  for (const Point3& p : points) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x * inv)) & 0x1fffff;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y * inv)) & 0x1fffff;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z * inv)) & 0x1fffff;
    const std::uint64_t key = (static_cast<std::uint64_t>(ix) << 42) |
                              (static_cast<std::uint64_t>(iy) << 21) | static_cast<std::uint64_t>(iz);
    Acc& a = voxels[key];
    if (a.n == 0) order.push_back(key);
    a.x += p.x;
    a.y += p.y;
    a.z += p.z;
    ++a.n;
  }
  std::vector<Point3> out;
  out.reserve(order.size());
  for (std::uint64_t key : order) {
    const Acc& a = voxels[key];
    const double n = static_cast<double>(a.n);
    out.push_back({a.x / n, a.y / n, a.z / n});
  }
  return out;
}

std::vector<Point3> capPoints(const std::vector<Point3>& points, std::size_t max_points) {
  if (points.size() <= max_points) return points;
  std::vector<Point3> out;
  out.reserve(max_points);
  const double step = static_cast<double>(points.size()) / static_cast<double>(max_points);
  for (std::size_t i = 0; i < max_points; ++i)
    out.push_back(points[static_cast<std::size_t>(i * step)]);
  return out;
}

PreparedCloud prepareCloud(const std::vector<Point3>& points, const Rigid3& base_from_camera,
                           const OctoMapperOptions& o) {
  PreparedCloud c;
  c.input_points = points.size();
  c.origin = {base_from_camera.t[0], base_from_camera.t[1], base_from_camera.t[2]};
  std::vector<Point3> base;
  base.reserve(points.size());
  for (const Point3& p : points) {
    if (!finite(p)) {
      ++c.invalid_points;
      continue;
    }
    base.push_back(base_from_camera.apply(p));
  }
  const std::vector<Point3> kept =
      capPoints(voxelDownsample(base, o.downsample_leaf), static_cast<std::size_t>(o.max_points));
  c.kept_points = kept.size();
  for (const Point3& p : kept) {
    if (p.z >= o.ground_margin && p.z <= o.robot_height)
      c.obstacles.push_back(p);
    else
      c.clear_only.push_back(p);
  }
  return c;
}

}  // namespace mapping
}  // namespace aos
