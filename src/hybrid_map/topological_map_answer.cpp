#include "active_object_search/hybrid_map/topological_map_answer.h"

#include <stdexcept>
#include <string>

#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_region.h"

namespace aos {
namespace hybrid_map {

const RoomAttributes* AttributeCache::find(int room, const Key& key) const {
  const auto it = entries_.find({room, key.object});
  if (it == entries_.end() || !(it->second.first == key)) return nullptr;
  return &it->second.second;
}

void AttributeCache::store(int room, const Key& key, const RoomAttributes& attributes) {
  entries_[{room, key.object}] = {key, attributes};
}

RoomGeometry computeRoomGeometry(const RoomSnapshot& room, const std::vector<RoomDoorway>& doorways,
                                 const ObjectProbabilityOptions& probability_options,
                                 const RoomAttributeOptions& attribute_options) {
  RoomGeometry g;
  g.region = computeRoomRegion(room, probability_options);
  g.base = computeObjectProbabilityBase(room, g.region, probability_options);
  g.movement = computeMovementTimes(room, g.region, doorways, attribute_options);
  return g;
}

std::shared_ptr<const RoomGeometry> AttributeCache::geometry(
    int room_id, const RoomSnapshot& room, const std::vector<RoomDoorway>& doorways,
    const ObjectProbabilityOptions& probability_options,
    const RoomAttributeOptions& attribute_options, bool* computed) {
  GeometryKey key;
  key.revision = room.revision;
  for (const RoomDoorway& d : doorways)
    key.doorways.insert(key.doorways.end(), {static_cast<double>(d.id), d.pose.x, d.pose.y, d.pose.theta});
  const slam::TernaryMap& nav = room.navigation;
  const VoxelGridGeometry& v = room.voxels;
  key.shape = {static_cast<double>(nav.width), static_cast<double>(nav.height), nav.resolution,
               nav.origin_x, nav.origin_y, v.resolution, v.origin_x, v.origin_y, v.origin_z,
               static_cast<double>(v.size_x), static_cast<double>(v.size_y),
               static_cast<double>(v.size_z), static_cast<double>(room.occupancy.size()),
               room.robot_pose.x, room.robot_pose.y, room.robot_pose.theta};
  auto it = geometries_.find(room_id);
  if (it != geometries_.end() && it->second.first == key) {
    if (computed) *computed = false;
    return it->second.second;
  }
  auto g = std::make_shared<const RoomGeometry>(
      computeRoomGeometry(room, doorways, probability_options, attribute_options));
  geometries_[room_id] = {std::move(key), g};
  if (computed) *computed = true;
  return g;
}

TopologicalMapAnswer answerTopologicalMap(const TopologicalMap& map,
                                          const std::vector<const RoomSnapshot*>& snapshots,
                                          const RoomObjectMatrix& kb_star, int object,
                                          const ObjectProbabilityOptions& probability_options,
                                          const RoomAttributeOptions& attribute_options,
                                          AttributeCache* cache) {
  if (object < 0 || object >= kNumObjects)
    throw std::invalid_argument("TopologicalMap: object id " + std::to_string(object) +
                                " outside [0, " + std::to_string(kNumObjects) + ")");
  if (snapshots.size() != static_cast<std::size_t>(map.numRooms()))
    throw std::invalid_argument("TopologicalMap: " + std::to_string(snapshots.size()) +
                                " snapshots for " + std::to_string(map.numRooms()) + " rooms");
  TopologicalMapAnswer answer;
  answer.object_id = object;
  answer.current_room = map.currentRoom();
  for (const Room& room : map.rooms()) {
    const int adjacent = map.numAdjacentRooms(room.id);
    const RoomSnapshot* snap = snapshots[static_cast<std::size_t>(room.id)];
    if (!room.visited) {
      answer.rooms.push_back(unvisitedRoomAttributes(room.id, adjacent, room.doorways, kb_star,
                                                     object, attribute_options));
      continue;
    }
    if (!snap)
      throw std::invalid_argument("TopologicalMap: room " + std::to_string(room.id) +
                                  " was visited but has no snapshot");
    std::vector<RoomDoorway> doorways;
    AttributeCache::Key key{snap->revision, object, room.explored, adjacent, {}};
    for (int d : room.doorways) {
      const slam::Pose2 p = map.poseIn(d, room.id);
      doorways.push_back({d, p});
      key.doorways.insert(key.doorways.end(), {static_cast<double>(d), p.x, p.y, p.theta});
    }
    if (cache) {
      if (const RoomAttributes* hit = cache->find(room.id, key)) {
        answer.rooms.push_back(*hit);
        answer.rooms.back().room_id = room.id;
        continue;
      }
    }
    // the object-independent part from the cache while the room's maps are unchanged; the
    // object's map and the attributes from it (the same functions, the same values)
    std::shared_ptr<const RoomGeometry> geometry;
    bool computed = true;
    if (cache)
      geometry = cache->geometry(room.id, *snap, doorways, probability_options, attribute_options, &computed);
    else
      geometry = std::make_shared<const RoomGeometry>(
          computeRoomGeometry(*snap, doorways, probability_options, attribute_options));
    const ObjectProbabilityMap opm =
        objectProbabilityMapFromBase(geometry->base, *snap, kb_star, object, probability_options);
    RoomAttributes a = computeRoomAttributes(opm, geometry->movement, room.id, room.explored,
                                             adjacent, kb_star, object, attribute_options);
    ++answer.rooms_recomputed;
    answer.geometry_recomputed += computed ? 1 : 0;
    if (cache) cache->store(room.id, key, a);
    answer.rooms.push_back(std::move(a));
  }
  const std::size_t nd = static_cast<std::size_t>(map.numDoorways());
  answer.traverse_times.assign(nd, std::vector<double>(nd, -1.0));
  for (std::size_t i = 0; i < nd; ++i) answer.traverse_times[i][i] = 0.0;
  for (const RoomAttributes& a : answer.rooms)
    for (std::size_t i = 0; i < a.doorways.size(); ++i)
      for (std::size_t j = 0; j < a.doorways.size(); ++j) {
        if (i == j) continue;
        double& t = answer.traverse_times[static_cast<std::size_t>(a.doorways[i])]
                                         [static_cast<std::size_t>(a.doorways[j])];
        if (t < 0.0 || a.traverse_times[i][j] < t) t = a.traverse_times[i][j];
      }
  return answer;
}

}  // namespace hybrid_map
}  // namespace aos
