// Path lengths over a room's navigation map (thesis 5.5.7 "Times for movement", here along
// paths instead of straight lines): 8-connected grid Dijkstra over free cells, obstacles
// inflated by the robot radius.
#pragma once

#include <cstdint>
#include <vector>

#include "active_object_search/slam/occupancy_map.h"

namespace aos {
namespace hybrid_map {

struct PathGrid {
  int width = 0, height = 0;
  double resolution = 0.0, origin_x = 0.0, origin_y = 0.0;
  std::vector<std::uint8_t> passable;  ///< 1: free and farther than the radius from obstacles
};

/// Passable = free (0) in `nav` and no occupied (100) cell centre within `robot_radius`;
/// unknown cells are not passable (but not inflated).
PathGrid inflatedFreeSpace(const slam::TernaryMap& nav, double robot_radius);

/// Index of the passable cell nearest to (x, y) within max_radius [m], or -1.
long nearestPassable(const PathGrid& grid, double x, double y, double max_radius);

/// Dijkstra from `source` (a cell index): path length [m] to every cell (steps of one
/// resolution, diagonals sqrt(2) resolutions), +inf where unreachable.
std::vector<double> pathLengths(const PathGrid& grid, long source);

/// The same search, stopped once every cell of `targets` (indexes; -1 and cells off the
/// grid are ignored) is settled: their lengths equal pathLengths' bit for bit (the same
/// search up to that point); other cells may hold an upper bound or +inf.
std::vector<double> pathLengths(const PathGrid& grid, long source, const std::vector<long>& targets);

}  // namespace hybrid_map
}  // namespace aos
