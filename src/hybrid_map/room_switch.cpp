#include "active_object_search/hybrid_map/room_switch.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "active_object_search/hybrid_map/room_transform.h"

namespace aos {
namespace hybrid_map {

using slam::Pose2;

bool doorwayPassed(const Pose2& robot, const Pose2& doorway, const MapSwitchOptions& options) {
  const Pose2 r = slam::relative(doorway, robot);
  return r.x > options.beyond_threshold && std::hypot(r.x, r.y) < options.max_distance;
}

std::optional<SwitchPlan> planRoomSwitch(const TopologicalMap& map, const Pose2& best_pose,
                                         const Pose2& map_to_odom,
                                         const MapSwitchOptions& options) {
  const int current = map.currentRoom();
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int d : map.room(current).doorways) {
    const Pose2 door = map.poseIn(d, current);
    if (!doorwayPassed(best_pose, door, options)) continue;
    const double dist = std::hypot(best_pose.x - door.x, best_pose.y - door.y);
    if (dist < best_distance) {
      best_distance = dist;
      best = d;
    }
  }
  if (best < 0) return std::nullopt;
  SwitchPlan plan;
  plan.doorway = best;
  plan.old_room = current;
  plan.new_room = map.otherRoom(best, current);
  plan.fresh_filter = !map.room(plan.new_room).visited;
  plan.old_to_new = doorwayTransform(map.poseIn(best, current), map.poseIn(best, plan.new_room));
  plan.new_pose = poseInNewRoom(best_pose, map.poseIn(best, current),
                                map.poseIn(best, plan.new_room));
  plan.new_map_to_odom = slam::compose(plan.old_to_new, map_to_odom);
  return plan;
}

void applyRoomSwitch(TopologicalMap& map, const SwitchPlan& plan) {
  if (map.currentRoom() != plan.old_room)
    throw std::logic_error("applyRoomSwitch: plan leaves room " +
                           std::to_string(plan.old_room) + " but the current room is " +
                           std::to_string(map.currentRoom()));
  map.setCurrentRoom(plan.new_room);
}

}  // namespace hybrid_map
}  // namespace aos
