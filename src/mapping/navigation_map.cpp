#include "active_object_search/mapping/navigation_map.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aos {
namespace mapping {

slam::TernaryMap projectDown(const slam::TernaryMap& slam_map, const OctoMapper& octo,
                             double robot_height) {
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> boxes;
  octo.forEachOccupiedLeaf(robot_height, [&](double x, double y, double, double size, double) {
    boxes.push_back({x - 0.5 * size, y - 0.5 * size, x + 0.5 * size, y + 0.5 * size});
  });
  const double res = slam_map.resolution > 0.0 ? slam_map.resolution : 0.05;
  const double eps = 1e-6;
  // cell range [ix0, ix1] x [iy0, iy1] (global cell indices, cell i spans [i, i+1) * res)
  auto cellRange = [&](const Box& b, long* ix0, long* iy0, long* ix1, long* iy1) {
    *ix0 = static_cast<long>(std::floor(b.x0 / res + eps));
    *iy0 = static_cast<long>(std::floor(b.y0 / res + eps));
    *ix1 = static_cast<long>(std::ceil(b.x1 / res - eps)) - 1;
    *iy1 = static_cast<long>(std::ceil(b.y1 / res - eps)) - 1;
  };
  long gx0, gy0, gx1, gy1;  // global cell bounds of the result
  if (slam_map.width > 0 && slam_map.height > 0) {
    gx0 = std::lround(slam_map.origin_x / res);
    gy0 = std::lround(slam_map.origin_y / res);
    gx1 = gx0 + slam_map.width - 1;
    gy1 = gy0 + slam_map.height - 1;
  } else if (!boxes.empty()) {
    cellRange(boxes[0], &gx0, &gy0, &gx1, &gy1);
  } else {
    return slam_map;
  }
  for (const Box& b : boxes) {
    long x0, y0, x1, y1;
    cellRange(b, &x0, &y0, &x1, &y1);
    gx0 = std::min(gx0, x0);
    gy0 = std::min(gy0, y0);
    gx1 = std::max(gx1, x1);
    gy1 = std::max(gy1, y1);
  }
  slam::TernaryMap out;
  out.resolution = res;
  out.width = static_cast<int>(gx1 - gx0 + 1);
  out.height = static_cast<int>(gy1 - gy0 + 1);
  out.origin_x = gx0 * res;
  out.origin_y = gy0 * res;
  out.data.assign(static_cast<std::size_t>(out.width) * out.height, -1);
  if (slam_map.width > 0) {
    const long ox = std::lround(slam_map.origin_x / res) - gx0;
    const long oy = std::lround(slam_map.origin_y / res) - gy0;
    for (int r = 0; r < slam_map.height; ++r)
      std::copy_n(slam_map.data.begin() + static_cast<long>(r) * slam_map.width, slam_map.width,
                  out.data.begin() + (r + oy) * out.width + ox);
  }
  for (const Box& b : boxes) {
    long x0, y0, x1, y1;
    cellRange(b, &x0, &y0, &x1, &y1);
    for (long iy = y0; iy <= y1; ++iy)
      for (long ix = x0; ix <= x1; ++ix)
        out.data[static_cast<std::size_t>((iy - gy0) * out.width + (ix - gx0))] = 100;
  }
  return out;
}

}  // namespace mapping
}  // namespace aos
