// Save and restore of the whole hybrid map (issue 12 item 7, beyond the thesis'
// session-only map; 7.3.2 "a later search starts in an explored home"): the topology
// (hybrid_map/map_io.h) and, per visited room, the best particle's maps: the OctoMap as a
// liboctomap .ot file, the navigation and SLAM grids as map_server PGM + YAML, the exact
// SLAM grid, the Object-Maps, the Room-Type-Map and the room state (pose, odometry, doorway
// map) in a small checksummed binary container, and a manifest with the size and checksum
// of every file. The directory is written atomically (a temporary sibling directory,
// fsync, then swapped in); a partial or corrupt directory is refused with MapFormatError
// naming the file, before anything of the current map changes. Layout and formats:
// docs/hybrid_map.md "Save and restore".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "active_object_search/hybrid_map/map_io.h"
#include "active_object_search/hybrid_mapper/hybrid_mapper.h"
#include "active_object_search/mapping/room_mapper.h"
#include "active_object_search/slam/tiled_grid.h"

namespace aos {
namespace hybrid_mapper {

using hybrid_map::MapFormatError;

// ---- the binary container ---------------------------------------------------------------
/// magic "AOSHMAP\0", u32 version 1, u32 length + kind, u64 length + payload, u64 FNV-1a 64
/// of every byte before it; little endian.
std::string encodeContainer(const std::string& kind, const std::string& payload);
/// The payload; MapFormatError naming `name` for a truncated file, trailing bytes, a wrong
/// magic, version or kind, or a checksum that does not match.
std::string decodeContainer(const std::string& bytes, const std::string& kind,
                            const std::string& name);

// ---- one layer each (exact round trips) ---------------------------------------------------
std::string serializeSlamGrid(const slam::TiledGrid& grid);
slam::TiledGrid parseSlamGrid(const std::string& bytes, const std::string& name,
                              double expected_resolution);
std::string serializeObjectMaps(const mapping::ObjectMapper& maps);
/// Into `maps` (fresh, made with the options the file was saved with: resolution and prior
/// are checked).
void parseObjectMaps(const std::string& bytes, const std::string& name, mapping::ObjectMapper* maps);
std::string serializeRoomTypes(const mapping::RoomTypeMapper& map);
void parseRoomTypes(const std::string& bytes, const std::string& name, mapping::RoomTypeMapper* map);
/// liboctomap's full .ot format (AbstractOcTree::write / read).
std::string serializeOctree(const octomap::OcTree& tree);
std::shared_ptr<octomap::OcTree> parseOctree(const std::string& bytes, const std::string& name);

/// The saved state of one room besides its maps.
struct RoomState {
  int room_id = -1;
  slam::Pose2 pose;        ///< best particle, room frame
  slam::Pose2 odometry;    ///< odometry at that pose (the filter's last odometry)
  double stamp = 0.0;      ///< stamp of the best particle's last processed scan
  int doorway_next_id = 0;
  std::vector<mapping::Doorway> doorways;  ///< the best particle's doorway map
};
std::string serializeRoomState(const RoomState& state);
RoomState parseRoomState(const std::string& bytes, const std::string& name);

// ---- one room -----------------------------------------------------------------------------
/// The file names of a room directory, in the order written.
const std::vector<std::string>& roomFileNames();
/// Writes the best particle's maps of `mapper` into the existing directory `dir`.
void writeRoomMaps(const mapping::RoomMapper& mapper, int room_id, const std::string& dir);
/// A RoomMapper built with `options` whose every particle holds the saved maps at the saved
/// pose. MapFormatError naming the file.
std::unique_ptr<mapping::RoomMapper> readRoomMaps(
    const std::string& dir, int room_id, const HybridMapperOptions& options,
    std::shared_ptr<const mapping::RoomTypeSensorModel> model);

// ---- the whole map --------------------------------------------------------------------
/// True when `dir` holds a manifest (a saved map, maybe a broken one).
bool hasSavedMap(const std::string& dir);
/// Writes topology.yaml, room_<id>/ per visited room and manifest.yaml into a temporary
/// sibling of `dir`, fsyncs them, then swaps it in (the previous directory removed only
/// after that). std::runtime_error (the previous directory untouched) when anything fails,
/// or when `dir` exists, is not empty and is no saved map (it is never overwritten).
/// Returns the number of bytes written.
std::size_t saveHybridMap(const HybridMapper& mapper, const std::string& dir);
/// Checks every file against the manifest, reads the topology and every visited room,
/// then HybridMapper::restore. MapFormatError naming the file (the mapper unchanged).
void loadHybridMap(const std::string& dir, HybridMapper* mapper);

}  // namespace hybrid_mapper
}  // namespace aos
