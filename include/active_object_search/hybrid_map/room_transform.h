// Transforms between the map frames of two rooms joined by a doorway (thesis 5.5.6).
#pragma once

#include "active_object_search/slam/pose2.h"

namespace aos {
namespace hybrid_map {

/// The doorway pose turned by T_flip (180 deg about z): the same doorway facing the other
/// way, i.e. out of the room on its other side.
slam::Pose2 flipped(const slam::Pose2& doorway);

/// Eq. 5.16 as a transform: T = P_D_new T_flip P_D_old^-1, so that a pose p in the old
/// room's frame is T (+) p in the new room's frame. door_old / door_new: the doorway's pose
/// in the old / new room (each facing out of its own room).
slam::Pose2 doorwayTransform(const slam::Pose2& door_old, const slam::Pose2& door_new);

/// Eq. 5.16: P_new = P_D_new T_flip P_D_old^-1 P_old.
slam::Pose2 poseInNewRoom(const slam::Pose2& p_old, const slam::Pose2& door_old,
                          const slam::Pose2& door_new);

}  // namespace hybrid_map
}  // namespace aos
