// The hybrid-map figures of issue 12's "Done when" after a replay (mapping_offline
// --hybrid-report K, mapping_benchmark --tour): room, doorway and switch counts, the two
// services' answer times (wall and thread CPU, K calls each), and a save + load of the
// whole map into a fresh pipeline compared field by field on the TopologicalMap answer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include "active_object_search/TopologicalMap.h"
#include "mapping_pipeline.h"

namespace aos {
namespace mapping {

/// p-th percentile (0..100) by nearest rank (the smallest value with at least p % of the
/// values at or below it); NaN for no values.
double percentile(std::vector<double> values, double p);

/// The first field where two TopologicalMap answers differ (floats beyond `tolerance`),
/// as a path such as "rooms[1].search_time: 12.5 vs 12.75"; empty when they are equal.
std::string topologicalMapDifference(const active_object_search::TopologicalMap::Response& a,
                                     const active_object_search::TopologicalMap::Response& b,
                                     double tolerance = 1e-9);

struct HybridReport {
  int rooms = 0;                 ///< rooms of the topology (visited or only seen behind a doorway)
  int visited_rooms = 0;
  int doorways = 0;
  std::size_t switches = 0;      ///< room switches of the replay (roomSwitches(), transitions taken)
  std::size_t topo_calls = 0, opm_calls = 0;  ///< TopologicalMap calls per pattern, OPM calls
  /// TopologicalMap answer times [ms] (wall and this thread's CPU, p95 by nearest rank) in
  /// four patterns of `repeats` calls each:
  /// changed: the current room's maps marked changed before each call (as after a mapped
  ///   scan: its snapshot rebuilt and it recomputed, every other room from the cache) - the
  ///   node's pattern after the tour, and the line's topo_srv_ms_p95;
  double topo_wall_ms_p95 = 0, topo_cpu_ms_p95 = 0, topo_wall_ms_max = 0;
  /// cold: every cache cleared before each call (every room recomputed: a new map);
  double topo_cold_wall_ms_p95 = 0, topo_cold_cpu_ms_p95 = 0;
  /// new object: another object each call on unchanged maps (the Object-Maps swapped into
  ///   copies of the snapshots, the object-independent part of every room from the cache);
  double topo_object_wall_ms_p95 = 0, topo_object_cpu_ms_p95 = 0;
  /// cached: the same map and object again.
  double topo_cached_wall_ms_p95 = 0;
  double opm_wall_ms_p95 = 0, opm_cpu_ms_p95 = 0;  ///< ObjectProbabilityMap, caches cleared
  bool save_load_identical = false;
  std::string difference;        ///< why not identical (the first differing field or an error)
  /// `rooms=N doorways=N switches=N topo_srv_ms_p95=X opm_srv_ms_p95=X save_load_identical=B`
  std::string line() const;
  /// the thread-CPU figures, the slowest and the cached TopologicalMap call, the counts
  std::string detailLine() const;
};

/// Where one room's share of a TopologicalMap answer goes (mapping_offline --hybrid-report's
/// `hybrid_profile:` lines): the sizes the stages scale with and the thread-CPU time of
/// each stage, the median of `repeats` runs on the room's cached snapshot.
struct RoomProfile {
  int room = -1;
  std::size_t particles = 0;          ///< the room's filter (1 for a room left behind)
  int nav_width = 0, nav_height = 0;  ///< navigation grid (0.05 m cells)
  std::size_t region_cells = 0;       ///< cells of the room region
  std::uint32_t size_x = 0, size_y = 0, size_z = 0;  ///< 3D grid (0.1 m voxels)
  std::size_t known_voxels = 0, object_voxels = 0, explored_columns = 0, camera_cells = 0;
  int doorways = 0;
  /// objects (of 61) whose snapshot has the report object's 3D grid, so that it is the
  /// same snapshot with another Object-Map (snapshotForObject) and shares its geometry
  int objects_same_grid = 0;
  double snapshot_ms = 0;    ///< makeRoomSnapshot (rebuilt when the room's maps changed)
  double snapshot_object_ms = 0;  ///< snapshotForObject: another object, the maps unchanged
  double region_ms = 0;      ///< computeRoomRegion
  double base_ms = 0;        ///< computeObjectProbabilityBase (Eq. 5.10, 5.11, candidates)
  double estimate_ms = 0;    ///< of which the Eq. 5.11 Gaussian estimate, measured alone
  double movement_ms = 0;    ///< computeMovementTimes (inflation, Dijkstra per doorway)
  double object_ms = 0;      ///< objectProbabilityMapFromBase + computeRoomAttributes: per object
  std::string line() const;
};

/// The profile of every visited room of the pipeline's map (see RoomProfile).
std::vector<RoomProfile> profileRooms(MappingPipeline& pipeline, int object_id, int repeats);

/// The data of the per-room Object-Probability-Map figures (thesis figures 7.16-7.20;
/// mapping_offline --rooms-out DIR, drawn by mapping_eval/opm_figures.py): for every visited
/// room DIR/room_<id>/ with, in the room's own frame, `navigation_map.pgm/.yaml`,
/// `region.npy` (uint8 H x W, 1 = the cell belongs to the room, row 0 = smallest y),
/// `room_type_best.npy` (uint8 H x W: the most likely room type of each camera-seen cell,
/// 255 where the camera never saw it), `opm_<object id>.npy` per object (float32 size_y x
/// size_x: data_2d of the ObjectProbabilityMap answer, row 0 = smallest y) and `room.yaml`
/// (geometry, robot pose, doorways, Eq. 5.10's average room type, and per object P_r, T_r,
/// E_r of the TopologicalMap answer). Returns the rooms written.
int writeRoomFigureData(MappingPipeline& pipeline, const std::string& dir,
                        const std::vector<int>& objects);

/// After a replay into `pipeline`: answers the TopologicalMap `repeats` times in each
/// pattern of HybridReport (cold, changed, new object, cached) and the ObjectProbabilityMap
/// of `object_id` `repeats` times per visited room (caches cleared), timing each call (wall
/// and this thread's CPU);
/// saves the map into `dir` (saveMap), builds a fresh pipeline of the same options, sets
/// it up with `first_scan` (looked up in `tf`) and loads `dir` into it (loadMap), and
/// compares its TopologicalMap answer with the last one before the save.
/// std::runtime_error when the pipeline has no map.
HybridReport hybridReport(MappingPipeline& pipeline, const sensor_msgs::LaserScan& first_scan,
                          const tf2::BufferCore& tf, const std::string& dir, int object_id,
                          int repeats);

}  // namespace mapping
}  // namespace aos
