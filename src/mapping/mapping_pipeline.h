// The one boundary between ROS messages and the mapping core (cartographer_ros'
// sensor_bridge / map_builder_bridge): turns LaserScan, PointCloud2, VisionResult and
// PoseArray messages plus tf into HybridMapper calls (a RoomMapper per room, the topology,
// the room switch; docs/hybrid_mapper.md), counts every bad input by reason, and turns the
// current room's best particle maps, the hybrid-map events and the service answers back
// into messages and files. Used by mapping_node (live,
// 3D mapping in its own thread) and by mapping_offline (a bag, one thread).
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/PoseArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>

#include "active_object_search/DoorwayMsg.h"
#include "active_object_search/ObjectProbabilityMap.h"
#include "active_object_search/RoomTransition.h"
#include "active_object_search/TopologicalMap.h"
#include "active_object_search/VisionResult.h"
#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_mapper/hybrid_mapper.h"
#include "active_object_search/mapping/odometry_guard.h"
#include "active_object_search/mapping/room_mapper.h"
#include "active_object_search/slam/rbpf_slam.h"

namespace aos {
namespace mapping {

/// Everything the node and the offline runner are configured with.
struct MappingNodeOptions {
  std::string base_frame = "base_footprint";
  std::string odom_frame = "odom";
  std::string map_frame = "map";
  std::string room_type_model;            ///< path of room_type_sensor_model.csv
  std::string knowledge_base;             ///< path of data/kb/kb.csv (KB of Eq. 5.1)
  double cloud_interval = 0.4;            ///< [s] clouds closer in time are skipped
  double vision_interval = 0.4;           ///< [s] vision results closer in time are skipped
  double map_update_interval = 1.0;       ///< [s] between /map publications (node)
  double transform_publish_period = 0.05; ///< [s] map -> odom timer (node)
  double tf_delay = 0.05;                 ///< map -> odom stamped this far ahead [s]
  bool max_range_set = false;             ///< maxRange given; else the scan's range_max - 0.01
  /// `odometry_max_speed`, `odometry_max_turn_rate`, `odometry_jump_margin`,
  /// `odometry_jump_angle_margin` of `mapping_node:` (docs/mapping.md "Odometry jumps")
  OdometryGuardOptions odometry_guard;
  MappingOptions mapping;
  slam::SlamOptions slam;
  /// The hybrid map: `map_switch:`, `topology:`, `room_attributes:` and the Object-Probability-Map
  /// keys of `mapping:` (gaussian_sigma, n_v, min_probability_factor,
  /// doorway_block_half_width); object_prior, occupancy_threshold and robot_height follow
  /// MappingOptions when the mapper is built.
  hybrid_map::TopologyOptions topology;
  hybrid_map::MapSwitchOptions map_switch;
  hybrid_map::ObjectProbabilityOptions probability;
  hybrid_map::RoomAttributeOptions attributes;
};

/// Flat `section: {key: value}` YAML (the shape of config/mapping.yaml): comments and
/// blank lines skipped; std::runtime_error naming the file and line otherwise.
std::map<std::string, std::map<std::string, std::string>> readFlatYaml(const std::string& path);

/// Applies the sections `mapping`, `mapping_node`, `mapping_slam`, `map_switch`, `topology`
/// and `room_attributes` of a parsed YAML file: known keys set (std::invalid_argument naming a
/// bad value), the `mapping:` keys the C++ side does not use (Python-side values) ignored,
/// unknown keys in the other sections are errors naming them.
void applyYaml(const std::map<std::string, std::map<std::string, std::string>>& yaml,
               MappingNodeOptions* options);
/// The `detection_ranges:` section of a parsed YAML file (config/detection_ranges.yaml:
/// `class name: {near: N, far: F}` per line, plus `default`) into options->mapping.object,
/// the names resolved through the data/coco_classes.txt at `object_classes`
/// (setDetectionRanges); nothing when the section is absent. std::invalid_argument naming
/// the entry.
void applyDetectionRangesYaml(const std::map<std::string, std::map<std::string, std::string>>& yaml,
                              const std::string& object_classes, MappingNodeOptions* options);
/// Sets one option of the `mapping_node` section (node-level keys and every
/// setMappingOption name); false when the name is not one of them.
bool setNodeOption(MappingNodeOptions* options, const std::string& name, const std::string& value);
/// The `mapping:` keys of config/mapping.yaml that only the Python side uses.
const std::vector<std::string>& ignoredMappingKeys();

/// A cloud after the particle-independent work, waiting for the 3D mapping.
struct CloudJob {
  PreparedCloud cloud;
  double stamp = 0.0;
  slam::Pose2 odometry;
};

class MappingPipeline {
 public:
  explicit MappingPipeline(const MappingNodeOptions& options);

  const MappingNodeOptions& options() const { return options_; }

  /// Each returns true when the message went into the maps; false when it was dropped
  /// (counted by reason, see drops()) or skipped by the interval.
  bool handleScan(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf);
  /// The particle-independent part of a cloud (no lock on the maps): validation, tf,
  /// NaN removal, downsampling, ground split.
  std::optional<CloudJob> prepareCloud(const sensor_msgs::PointCloud2& cloud,
                                       const tf2::BufferCore& tf);
  void integrateCloud(const CloudJob& job);
  bool handleVision(const active_object_search::VisionResult& vision, const tf2::BufferCore& tf);
  bool handleDoorways(const geometry_msgs::PoseArray& doorways, const tf2::BufferCore& tf);

  // ---- the hybrid map (issue 12 items 2 and 6) -------------------------------------------
  /// Room switches since the last call as /mapping/room_transition messages (frame_id =
  /// the map frame, which names the current room's frame after the switch).
  std::vector<active_object_search::RoomTransition> takeRoomTransitions();
  /// New doorways since the last call as /mapping/doorway_found messages: a DoorwayMsg
  /// with room1 = the current room, room2 = the room behind it, both poses
  /// (traverse_times empty).
  std::vector<active_object_search::DoorwayMsg> takeDoorwaysFound();
  int currentRoom() const;   ///< -1 before the first scan
  std::size_t roomSwitches() const;
  /// exploration_finished: false (and a counted `unknown_room` drop) for a room id the
  /// topology does not have or before the first scan.
  bool setExplored(int room);
  /// While true the navigation map carries a virtual wall across every doorway of the
  /// current room (the high-level task is EXPLORE, 6.5.2).
  void setBlockDoorways(bool block);
  bool blockDoorways() const;
  /// The services, answered on a consistent capture taken under the mapping lock and
  /// computed outside it (one answering thread at a time); a rejected response (ok =
  /// false, message) before the first scan, for an unknown object or room, or an
  /// unvisited room. room_id -1 = the current room.
  active_object_search::TopologicalMap::Response answerTopologicalMap(int object_id);
  active_object_search::ObjectProbabilityMap::Response answerObjectProbabilityMap(int room_id,
                                                                                 int object_id);
  /// Forgets the services' per-room attribute cache, so that the next answer recomputes
  /// every room (mapping_offline --hybrid-report times both).
  void clearAnswerCache();
  /// The current room's maps marked changed, as after a mapped scan (HybridMapper::
  /// markChanged): mapping_offline --hybrid-report's "current room changed" calls.
  void markCurrentRoomChanged();
  /// Forgets only the cached attributes (the per-room geometries stay).
  void clearAttributeCache();
  /// Runs `f` on the hybrid mapper under the mapping lock (mapping_offline --hybrid-report's
  /// profile); nothing before the first scan.
  void inspectMapper(const std::function<void(const hybrid_mapper::HybridMapper&)>& f) const;

  /// Counts a drop; returns the new total of that reason.
  std::size_t drop(const std::string& reason, std::size_t n = 1);
  std::map<std::string, std::size_t> drops() const;
  /// Counted, but normal (not a WARN): skipped by interval, NaN points of organized clouds.
  std::map<std::string, std::size_t> infoCounts() const;

  bool initialized() const;
  slam::Pose2 mapToOdom() const;
  /// map -> odom for the tf timer, never waiting on the mapper (a cloud integrated into 30
  /// particles' OctoMaps holds it for up to a second under load, and map -> odom stopped
  /// meanwhile: slam_gmapping #86): the current value when the mapper is free, else the
  /// last one read; nullopt before the first scan initialised it.
  std::optional<slam::Pose2> mapToOdomNonBlocking() const;
  nav_msgs::OccupancyGrid navigationMap(const ros::Time& stamp) const;
  nav_msgs::OccupancyGrid slamMap(const ros::Time& stamp) const;
  /// poses[i] = topological doorway i in the current room's frame (facing out of it);
  /// a NaN pose for a doorway of another room.
  geometry_msgs::PoseArray doorways(const ros::Time& stamp) const;
  /// The output directory of docs/mapping.md (mapping_offline's contract), of the current
  /// room.
  void writeOutputDirectory(const std::string& dir) const;

  // ---- save and restore (issue 12 item 7, docs/hybrid_map.md "Save and restore") --------
  /// ~save: the whole hybrid map into `dir` (hybrid_mapper/map_store.h), atomically, under
  /// the mapping lock; returns a one-line summary. std::runtime_error (the previous
  /// directory kept) before the first scan or when the write fails.
  std::string saveMap(const std::string& dir);
  /// ~load: replaces the whole map by the one saved in `dir`; returns a one-line summary.
  /// hybrid_map::MapFormatError naming the file (the current map kept) for a missing,
  /// partial or corrupt directory; std::runtime_error before the first scan (the SLAM
  /// needs the first scan's geometry: use loadAtFirstScan).
  std::string loadMap(const std::string& dir);
  /// ~load_on_start: `dir` is loaded right after the first scan set the filter up, before
  /// that scan is mapped; a refusal is logged and the node starts a new map.
  void loadAtFirstScan(const std::string& dir);
  std::size_t mapsLoaded() const;

  std::size_t scans() const { return scans_; }
  std::size_t clouds() const { return clouds_; }
  std::size_t visionResults() const { return visions_; }
  std::size_t doorwayMessages() const { return doorway_msgs_; }

 private:
  bool lookup(const tf2::BufferCore& tf, const std::string& target, const std::string& source,
              const ros::Time& stamp, geometry_msgs::TransformStamped* out);
  bool rawOdometryAt(const tf2::BufferCore& tf, const ros::Time& stamp, slam::Pose2* odom);
  /// The odometry the mapper sees (OdometryGuard::at); a message in an odometry jump's
  /// window is dropped (`odometry_jump_window`).
  bool odometryAt(const tf2::BufferCore& tf, const ros::Time& stamp, slam::Pose2* odom);
  /// Feeds `guard` the tf buffer's odometry every OdometryGuard::kSamplePeriod from its
  /// latest reading up to `until` (the last kMaxSampledGap of it): a jump inside a gap
  /// between scans is told by its own step, not hidden in the whole gap's bound.
  void sampleGap(const tf2::BufferCore& tf, double until, OdometryGuard* guard) const;
  bool initialize(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf);
  void info(const std::string& key, std::size_t n = 1);

  MappingNodeOptions options_;
  std::shared_ptr<const RoomTypeSensorModel> model_;
  mutable std::mutex mutex_;  // the mapper and its bookkeeping
  hybrid_map::RoomObjectMatrix kb_;
  std::unique_ptr<hybrid_mapper::HybridMapper> mapper_;
  bool block_doorways_ = false;
  std::size_t switches_ = 0, loops_closed_ = 0;
  std::mutex queries_mutex_;  // the service computations (and their attribute cache)
  std::unique_ptr<hybrid_mapper::MapQueries> queries_;
  std::size_t queries_loops_ = 0;  // HybridMapper::roomsRemoved() when the cache was last valid
  std::string load_at_first_scan_;  // ~load_on_start's directory, until the first scan
  std::size_t maps_loaded_ = 0;
  std::size_t beams_ = 0;
  double angle_min_ = 0.0, angle_increment_ = 0.0, range_max_ = 0.0, no_return_range_ = 0.0;
  bool upside_down_ = false;
  double last_cloud_stamp_ = -1e300, last_vision_stamp_ = -1e300;
  double last_scan_stamp_ = 0.0;  // of the latest scan mapped (scans_ > 0)
  std::size_t scans_ = 0, clouds_ = 0, visions_ = 0, doorway_msgs_ = 0;
  mutable std::mutex drops_mutex_;
  std::map<std::string, std::size_t> drops_, info_;
  friend class MappingPipelineTestPeer;  // the tests hold mutex_ to stand for a busy mapper
  mutable std::mutex tf_cache_mutex_;  // taken after mutex_ (try_lock), never before it
  mutable std::mutex guard_mutex_;     // the odometry guard; after mutex_ / tf_cache_mutex_,
                                       // never before them (tf's own lock is taken under it)
  OdometryGuard guard_;                // every scan's odometry, the jumps' corrections
  mutable std::optional<slam::Pose2> tf_cache_;
};

}  // namespace mapping
}  // namespace aos
