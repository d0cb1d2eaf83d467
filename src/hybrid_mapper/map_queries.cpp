// MapQueries: the two service computations of the hybrid map (thesis 6.5.2, listing 6.11
// and 6.12) on a MapCapture, so they can run on the service thread while mapping goes on.
#include <stdexcept>
#include <string>
#include <utility>

#include "active_object_search/hybrid_map/room_region.h"
#include "active_object_search/hybrid_mapper/hybrid_mapper.h"

namespace aos {
namespace hybrid_mapper {

MapQueries::MapQueries(hybrid_map::RoomObjectMatrix kb_star,
                       const hybrid_map::ObjectProbabilityOptions& probability,
                       const hybrid_map::RoomAttributeOptions& attributes)
    : kb_star_(std::move(kb_star)), probability_(probability), attributes_(attributes) {
  probability_.validate();
  attributes_.validate();
}

hybrid_map::TopologicalMapAnswer MapQueries::topologicalMap(const MapCapture& c) {
  std::vector<const hybrid_map::RoomSnapshot*> snaps;
  snaps.reserve(c.snapshots.size());
  for (const auto& s : c.snapshots) snaps.push_back(s.get());
  return hybrid_map::answerTopologicalMap(c.topology, snaps, kb_star_, c.object_id, probability_,
                                          attributes_, &cache_);
}

hybrid_map::ObjectProbabilityMap MapQueries::objectProbabilityMap(const MapCapture& c,
                                                                  int room) {
  c.topology.room(room);  // std::out_of_range for an unknown room
  const std::size_t i = static_cast<std::size_t>(room);
  if (i >= c.snapshots.size() || !c.snapshots[i])
    throw std::invalid_argument("ObjectProbabilityMap: room " + std::to_string(room) +
                                " was never visited (no maps)");
  const hybrid_map::RoomSnapshot& s = *c.snapshots[i];
  std::vector<hybrid_map::RoomDoorway> doorways;
  for (int d : c.topology.room(room).doorways) doorways.push_back({d, c.topology.poseIn(d, room)});
  const auto geometry = cache_.geometry(room, s, doorways, probability_, attributes_);
  return hybrid_map::objectProbabilityMapFromBase(geometry->base, s, kb_star_, c.object_id,
                                                  probability_);
}

}  // namespace hybrid_mapper
}  // namespace aos
