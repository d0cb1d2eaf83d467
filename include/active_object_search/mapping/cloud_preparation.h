// The particle-independent part of the 3D mapping (6.5.2): drop invalid points, move the
// cloud into the robot frame, downsample it on a voxel grid, and split it into ground
// points (clear only) and points between the ground margin and the robot height.
#pragma once

#include <cstddef>
#include <vector>

#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/mapping/rigid3.h"

namespace aos {
namespace mapping {

struct PreparedCloud {
  Point3 origin;                  ///< sensor origin, robot frame
  std::vector<Point3> obstacles;  ///< ground_margin <= z <= robot_height: mark occupied
  std::vector<Point3> clear_only; ///< below the margin (ground) or above the robot: clear
  std::size_t input_points = 0;   ///< points in the message
  std::size_t invalid_points = 0; ///< NaN / inf (no depth)
  std::size_t kept_points = 0;    ///< after downsampling and the max_points cap
};

/// One point per occupied voxel of edge `leaf` (the centroid of its points), in the order
/// the voxels were first hit; leaf <= 0 keeps every point.
std::vector<Point3> voxelDownsample(const std::vector<Point3>& points, double leaf);

/// Keeps at most max_points, evenly spaced (deterministic stride).
std::vector<Point3> capPoints(const std::vector<Point3>& points, std::size_t max_points);

/// points: camera frame; base_from_camera: the camera mount. Invalid points are counted,
/// the rest transformed, downsampled, capped and split by height (robot frame z).
PreparedCloud prepareCloud(const std::vector<Point3>& points, const Rigid3& base_from_camera,
                           const OctoMapperOptions& options);

}  // namespace mapping
}  // namespace aos
