// Room switch at a doorway (thesis 5.5.6, 6.5.2 "Map switch"), as pure decisions and data:
// the RoomMapper owner applies the plan to its particle filters.
#pragma once

#include <optional>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/topological_map.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace hybrid_map {

/// 6.5.2: the doorway is passed when the robot, in the doorway's frame, is more than
/// beyond_threshold through it (x > 0.2 m) and less than max_distance from it (< 1 m).
/// Because each room's doorway faces out of that room, a robot just switched into the new
/// room stands at x = -0.2 m there: it must go back 0.4 m before switching back (the
/// hysteresis, both ways).
bool doorwayPassed(const slam::Pose2& robot, const slam::Pose2& doorway,
                   const MapSwitchOptions& options);

/// What the owner of the room mappers does at a switch.
struct SwitchPlan {
  int doorway = -1;     ///< passed doorway (topological id)
  int old_room = -1;
  int new_room = -1;
  /// true: never visited, build a fresh particle filter with every particle at new_pose
  /// and empty maps; false: duplicate the new room's stored best particle (with its maps)
  /// to the particle count and set every copy to new_pose.
  bool fresh_filter = false;
  /// The old room keeps only its best particle (and that particle's maps): always true.
  bool old_room_keep_best_only = true;
  slam::Pose2 old_to_new;   ///< Eq. 5.16 transform, p_new = old_to_new (+) p_old
  slam::Pose2 new_pose;     ///< the old best particle's pose in the new room (Eq. 5.16)
  slam::Pose2 new_map_to_odom;  ///< map -> odom of the new room: old_to_new (+) old map->odom
};

/// Tests every doorway of the current room against the best particle's pose (6.5.2) and,
/// if one is passed (the nearest if several), returns the switch to make.
std::optional<SwitchPlan> planRoomSwitch(const TopologicalMap& map,
                                         const slam::Pose2& best_pose,
                                         const slam::Pose2& map_to_odom,
                                         const MapSwitchOptions& options);

/// Records a switch in the topology: the new room becomes current and visited.
void applyRoomSwitch(TopologicalMap& map, const SwitchPlan& plan);

}  // namespace hybrid_map
}  // namespace aos
