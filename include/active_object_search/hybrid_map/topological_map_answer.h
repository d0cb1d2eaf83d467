// The whole answer of the TopologicalMap service (thesis 6.5.2, listing 6.11) from the
// topology and a snapshot per visited room, recomputing only rooms that changed.
#pragma once

#include <cstdint>
#include <map>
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
};

/// Remembers the attributes of each visited room per object, valid while the room's
/// snapshot revision, its explored flag, its neighbours and its doorway poses are unchanged.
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
  void clear() { entries_.clear(); }

 private:
  std::map<std::pair<int, int>, std::pair<Key, RoomAttributes>> entries_;  // (room, object)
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
