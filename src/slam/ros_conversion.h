// The one boundary between ROS messages and the SLAM core's types (pure functions).
#pragma once

#include <cstddef>
#include <map>
#include <string>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>

#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/scan_matcher.h"

namespace aos {
namespace slam {

/// What happened to the beams of one scan.
struct BeamCounts {
  std::size_t valid = 0;     ///< finite, within [range_min, range_max)
  std::size_t no_return = 0; ///< +inf or >= range_max: no obstacle in range, clears space
  std::size_t dropped = 0;   ///< NaN, -inf, below range_min: no information, ignored
};

/// Converts a LaserScan (thesis 6.2 scan-filter convention): NaN, -inf and readings below
/// range_min carry no information and become NaN (ignored by the core); +inf and readings at
/// or above range_max mean "no obstacle within range" and become `no_return_range` (which
/// the node sets to the usable range, so they clear space without marking a hit).
/// upside_down: the laser is mounted with its z axis down, so beam angles are mirrored.
RangeScan toRangeScan(const sensor_msgs::LaserScan& msg, double no_return_range,
                      bool upside_down, BeamCounts* counts = nullptr);

/// x, y, yaw of a transform (roll and pitch dropped).
Pose2 toPose2(const geometry_msgs::Transform& t);
/// True when the transform turns the z axis downwards (an upside-down laser).
bool isUpsideDown(const geometry_msgs::Transform& t);
geometry_msgs::Transform toTransform(const Pose2& p);

/// nav_msgs/OccupancyGrid of a ternary map (data 0 / 100 / -1, row-major from the origin).
nav_msgs::OccupancyGrid toOccupancyGrid(const TernaryMap& map, const std::string& frame_id,
                                        const ros::Time& stamp);

/// The drop report of a node on /diagnostics (same shape as the Python nodes' DropCounter):
/// one KeyValue per reason with its total since start; WARN naming the reasons that grew
/// since `previous`, else OK.
diagnostic_msgs::DiagnosticStatus dropStatus(const std::string& name,
                                             const std::map<std::string, std::size_t>& totals,
                                             const std::map<std::string, std::size_t>& previous);

}  // namespace slam
}  // namespace aos
