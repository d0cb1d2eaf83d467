// Ternary occupancy map (0 free / 100 occupied / -1 unknown) for nav_msgs/OccupancyGrid and
// PNG export, cut out of a TiledGrid.
#pragma once

#include <cstdint>
#include <vector>

#include "active_object_search/slam/tiled_grid.h"

namespace aos {
namespace slam {

struct TernaryMap {
  int width = 0, height = 0;  ///< cells; row-major, row 0 at origin_y (south)
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0;  ///< world position of cell (0, 0)'s corner
  std::vector<std::int8_t> data;
};

/// Unknown (never visited) -> -1; occupancy hits/visits > occ_thresh -> 100; else 0
/// (slam_gmapping's occ_thresh rule). The map covers the grid's allocated tiles.
TernaryMap toTernaryMap(const TiledGrid& grid, double occ_thresh = 0.25);

}  // namespace slam
}  // namespace aos
