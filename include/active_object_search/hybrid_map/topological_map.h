// The topological map of the hybrid map (thesis 5.5.6): a node per room, an edge per
// doorway holding its pose in the map frames of both rooms. A doorway found in a room
// creates, at once, an unvisited room behind it (so the high-level planner can plan into
// it); beyond the thesis, a doorway that closes a loop is connected to the known room.
#pragma once

#include <optional>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/room_transform.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace hybrid_map {

struct Room {
  int id = -1;
  bool visited = false;    ///< the robot has been inside (it has a RoomMapper)
  bool explored = false;   ///< exploration_finished received (Eq. 5.18, 5.20, 5.22)
  std::vector<int> doorways;  ///< ids of its doorways, in the order they were found
};

struct Doorway {
  int id = -1;
  int room1 = -1;        ///< room the doorway was found in
  int room2 = -1;        ///< room behind it (never -1: an unvisited room is made at once)
  slam::Pose2 pose1;     ///< in room1's frame, facing out of room1
  slam::Pose2 pose2;     ///< in room2's frame, facing out of room2
};

/// What addDoorway did.
struct AddDoorwayResult {
  int doorway = -1;       ///< id of the new doorway
  int new_room = -1;      ///< id of the unvisited room created behind it, -1 on a loop
  bool loop_closed = false;  ///< connected to a known room instead
  int loop_room = -1;     ///< that known room (the one the matched doorway belonged to)
  /// On a loop the placeholder (unvisited) room the matched doorway led to is removed:
  /// its id, else -1. Room ids above it shift down by one (the owner re-indexes).
  int removed_room = -1;
};

class TopologicalMap {
 public:
  /// Starts with room 0, visited, the current room.
  explicit TopologicalMap(const TopologyOptions& options = TopologyOptions());

  /// A new doorway (after the room's data association, 5.5.4) at `pose` in `room`'s frame,
  /// facing out of it. Creates the unvisited room behind it whose frame coincides with
  /// `room`'s (the doorway there is the flipped pose, so Eq. 5.16 is the identity until
  /// the doorway pose is refined), or closes a loop (see AddDoorwayResult). Throws
  /// std::out_of_range for an unknown room, std::invalid_argument for a non-finite pose.
  AddDoorwayResult addDoorway(int room, const slam::Pose2& pose);

  /// Beyond the thesis: the unvisited room behind `doorway` is in fact the visited room
  /// `known` (a loop whose closing doorway `known` never saw; HybridMapper decides it when
  /// the robot passes the doorway and stands where it once stood in `known`). The doorway
  /// is rewired to join its visited room A and `known`, its pose in `known` the flipped
  /// pose in A carried through the chain of room transforms (so Eq. 5.16 through it agrees
  /// with the chain), and the placeholder is removed: its id is returned, and room ids
  /// above it shift down by one. Throws std::invalid_argument unless the doorway leads from
  /// a visited room into an unvisited one and `known` is another visited room connected to
  /// it.
  int joinKnownRoom(int doorway, int known);

  /// The doorway map of `room` refined the pose of `doorway` (running average, 6.5.2).
  /// While the room on the other side is unvisited its pose follows (flipped, same frame).
  void updateDoorwayPose(int doorway, int room, const slam::Pose2& pose);

  void setExplored(int room, bool explored);
  void markVisited(int room);
  void setCurrentRoom(int room);
  int currentRoom() const { return current_room_; }

  int numRooms() const { return static_cast<int>(rooms_.size()); }
  int numDoorways() const { return static_cast<int>(doorways_.size()); }
  const Room& room(int id) const;
  const Doorway& doorway(int id) const;
  const std::vector<Room>& rooms() const { return rooms_; }
  const std::vector<Doorway>& doorways() const { return doorways_; }

  /// The room on the other side of `doorway` seen from `room` (throws if not one of its).
  int otherRoom(int doorway, int room) const;
  /// The doorway's pose in `room`'s frame (facing out of `room`).
  slam::Pose2 poseIn(int doorway, int room) const;
  /// Number of distinct rooms adjacent to `room` (N_r,dis of Eq. 5.20).
  int numAdjacentRooms(int room) const;

  /// Transform T with p_to = T (+) p_from, composed (Eq. 5.16 per doorway) along the
  /// shortest chain of doorways from `from` to `to`; nullopt if not connected.
  std::optional<slam::Pose2> roomTransform(int from, int to) const;

  /// Rebuilds a map from saved parts (map_io); throws std::invalid_argument if they are
  /// inconsistent (ids out of order, doorway rooms out of range, lists that disagree).
  static TopologicalMap fromParts(std::vector<Room> rooms, std::vector<Doorway> doorways,
                                  int current_room, const TopologyOptions& options);

 private:
  void removeRoom(int id);
  /// The unvisited side of `doorway` becomes `room` at `pose` (in its frame); the
  /// placeholder is removed and its id returned (ids above it shift down).
  int replacePlaceholder(int doorway, int room, const slam::Pose2& pose);
  Room& mutableRoom(int id);

  TopologyOptions options_;
  std::vector<Room> rooms_;
  std::vector<Doorway> doorways_;
  int current_room_ = 0;
};

}  // namespace hybrid_map
}  // namespace aos
