#include "ros_conversion.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace aos {
namespace hybrid_map {
namespace {

std::int16_t toInt16(int v, const char* what) {
  if (v < std::numeric_limits<std::int16_t>::min() || v > std::numeric_limits<std::int16_t>::max())
    throw std::out_of_range(std::string(what) + " " + std::to_string(v) +
                            " does not fit the message's int16");
  return static_cast<std::int16_t>(v);
}

}  // namespace

geometry_msgs::Pose toPoseMsg(const slam::Pose2& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x;
  m.position.y = p.y;
  m.position.z = 0.0;
  m.orientation.z = std::sin(0.5 * p.theta);
  m.orientation.w = std::cos(0.5 * p.theta);
  return m;
}

slam::Pose2 fromPoseMsg(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(n) ||
      n <= 0.0)
    throw std::invalid_argument("pose with a non-finite position or a zero quaternion");
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {p.position.x, p.position.y, slam::wrapAngle(yaw)};
}

geometry_msgs::Transform toTransformMsg(const slam::Pose2& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.translation.z = 0.0;
  t.rotation.z = std::sin(0.5 * p.theta);
  t.rotation.w = std::cos(0.5 * p.theta);
  return t;
}

aos_msgs::RoomMsg toRoomMsg(const RoomAttributes& room) {
  aos_msgs::RoomMsg m;
  m.id = toInt16(room.room_id, "room id");
  m.object_probability = static_cast<float>(room.object_probability);
  for (int d : room.doorways) m.doorways.push_back(toInt16(d, "doorway id"));
  for (double t : room.to_doorway_times) m.to_doorway_times.push_back(static_cast<float>(t));
  m.search_time = static_cast<float>(room.search_time);
  m.expected_search_time = static_cast<float>(room.expected_search_time);
  m.explored = room.explored;
  m.visited = room.visited;
  m.dominant_room_type = toInt16(room.dominant_room_type, "room type");
  for (double p : room.room_type_probabilities)
    m.room_type_probabilities.push_back(static_cast<float>(p));
  return m;
}

aos_msgs::DoorwayMsg toDoorwayMsg(const Doorway& doorway, const std::vector<double>& traverse_row) {
  aos_msgs::DoorwayMsg m;
  m.room1 = toInt16(doorway.room1, "room id");
  m.room2 = toInt16(doorway.room2, "room id");
  m.door1_pose = toPoseMsg(doorway.pose1);
  m.door2_pose = toPoseMsg(doorway.pose2);
  for (double t : traverse_row) m.traverse_times.push_back(static_cast<float>(t));
  return m;
}

aos_msgs::TopologicalMap::Response toTopologicalMapResponse(const TopologicalMap& map,
                                                  const TopologicalMapAnswer& answer) {
  if (answer.rooms.size() != static_cast<std::size_t>(map.numRooms()) ||
      answer.traverse_times.size() != static_cast<std::size_t>(map.numDoorways()))
    throw std::invalid_argument("toTopologicalMapResponse: the answer is for another map");
  aos_msgs::TopologicalMap::Response r;
  r.ok = true;
  r.current_room = toInt16(answer.current_room, "room id");
  for (const RoomAttributes& a : answer.rooms) r.rooms.push_back(toRoomMsg(a));
  for (const Doorway& d : map.doorways())
    r.doorways.push_back(toDoorwayMsg(d, answer.traverse_times[static_cast<std::size_t>(d.id)]));
  return r;
}

aos_msgs::TopologicalMap::Response rejectedTopologicalMap(const std::string& why) {
  aos_msgs::TopologicalMap::Response r;
  r.ok = false;
  r.message = why;
  r.current_room = -1;
  return r;
}

aos_msgs::ObjectProbabilityMap::Response toObjectProbabilityMapResponse(const ObjectProbabilityMap& map,
                                                              const std::string& frame_id) {
  const VoxelGridGeometry& g = map.geometry;
  if (map.data.size() != g.numVoxels() || map.update_counts.size() != g.numVoxels() ||
      map.data_2d.size() != g.numColumns())
    throw std::invalid_argument("toObjectProbabilityMapResponse: arrays do not match the grid");
  aos_msgs::ObjectProbabilityMap::Response r;
  r.ok = true;
  r.frame_id = frame_id;
  r.resolution = static_cast<float>(g.resolution);
  r.origin.x = g.origin_x;
  r.origin.y = g.origin_y;
  r.origin.z = g.origin_z;
  r.size_x = g.size_x;
  r.size_y = g.size_y;
  r.size_z = g.size_z;
  r.data = map.data;
  r.update_counts = map.update_counts;
  r.data_2d = map.data_2d;
  r.info_2d.resolution = static_cast<float>(g.resolution);
  r.info_2d.width = g.size_x;
  r.info_2d.height = g.size_y;
  r.info_2d.origin.position.x = g.origin_x;
  r.info_2d.origin.position.y = g.origin_y;
  r.info_2d.origin.orientation.w = 1.0;
  return r;
}

aos_msgs::ObjectProbabilityMap::Response rejectedObjectProbabilityMap(const std::string& why) {
  aos_msgs::ObjectProbabilityMap::Response r;
  r.ok = false;
  r.message = why;
  return r;
}

aos_msgs::RoomTransition toRoomTransition(const SwitchPlan& plan, const ros::Time& stamp,
                                const std::string& frame_id) {
  aos_msgs::RoomTransition m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.old_room = toInt16(plan.old_room, "room id");
  m.new_room = toInt16(plan.new_room, "room id");
  m.doorway = toInt16(plan.doorway, "doorway id");
  m.old_to_new = toTransformMsg(plan.old_to_new);
  return m;
}

}  // namespace hybrid_map
}  // namespace aos
