#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ros_conversion.h"

using namespace aos::slam;

TEST(RosConversion, BeamsFollowTheScanFilterConvention) {
  sensor_msgs::LaserScan msg;
  msg.angle_min = -1.0f;
  msg.angle_increment = 0.5f;
  msg.range_min = 0.1f;
  msg.range_max = 5.0f;
  const float inf = std::numeric_limits<float>::infinity();
  msg.ranges = {1.5f, std::nanf(""), inf, -inf, 0.05f, 5.0f, 7.0f};
  BeamCounts c;
  const RangeScan s = toRangeScan(msg, 4.0, false, &c);
  ASSERT_EQ(s.ranges.size(), 7u);
  EXPECT_DOUBLE_EQ(s.ranges[0], 1.5);
  EXPECT_TRUE(std::isnan(s.ranges[1]));  // NaN: no information
  EXPECT_DOUBLE_EQ(s.ranges[2], 4.0);    // +inf: no obstacle in range -> clear to 4 m
  EXPECT_TRUE(std::isnan(s.ranges[3]));  // -inf: too close, no information
  EXPECT_TRUE(std::isnan(s.ranges[4]));  // below range_min
  EXPECT_DOUBLE_EQ(s.ranges[5], 4.0);    // at range_max: no return
  EXPECT_DOUBLE_EQ(s.ranges[6], 4.0);
  EXPECT_EQ(c.valid, 1u);
  EXPECT_EQ(c.no_return, 3u);
  EXPECT_EQ(c.dropped, 3u);
  EXPECT_DOUBLE_EQ(s.angle_min, -1.0);
  EXPECT_DOUBLE_EQ(s.angle_increment, 0.5);
  const RangeScan flipped = toRangeScan(msg, 4.0, true);
  EXPECT_DOUBLE_EQ(flipped.angle_min, 1.0);  // beam i at -(angle_min + i inc)
  EXPECT_DOUBLE_EQ(flipped.angle_increment, -0.5);
}

TEST(RosConversion, TransformRoundTripAndUpsideDown) {
  const geometry_msgs::Transform t = toTransform({1.0, -2.0, 2.5});
  const Pose2 p = toPose2(t);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, -2.0, 1e-12);
  EXPECT_NEAR(p.theta, 2.5, 1e-12);
  EXPECT_FALSE(isUpsideDown(t));
  geometry_msgs::Transform flipped;  // roll = pi: quaternion (1, 0, 0, 0)
  flipped.rotation.x = 1.0;
  flipped.rotation.w = 0.0;
  EXPECT_TRUE(isUpsideDown(flipped));
  // yaw of 90 deg about z: q = (0, 0, sin 45, cos 45)
  geometry_msgs::Transform q90;
  q90.rotation.z = std::sqrt(0.5);
  q90.rotation.w = std::sqrt(0.5);
  EXPECT_NEAR(toPose2(q90).theta, M_PI / 2, 1e-12);
}

TEST(RosConversion, OccupancyGridKeepsLayoutAndOrigin) {
  TernaryMap m;
  m.width = 2;
  m.height = 3;
  m.resolution = 0.05;
  m.origin_x = -1.6;
  m.origin_y = 3.2;
  m.data = {0, 100, -1, -1, 0, 0};
  const nav_msgs::OccupancyGrid g = toOccupancyGrid(m, "map", ros::Time(12.5));
  EXPECT_EQ(g.header.frame_id, "map");
  EXPECT_EQ(g.header.stamp, ros::Time(12.5));
  EXPECT_EQ(g.info.width, 2u);
  EXPECT_EQ(g.info.height, 3u);
  EXPECT_FLOAT_EQ(g.info.resolution, 0.05f);
  EXPECT_DOUBLE_EQ(g.info.origin.position.x, -1.6);
  EXPECT_DOUBLE_EQ(g.info.origin.position.y, 3.2);
  EXPECT_DOUBLE_EQ(g.info.origin.orientation.w, 1.0);
  ASSERT_EQ(g.data.size(), 6u);
  EXPECT_EQ(g.data[1], 100);
  EXPECT_EQ(g.data[2], -1);
}

TEST(RosConversion, DropStatusWarnsOnlyForReasonsThatGrew) {
  const std::map<std::string, std::size_t> before = {{"no_tf", 2}, {"wrong_beam_geometry", 0}};
  const std::map<std::string, std::size_t> now = {{"no_tf", 2}, {"wrong_beam_geometry", 3}};
  const auto warn = dropStatus("/slam_node", now, before);
  EXPECT_EQ(warn.name, "/slam_node");
  EXPECT_EQ(warn.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_EQ(warn.message, "dropping input: wrong_beam_geometry (+3)");
  ASSERT_EQ(warn.values.size(), 2u);
  EXPECT_EQ(warn.values[0].key, "no_tf");
  EXPECT_EQ(warn.values[0].value, "2");
  EXPECT_EQ(warn.values[1].value, "3");
  const auto ok = dropStatus("/slam_node", now, now);
  EXPECT_EQ(ok.level, diagnostic_msgs::DiagnosticStatus::OK);
  EXPECT_EQ(ok.message, "ok");
}
