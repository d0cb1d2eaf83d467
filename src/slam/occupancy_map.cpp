#include "active_object_search/slam/occupancy_map.h"

namespace aos {
namespace slam {

TernaryMap toTernaryMap(const TiledGrid& grid, double occ_thresh) {
  TernaryMap m;
  m.resolution = grid.resolution();
  CellIndex lo, hi;
  if (!grid.bounds(&lo, &hi)) return m;
  m.width = hi.x - lo.x + 1;
  m.height = hi.y - lo.y + 1;
  m.origin_x = lo.x * m.resolution;
  m.origin_y = lo.y * m.resolution;
  m.data.assign(static_cast<std::size_t>(m.width) * m.height, -1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const double occ = grid.occupancy(lo.x + x, lo.y + y);
      if (occ < 0.0) continue;
      m.data[static_cast<std::size_t>(y) * m.width + x] = occ > occ_thresh ? 100 : 0;
    }
  return m;
}

}  // namespace slam
}  // namespace aos
