// The one boundary between the hybrid-map core's types and the package's ROS interfaces
// (RoomMsg, DoorwayMsg, TopologicalMap, ObjectProbabilityMap, RoomTransition): pure
// functions the mapping node calls to answer its services and announce room switches.
#pragma once

#include <string>
#include <vector>

#include <active_object_search/DoorwayMsg.h>
#include <active_object_search/ObjectProbabilityMap.h>
#include <active_object_search/RoomMsg.h>
#include <active_object_search/RoomTransition.h>
#include <active_object_search/TopologicalMap.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <ros/time.h>

#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_switch.h"
#include "active_object_search/hybrid_map/topological_map.h"
#include "active_object_search/hybrid_map/topological_map_answer.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace hybrid_map {

namespace aos_msgs = ::active_object_search;

/// Planar pose as a geometry_msgs/Pose (z = 0, yaw quaternion).
geometry_msgs::Pose toPoseMsg(const slam::Pose2& p);
/// x, y and yaw of a Pose (roll and pitch dropped); throws std::invalid_argument on a
/// non-finite value or a zero quaternion.
slam::Pose2 fromPoseMsg(const geometry_msgs::Pose& p);
geometry_msgs::Transform toTransformMsg(const slam::Pose2& p);

aos_msgs::RoomMsg toRoomMsg(const RoomAttributes& room);
/// traverse_row: the doorway's row of TopologicalMapAnswer::traverse_times.
aos_msgs::DoorwayMsg toDoorwayMsg(const Doorway& doorway, const std::vector<double>& traverse_row);

/// ok = true; rooms and doorways index-aligned with their ids.
aos_msgs::TopologicalMap::Response toTopologicalMapResponse(const TopologicalMap& map,
                                                  const TopologicalMapAnswer& answer);
aos_msgs::TopologicalMap::Response rejectedTopologicalMap(const std::string& why);

/// ok = true; data and update_counts at x + size_x * (y + size_y * z), data_2d and info_2d
/// the 2D projection (origin at the grid's corner, z = 0).
aos_msgs::ObjectProbabilityMap::Response toObjectProbabilityMapResponse(const ObjectProbabilityMap& map,
                                                              const std::string& frame_id);
aos_msgs::ObjectProbabilityMap::Response rejectedObjectProbabilityMap(const std::string& why);

/// The /mapping/room_transition message of a switch (header.frame_id = the new room's map
/// frame name as the node names it).
aos_msgs::RoomTransition toRoomTransition(const SwitchPlan& plan, const ros::Time& stamp,
                                const std::string& frame_id);

}  // namespace hybrid_map
}  // namespace aos
