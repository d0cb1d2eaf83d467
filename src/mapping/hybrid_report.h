// The hybrid-map figures of issue 12's "Done when" after a replay (mapping_offline
// --hybrid-report K, mapping_benchmark --tour): room, doorway and switch counts, the two
// services' answer times (wall and thread CPU, K calls each), and a save + load of the
// whole map into a fresh pipeline compared field by field on the TopologicalMap answer.
#pragma once

#include <cstddef>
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
  std::size_t topo_calls = 0, opm_calls = 0;
  /// TopologicalMap with every room recomputed (attribute cache cleared before each call)
  double topo_wall_ms_p95 = 0, topo_cpu_ms_p95 = 0, topo_wall_ms_max = 0;
  double topo_cached_wall_ms_p95 = 0;  ///< the same map asked again: every room cached
  double opm_wall_ms_p95 = 0, opm_cpu_ms_p95 = 0;
  bool save_load_identical = false;
  std::string difference;        ///< why not identical (the first differing field or an error)
  /// `rooms=N doorways=N switches=N topo_srv_ms_p95=X opm_srv_ms_p95=X save_load_identical=B`
  std::string line() const;
  /// the thread-CPU figures, the slowest and the cached TopologicalMap call, the counts
  std::string detailLine() const;
};

/// After a replay into `pipeline`: answers the TopologicalMap `repeats` times with every
/// room recomputed (clearAnswerCache before each) and `repeats` times from the cache, and
/// the ObjectProbabilityMap of `object_id` `repeats` times per visited room, timing each
/// call (wall and this thread's CPU);
/// saves the map into `dir` (saveMap), builds a fresh pipeline of the same options, sets
/// it up with `first_scan` (looked up in `tf`) and loads `dir` into it (loadMap), and
/// compares its TopologicalMap answer with the last one before the save.
/// std::runtime_error when the pipeline has no map.
HybridReport hybridReport(MappingPipeline& pipeline, const sensor_msgs::LaserScan& first_scan,
                          const tf2::BufferCore& tf, const std::string& dir, int object_id,
                          int repeats);

}  // namespace mapping
}  // namespace aos
