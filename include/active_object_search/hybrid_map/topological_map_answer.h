// The whole answer of the TopologicalMap service (thesis 6.5.2, listing 6.11) from the
// topology and a snapshot per visited room, recomputing only rooms that changed.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_snapshot.h"
#include "active_object_search/hybrid_map/topological_map.h"

namespace aos {
namespace hybrid_map {

struct TopologicalMapAnswer {
  int object_id = -1;
  int current_room = -1;
  std::vector<RoomAttributes> rooms;  ///< index = room id
  /// [s] doorway i -> doorway j through a room both belong to (the fastest if two), 0 on
  /// the diagonal, -1 where they share no room (DoorwayMsg.traverse_times).
  std::vector<std::vector<double>> traverse_times;
  int rooms_recomputed = 0;  ///< rooms whose attributes were computed (not cached)
  /// of those, rooms whose object-independent part (RoomGeometry) was computed too (the
  /// others took it from the cache)
  int geometry_recomputed = 0;
};

/// What a room's answer needs that does not depend on the object, the explored flag or the
/// neighbours (computed once per version of the room's maps and doorways): the room region,
/// the Object-Probability-Map's base (columns, room types with Eq. 5.11, candidates) and
/// the movement times (Dijkstra over the navigation map).
struct RoomGeometry {
  RoomRegion region;
  ObjectProbabilityBase base;
  RoomMovement movement;
};

/// The geometry of a visited room: computeRoomRegion, computeObjectProbabilityBase,
/// computeMovementTimes.
RoomGeometry computeRoomGeometry(const RoomSnapshot& room, const std::vector<RoomDoorway>& doorways,
                                 const ObjectProbabilityOptions& probability_options,
                                 const RoomAttributeOptions& attribute_options);

/// Remembers the attributes of each visited room per object, valid while the room's
/// snapshot revision, its explored flag, its neighbours and its doorway poses are unchanged,
/// and each room's RoomGeometry, valid while its snapshot revision (and the snapshot's
/// grid sizes) and doorway poses are unchanged, whatever the object: a new object, an
/// explored flag or a new neighbour recomputes only the object-dependent part
/// (objectProbabilityMapFromBase and the attributes), a room whose maps changed everything.
class AttributeCache {
 public:
  struct Key {
    std::uint64_t revision = 0;
    int object = -1;
    bool explored = false;
    int adjacent = 0;
    std::vector<double> doorways;  ///< id, x, y, theta per doorway
    bool operator==(const Key& o) const {
      return revision == o.revision && object == o.object && explored == o.explored &&
             adjacent == o.adjacent && doorways == o.doorways;
    }
  };
  const RoomAttributes* find(int room, const Key& key) const;
  void store(int room, const Key& key, const RoomAttributes& attributes);
  /// Room `room`'s geometry for this snapshot and these doorways, computed (and kept, the
  /// previous version of the room dropped) when the cache has none for them.
  std::shared_ptr<const RoomGeometry> geometry(int room, const RoomSnapshot& snapshot,
                                               const std::vector<RoomDoorway>& doorways,
                                               const ObjectProbabilityOptions& probability_options,
                                               const RoomAttributeOptions& attribute_options,
                                               bool* computed = nullptr);
  /// Forgets everything (attributes and geometries).
  void clear() {
    entries_.clear();
    geometries_.clear();
  }
  /// Forgets the attributes only (the geometries stay): the next answer recomputes the
  /// object-dependent part of every room.
  void clearAttributes() { entries_.clear(); }

 private:
  struct GeometryKey {
    std::uint64_t revision = 0;
    std::vector<double> doorways;  ///< id, x, y, theta per doorway
    std::vector<double> shape;     ///< grid sizes and origins of the snapshot (a guard)
    bool operator==(const GeometryKey& o) const {
      return revision == o.revision && doorways == o.doorways && shape == o.shape;
    }
  };
  std::map<std::pair<int, int>, std::pair<Key, RoomAttributes>> entries_;  // (room, object)
  std::map<int, std::pair<GeometryKey, std::shared_ptr<const RoomGeometry>>> geometries_;
};

/// snapshots[room id]: the snapshot of each visited room (nullptr for unvisited rooms; a
/// visited room without one is an error). Throws std::invalid_argument on a bad object id
/// or inconsistent input.
TopologicalMapAnswer answerTopologicalMap(const TopologicalMap& map,
                                          const std::vector<const RoomSnapshot*>& snapshots,
                                          const RoomObjectMatrix& kb_star, int object,
                                          const ObjectProbabilityOptions& probability_options,
                                          const RoomAttributeOptions& attribute_options,
                                          AttributeCache* cache = nullptr);

}  // namespace hybrid_map
}  // namespace aos
