#include "active_object_search/hybrid_map/topological_map.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <stdexcept>
#include <string>

namespace aos {
namespace hybrid_map {

using slam::Pose2;

namespace {

void requireFinite(const Pose2& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
    throw std::invalid_argument(std::string("TopologicalMap: ") + what +
                                " pose is not finite");
}

}  // namespace

TopologicalMap::TopologicalMap(const TopologyOptions& options) : options_(options) {
  options_.validate();
  Room start;
  start.id = 0;
  start.visited = true;
  rooms_.push_back(start);
}

const Room& TopologicalMap::room(int id) const {
  if (id < 0 || id >= numRooms())
    throw std::out_of_range("TopologicalMap: room " + std::to_string(id) + " unknown (" +
                            std::to_string(numRooms()) + " rooms)");
  return rooms_[static_cast<std::size_t>(id)];
}

Room& TopologicalMap::mutableRoom(int id) { return const_cast<Room&>(room(id)); }

const Doorway& TopologicalMap::doorway(int id) const {
  if (id < 0 || id >= numDoorways())
    throw std::out_of_range("TopologicalMap: doorway " + std::to_string(id) + " unknown (" +
                            std::to_string(numDoorways()) + " doorways)");
  return doorways_[static_cast<std::size_t>(id)];
}

int TopologicalMap::otherRoom(int doorway_id, int room_id) const {
  const Doorway& d = doorway(doorway_id);
  if (d.room1 == room_id) return d.room2;
  if (d.room2 == room_id) return d.room1;
  throw std::invalid_argument("TopologicalMap: doorway " + std::to_string(doorway_id) +
                              " does not belong to room " + std::to_string(room_id));
}

Pose2 TopologicalMap::poseIn(int doorway_id, int room_id) const {
  const Doorway& d = doorway(doorway_id);
  if (d.room1 == room_id) return d.pose1;
  if (d.room2 == room_id) return d.pose2;
  throw std::invalid_argument("TopologicalMap: doorway " + std::to_string(doorway_id) +
                              " does not belong to room " + std::to_string(room_id));
}

int TopologicalMap::numAdjacentRooms(int room_id) const {
  std::set<int> others;
  for (int d : room(room_id).doorways) others.insert(otherRoom(d, room_id));
  return static_cast<int>(others.size());
}

std::optional<Pose2> TopologicalMap::roomTransform(int from, int to) const {
  room(from);
  room(to);
  // Breadth-first over rooms; each step composes Eq. 5.16 through one doorway.
  std::vector<std::optional<Pose2>> t(rooms_.size());
  t[static_cast<std::size_t>(from)] = Pose2{};
  std::deque<int> queue{from};
  while (!queue.empty()) {
    const int r = queue.front();
    queue.pop_front();
    if (r == to) return t[static_cast<std::size_t>(r)];
    for (int d : rooms_[static_cast<std::size_t>(r)].doorways) {
      const int o = otherRoom(d, r);
      if (t[static_cast<std::size_t>(o)]) continue;
      t[static_cast<std::size_t>(o)] =
          slam::compose(doorwayTransform(poseIn(d, r), poseIn(d, o)),
                        *t[static_cast<std::size_t>(r)]);
      queue.push_back(o);
    }
  }
  return std::nullopt;
}

AddDoorwayResult TopologicalMap::addDoorway(int room_id, const Pose2& pose) {
  room(room_id);
  requireFinite(pose, "new doorway");
  AddDoorwayResult result;
  // Beyond the thesis: does the doorway close a loop? Its flipped pose, carried through
  // the chain of room transforms into another room B, must match a doorway of B that still
  // leads into an unvisited placeholder room.
  int best_doorway = -1, best_room = -1;
  double best_distance = options_.loop_association_distance;
  for (const Room& b : rooms_) {
    if (b.id == room_id || !b.visited) continue;
    const std::optional<Pose2> t = roomTransform(room_id, b.id);
    if (!t) continue;
    const Pose2 expected = slam::compose(*t, flipped(pose));
    for (int d : b.doorways) {
      const int other = otherRoom(d, b.id);
      if (rooms_[static_cast<std::size_t>(other)].visited) continue;
      const Pose2 known = poseIn(d, b.id);
      const double dist = std::hypot(known.x - expected.x, known.y - expected.y);
      const double angle = std::fabs(slam::wrapAngle(known.theta - expected.theta));
      if (dist <= best_distance && angle <= options_.loop_association_angle) {
        best_distance = dist;
        best_doorway = d;
        best_room = b.id;
      }
    }
  }
  if (best_doorway >= 0) {
    // the matched doorway now joins best_room and room_id
    result.doorway = best_doorway;
    result.loop_closed = true;
    result.removed_room = replacePlaceholder(best_doorway, room_id, pose);
    result.loop_room = best_room > result.removed_room ? best_room - 1 : best_room;
    return result;
  }

  Room behind;
  behind.id = numRooms();
  Doorway d;
  d.id = numDoorways();
  d.room1 = room_id;
  d.room2 = behind.id;
  d.pose1 = pose;
  d.pose2 = flipped(pose);  // the new room's frame coincides with room_id's
  behind.doorways.push_back(d.id);
  mutableRoom(room_id).doorways.push_back(d.id);
  rooms_.push_back(behind);
  doorways_.push_back(d);
  result.doorway = d.id;
  result.new_room = behind.id;
  return result;
}

int TopologicalMap::joinKnownRoom(int doorway_id, int known) {
  const Doorway& d = doorway(doorway_id);
  room(known);
  const bool first_visited = room(d.room1).visited;
  const int visited = first_visited ? d.room1 : d.room2;
  const int placeholder = first_visited ? d.room2 : d.room1;
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument("TopologicalMap::joinKnownRoom: doorway " +
                                std::to_string(doorway_id) + " into room " +
                                std::to_string(known) + ": " + why);
  };
  if (!room(visited).visited || room(placeholder).visited)
    bad("the doorway does not lead from a visited room into an unvisited one");
  if (!room(known).visited || known == visited) bad("not another visited room");
  if (room(placeholder).doorways.size() != 1) bad("the unvisited room has other doorways");
  const std::optional<Pose2> t = roomTransform(visited, known);
  if (!t) bad("not connected to the doorway's room");
  return replacePlaceholder(doorway_id, known,
                            slam::compose(*t, flipped(poseIn(doorway_id, visited))));
}

int TopologicalMap::replacePlaceholder(int doorway_id, int room_id, const Pose2& pose) {
  Doorway& d = doorways_[static_cast<std::size_t>(doorway_id)];
  const bool first = !rooms_[static_cast<std::size_t>(d.room1)].visited;
  const int placeholder = first ? d.room1 : d.room2;
  (first ? d.room1 : d.room2) = room_id;
  (first ? d.pose1 : d.pose2) = pose;
  mutableRoom(room_id).doorways.push_back(doorway_id);
  mutableRoom(placeholder).doorways.clear();
  removeRoom(placeholder);
  return placeholder;
}

void TopologicalMap::removeRoom(int id) {
  if (!room(id).doorways.empty())
    throw std::logic_error("TopologicalMap: room " + std::to_string(id) +
                           " still has doorways");
  if (id == current_room_)
    throw std::logic_error("TopologicalMap: cannot remove the current room");
  rooms_.erase(rooms_.begin() + id);
  for (std::size_t i = 0; i < rooms_.size(); ++i) rooms_[i].id = static_cast<int>(i);
  for (Doorway& d : doorways_) {
    if (d.room1 > id) --d.room1;
    if (d.room2 > id) --d.room2;
  }
  if (current_room_ > id) --current_room_;
}

void TopologicalMap::updateDoorwayPose(int doorway_id, int room_id, const Pose2& pose) {
  requireFinite(pose, "refined doorway");
  const int other = otherRoom(doorway_id, room_id);
  Doorway& d = doorways_[static_cast<std::size_t>(doorway_id)];
  (d.room1 == room_id ? d.pose1 : d.pose2) = pose;
  if (!room(other).visited) (d.room1 == other ? d.pose1 : d.pose2) = flipped(pose);
}

void TopologicalMap::setExplored(int room_id, bool explored) {
  mutableRoom(room_id).explored = explored;
}

void TopologicalMap::markVisited(int room_id) { mutableRoom(room_id).visited = true; }

void TopologicalMap::setCurrentRoom(int room_id) {
  room(room_id);
  current_room_ = room_id;
  markVisited(room_id);
}

TopologicalMap TopologicalMap::fromParts(std::vector<Room> rooms, std::vector<Doorway> doorways,
                                         int current_room, const TopologyOptions& options) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("TopologicalMap: inconsistent map: " + what);
  };
  if (rooms.empty()) bad("no rooms");
  const int nr = static_cast<int>(rooms.size()), nd = static_cast<int>(doorways.size());
  for (int i = 0; i < nd; ++i) {
    const Doorway& d = doorways[static_cast<std::size_t>(i)];
    if (d.id != i) bad("doorway " + std::to_string(i) + " has id " + std::to_string(d.id));
    if (d.room1 < 0 || d.room1 >= nr || d.room2 < 0 || d.room2 >= nr || d.room1 == d.room2)
      bad("doorway " + std::to_string(i) + " joins rooms " + std::to_string(d.room1) +
          " and " + std::to_string(d.room2) + " of " + std::to_string(nr));
  }
  std::vector<int> seen(static_cast<std::size_t>(nd), 0);
  for (int i = 0; i < nr; ++i) {
    const Room& r = rooms[static_cast<std::size_t>(i)];
    if (r.id != i) bad("room " + std::to_string(i) + " has id " + std::to_string(r.id));
    for (int d : r.doorways) {
      if (d < 0 || d >= nd) bad("room " + std::to_string(i) + " lists doorway " +
                                std::to_string(d));
      const Doorway& dw = doorways[static_cast<std::size_t>(d)];
      if (dw.room1 != i && dw.room2 != i)
        bad("room " + std::to_string(i) + " lists doorway " + std::to_string(d) +
            " which joins other rooms");
      ++seen[static_cast<std::size_t>(d)];
    }
  }
  for (int i = 0; i < nd; ++i)
    if (seen[static_cast<std::size_t>(i)] != 2)
      bad("doorway " + std::to_string(i) + " is listed by " +
          std::to_string(seen[static_cast<std::size_t>(i)]) + " rooms, expected 2");
  if (current_room < 0 || current_room >= nr)
    bad("current room " + std::to_string(current_room) + " of " + std::to_string(nr));
  TopologicalMap map(options);
  map.rooms_ = std::move(rooms);
  map.doorways_ = std::move(doorways);
  map.current_room_ = current_room;
  return map;
}

}  // namespace hybrid_map
}  // namespace aos
