#include "ros_conversion.h"

#include <cmath>
#include <limits>

namespace aos {
namespace slam {

RangeScan toRangeScan(const sensor_msgs::LaserScan& msg, double no_return_range,
                      bool upside_down, BeamCounts* counts) {
  BeamCounts c;
  RangeScan s;
  s.ranges.resize(msg.ranges.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < msg.ranges.size(); ++i) {
    // Mirrored beam order for an upside-down laser: beam i lies at -(angle_min + i inc).
    const float r = msg.ranges[i];
    double out;
    if (std::isnan(r) || r < msg.range_min) {  // also -inf
      out = nan;
      ++c.dropped;
    } else if (r >= msg.range_max) {  // also +inf
      out = no_return_range;
      ++c.no_return;
    } else {
      out = r;
      ++c.valid;
    }
    s.ranges[i] = out;
  }
  s.angle_min = msg.angle_min;
  s.angle_increment = msg.angle_increment;
  if (upside_down) {
    s.angle_min = -msg.angle_min;
    s.angle_increment = -msg.angle_increment;
  }
  if (counts) *counts = c;
  return s;
}

Pose2 toPose2(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {t.translation.x, t.translation.y, yaw};
}

bool isUpsideDown(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  // z component of the rotated z axis: R[2][2] = 1 - 2 (x^2 + y^2)
  return 1.0 - 2.0 * (q.x * q.x + q.y * q.y) < 0.0;
}

geometry_msgs::Transform toTransform(const Pose2& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.translation.z = 0.0;
  t.rotation.x = 0.0;
  t.rotation.y = 0.0;
  t.rotation.z = std::sin(p.theta / 2.0);
  t.rotation.w = std::cos(p.theta / 2.0);
  return t;
}

nav_msgs::OccupancyGrid toOccupancyGrid(const TernaryMap& map, const std::string& frame_id,
                                        const ros::Time& stamp) {
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = frame_id;
  g.header.stamp = stamp;
  g.info.map_load_time = stamp;
  g.info.resolution = static_cast<float>(map.resolution);
  g.info.width = static_cast<std::uint32_t>(map.width);
  g.info.height = static_cast<std::uint32_t>(map.height);
  g.info.origin.position.x = map.origin_x;
  g.info.origin.position.y = map.origin_y;
  g.info.origin.orientation.w = 1.0;
  g.data.assign(map.data.begin(), map.data.end());
  return g;
}

diagnostic_msgs::DiagnosticStatus dropStatus(const std::string& name,
                                             const std::map<std::string, std::size_t>& totals,
                                             const std::map<std::string, std::size_t>& previous) {
  diagnostic_msgs::DiagnosticStatus st;
  st.name = name;
  std::string grown;
  for (const auto& [reason, n] : totals) {
    const auto it = previous.find(reason);
    const std::size_t before = it == previous.end() ? 0 : it->second;
    if (n > before)
      grown += (grown.empty() ? "" : ", ") + reason + " (+" + std::to_string(n - before) + ")";
    diagnostic_msgs::KeyValue kv;
    kv.key = reason;
    kv.value = std::to_string(n);
    st.values.push_back(kv);
  }
  st.level = grown.empty() ? diagnostic_msgs::DiagnosticStatus::OK
                           : diagnostic_msgs::DiagnosticStatus::WARN;
  st.message = grown.empty() ? "ok" : "dropping input: " + grown;
  return st;
}

}  // namespace slam
}  // namespace aos
