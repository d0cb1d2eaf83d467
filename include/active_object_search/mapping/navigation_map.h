// The navigation map (thesis 5.5.1, figure 5.8): the SLAM grid plus the occupied OctoMap
// nodes below the robot's height projected down, so table tops the LIDAR misses are
// obstacles. Ternary (0 free / 100 occupied / -1 unknown) for the planners.
#pragma once

#include "active_object_search/mapping/octo_mapper.h"
#include "active_object_search/slam/occupancy_map.h"

namespace aos {
namespace mapping {

/// slam_map: the particle's ternary SLAM map; every cell a projected node's footprint
/// overlaps (by more than a rounding margin) becomes 100. The map grows to hold every
/// projected node; cells only the projection reaches are 100, the rest of the growth -1.
slam::TernaryMap projectDown(const slam::TernaryMap& slam_map, const OctoMapper& octo,
                             double robot_height);

}  // namespace mapping
}  // namespace aos
