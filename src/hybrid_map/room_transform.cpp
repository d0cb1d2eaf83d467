#include "active_object_search/hybrid_map/room_transform.h"

#include <cmath>

namespace aos {
namespace hybrid_map {

using slam::Pose2;

Pose2 flipped(const Pose2& doorway) {
  return slam::compose(doorway, Pose2{0.0, 0.0, M_PI});
}

// Eq. 5.16 (the transform part): P_D_new T_flip P_D_old^-1.
Pose2 doorwayTransform(const Pose2& door_old, const Pose2& door_new) {
  return slam::compose(flipped(door_new), slam::inverse(door_old));
}

// Eq. 5.16.
Pose2 poseInNewRoom(const Pose2& p_old, const Pose2& door_old, const Pose2& door_new) {
  return slam::compose(doorwayTransform(door_old, door_new), p_old);
}

}  // namespace hybrid_map
}  // namespace aos
