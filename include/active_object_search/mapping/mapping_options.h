// Options of the semantic room maps (thesis 5.5.1-5.5.4, 6.5.2), one struct per mapper,
// filled by the node from rosparam / YAML and passed into the core.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace aos {
namespace mapping {

constexpr int kObjectClasses = 61;  ///< used COCO classes (data/coco_classes.txt)

/// One value per object class, every entry `v`.
inline std::array<double, kObjectClasses> perClass(double v) {
  std::array<double, kObjectClasses> a;
  a.fill(v);
  return a;
}

/// 3D map (5.5.1, 6.5.2): liboctomap parameters and the cloud preparation.
struct OctoMapperOptions {
  double resolution = 0.1;           ///< [m] voxel edge (mapping.resolution_3d)
  double occupancy_threshold = 0.5;  ///< nodes above it are occupied / projected down
  double ground_margin = 0.05;       ///< [m] points below are ground: clear, never occupy
  double robot_height = 1.1;         ///< [m] points above it only clear; projection limit
  double max_range = 3.5;            ///< [m] rays are cut here (camera range, 5.2)
  double downsample_leaf = 0.1;      ///< [m] voxel grid of the cloud downsampling
  int max_points = 500;              ///< points kept per cloud after downsampling
  double prob_hit = 0.7;             ///< liboctomap sensor model (octomap_server defaults)
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
};

/// Object maps (5.5.2, Eq. 5.3-5.6).
struct ObjectMapperOptions {
  double resolution = 0.1;  ///< [m] voxel edge, the OctoMap's (mapping.resolution_3d)
  double prior = 0.01;      ///< P(O_c^o | occ_c)
  double v_hit = 0.7;       ///< Eq. 5.5
  double v_miss = 0.005;    ///< Eq. 5.5
  /// Detection range per object id [m] (package addition to Eq. 5.5,
  /// config/detection_ranges.yaml): a detection-free sample at distance d from the camera
  /// counts as a miss with weight 1 up to `detection_near`, falling linearly to 0 at
  /// `detection_far` (detectionRangeWeight). +infinity, the default: no attenuation, the
  /// thesis' Eq. 5.5.
  std::array<double, kObjectClasses> detection_near = perClass(std::numeric_limits<double>::infinity());
  std::array<double, kObjectClasses> detection_far = perClass(std::numeric_limits<double>::infinity());
};

/// Checks the detection ranges: each >= 0 (+infinity allowed, NaN not), far >= near;
/// std::invalid_argument naming the object id otherwise.
void validateDetectionRanges(const ObjectMapperOptions& options);

/// Room-type map (5.5.3, Eq. 5.7-5.9, 7.2.2).
struct RoomTypeMapperOptions {
  double resolution = 0.05;   ///< [m] cell edge (mapping.resolution_2d)
  double view_range = 3.5;    ///< [m] cells in the view cone up to this range
  double hfov = 1.0122909661567112;  ///< [rad] horizontal view cone (58 deg, 5.2)
  double cap = 0.8;           ///< saturation of the most likely type (7.2.2)
  double v_eq = 0.4;          ///< diagonal of P(R_c | R_I) (checked against the matrix)
  /// beyond the thesis: an image updates the room types only when at least this share of
  /// its depth samples lies on the room's side of its doorways (0: every image, the thesis)
  double min_room_share = 0.5;
  double doorway_half_width = 0.6;  ///< [m] the opening (mapping.doorway_block_half_width)
};

/// Doorways (5.5.4, 6.5.2).
struct DoorwayMapperOptions {
  double association_distance = 0.5;  ///< [m] farther detections are new doorways
  double orientation_weight = 0.5;    ///< [m/rad] angle difference counted as distance
  int average_window = 10;            ///< poses in the running average
};

struct MappingOptions {
  int particles = 10;
  double resolution_2d = 0.05;
  double occ_thresh_2d = 0.25;  ///< SLAM grid hits/visits above it -> occupied (slam_node's)
  OctoMapperOptions octo;
  ObjectMapperOptions object;
  RoomTypeMapperOptions room_type;
  DoorwayMapperOptions doorway;
};

/// Names accepted by setMappingOption (the keys of config/mapping.yaml's `mapping:` and
/// `mapping_node:` sections that the C++ mapper uses).
const std::vector<std::string>& mappingOptionNames();
/// Sets one option by its YAML name; std::invalid_argument naming it for an unknown name,
/// a non-finite value or a value outside its range.
void setMappingOption(MappingOptions* options, const std::string& name, double value);
/// Checks every field and the relations between them (e.g. clamp_min < clamp_max);
/// std::invalid_argument naming the first bad one.
void validate(const MappingOptions& options);

}  // namespace mapping
}  // namespace aos
