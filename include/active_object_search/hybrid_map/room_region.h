// Which cells of a room's maps belong to the room (thesis 5.5.5 post-processing: cells
// never seen and cells behind doorways are outside it; 5.5.6 "space behind doorways is
// ignored"). The maps of a room also hold space of the neighbouring rooms, seen through
// the doorways and needed for safe navigation through them.
#pragma once

#include <cstdint>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/room_snapshot.h"

namespace aos {
namespace hybrid_map {

/// A mask over the navigation grid of the snapshot (same width, height, geometry).
struct RoomRegion {
  int width = 0, height = 0;
  std::vector<std::uint8_t> in_room;  ///< 1: the cell belongs to the room
  std::size_t num_cells = 0;
  std::size_t num_free = 0;       ///< in-room cells free in the navigation map
  std::size_t num_occupied = 0;   ///< in-room cells occupied in the navigation map
  bool seeded = false;            ///< false: no seed cell found, the region is empty
};

/// 1 where the LIDAR or the camera saw the cell (an empty lidar_seen counts every known
/// navigation cell as LIDAR-seen). Throws std::invalid_argument on masks of a wrong size.
std::vector<std::uint8_t> seenMask(const RoomSnapshot& room);

/// The room: a 4-connected flood fill over seen, not occupied cells, started inside the
/// room (in front of each doorway, doorway_seed_offset inside, and at the robot pose unless
/// it stands beyond a doorway), that may not cross a virtual wall of
/// +-doorway_block_half_width across each doorway; plus the occupied cells (walls,
/// furniture) reachable from it through occupied cells within room_occupied_margin.
RoomRegion computeRoomRegion(const RoomSnapshot& room, const ObjectProbabilityOptions& options);

}  // namespace hybrid_map
}  // namespace aos
