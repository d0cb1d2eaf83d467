// What the MappingPipeline gtests share: the shipped options with 2 particles, a planar
// transform and the 301-beam scan of 2 m the hand-made inputs are built from.
#pragma once

#include <string>

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/LaserScan.h>

#include "mapping_pipeline.h"

namespace aos {
namespace mapping {
namespace test_support {

inline const std::string& sourceDir() {
  static const std::string dir = AOS_SOURCE_DIR;
  return dir;
}

/// config/mapping.yaml with the shipped room-type model, 2 particles.
inline MappingNodeOptions twoParticleOptions() {
  MappingNodeOptions o;
  o.room_type_model = sourceDir() + "/data/kb/room_type_sensor_model.csv";
  applyYaml(readFlatYaml(sourceDir() + "/config/mapping.yaml"), &o);
  o.mapping.particles = 2;
  return o;
}

/// parent -> child at (x, y, z), no rotation, at `stamp`.
inline geometry_msgs::TransformStamped planarTransform(const std::string& parent,
                                                       const std::string& child, double x,
                                                       double y, double z, double stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.header.stamp = ros::Time(stamp);
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  t.transform.rotation.w = 1.0;
  return t;
}

/// 301 beams from -1.5 rad every 0.01 rad, all 2 m, in frame "laser".
inline sensor_msgs::LaserScan laserScan(double stamp) {
  sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.header.stamp = ros::Time(stamp);
  s.angle_min = -1.5;
  s.angle_increment = 0.01;
  s.range_min = 0.02;
  s.range_max = 4.0;
  s.ranges.assign(301, 2.0f);
  return s;
}

}  // namespace test_support
}  // namespace mapping
}  // namespace aos
