// The one boundary between ROS messages and the mapping core (cartographer_ros'
// sensor_bridge / map_builder_bridge): turns LaserScan, PointCloud2, VisionResult and
// PoseArray messages plus tf into RoomMapper calls, counts every bad input by reason, and
// turns the best particle's maps back into messages and files. Used by mapping_node (live,
// 3D mapping in its own thread) and by mapping_offline (a bag, one thread).
#pragma once

#include <cstddef>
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

#include "active_object_search/VisionResult.h"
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
  double cloud_interval = 0.4;            ///< [s] clouds closer in time are skipped
  double vision_interval = 0.4;           ///< [s] vision results closer in time are skipped
  double map_update_interval = 1.0;       ///< [s] between /map publications (node)
  double transform_publish_period = 0.05; ///< [s] map -> odom timer (node)
  double tf_delay = 0.05;                 ///< map -> odom stamped this far ahead [s]
  bool max_range_set = false;             ///< maxRange given; else the scan's range_max - 0.01
  MappingOptions mapping;
  slam::SlamOptions slam;
};

/// Flat `section: {key: value}` YAML (the shape of config/mapping.yaml): comments and
/// blank lines skipped; std::runtime_error naming the file and line otherwise.
std::map<std::string, std::map<std::string, std::string>> readFlatYaml(const std::string& path);

/// Applies the sections `mapping`, `mapping_node` and `mapping_slam` of a parsed YAML file:
/// known keys set (std::invalid_argument naming a bad value), the `mapping:` keys the C++
/// mapper does not use (Python-side values) ignored, unknown keys in `mapping_node` /
/// `mapping_slam` are errors naming them.
void applyYaml(const std::map<std::string, std::map<std::string, std::string>>& yaml,
               MappingNodeOptions* options);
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

  /// Counts a drop; returns the new total of that reason.
  std::size_t drop(const std::string& reason, std::size_t n = 1);
  std::map<std::string, std::size_t> drops() const;
  /// Counted, but normal (not a WARN): skipped by interval, NaN points of organized clouds.
  std::map<std::string, std::size_t> infoCounts() const;

  bool initialized() const;
  slam::Pose2 mapToOdom() const;
  nav_msgs::OccupancyGrid navigationMap(const ros::Time& stamp) const;
  nav_msgs::OccupancyGrid slamMap(const ros::Time& stamp) const;
  geometry_msgs::PoseArray doorways(const ros::Time& stamp) const;
  /// The output directory of docs/mapping.md (mapping_offline's contract).
  void writeOutputDirectory(const std::string& dir) const;

  std::size_t scans() const { return scans_; }
  std::size_t clouds() const { return clouds_; }
  std::size_t visionResults() const { return visions_; }
  std::size_t doorwayMessages() const { return doorway_msgs_; }

 private:
  bool lookup(const tf2::BufferCore& tf, const std::string& target, const std::string& source,
              const ros::Time& stamp, geometry_msgs::TransformStamped* out);
  bool odometryAt(const tf2::BufferCore& tf, const ros::Time& stamp, slam::Pose2* odom);
  bool initialize(const sensor_msgs::LaserScan& scan, const tf2::BufferCore& tf);
  void info(const std::string& key, std::size_t n = 1);

  MappingNodeOptions options_;
  std::shared_ptr<const RoomTypeSensorModel> model_;
  mutable std::mutex mutex_;  // the mapper and its bookkeeping
  std::unique_ptr<RoomMapper> mapper_;
  std::size_t beams_ = 0;
  double angle_min_ = 0.0, angle_increment_ = 0.0, range_max_ = 0.0, no_return_range_ = 0.0;
  bool upside_down_ = false;
  double last_cloud_stamp_ = -1e300, last_vision_stamp_ = -1e300;
  std::size_t scans_ = 0, clouds_ = 0, visions_ = 0, doorway_msgs_ = 0;
  mutable std::mutex drops_mutex_;
  std::map<std::string, std::size_t> drops_, info_;
};

}  // namespace mapping
}  // namespace aos
