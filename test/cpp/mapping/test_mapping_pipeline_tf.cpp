// map -> odom for the tf timer (mapping_node's publishTransform) never waits on the mapper:
// a cloud integrated into every particle's OctoMap holds the pipeline's lock for up to a
// second under load, and a blocking read stopped map -> odom meanwhile (move_base_server
// then dropped the scans it could not place, about one in ten during whole searches).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <geometry_msgs/PoseArray.h>

#include "mapping_pipeline.h"
#include "pipeline_test_support.h"

namespace aos {
namespace mapping {

class MappingPipelineTestPeer {
 public:
  static std::mutex& mapperMutex(MappingPipeline& p) { return p.mutex_; }
};

namespace {

using test_support::planarTransform;

TEST(PipelineTf, MapToOdomForTfNeverWaitsOnTheMapper) {
  ros::Time::init();
  MappingPipeline pipeline(test_support::twoParticleOptions());
  tf2::BufferCore tf(ros::Duration(100.0));
  tf.setTransform(planarTransform("base_footprint", "laser", 0, 0, 0.15, 0), "test", true);
  for (int i = 0; i <= 20; ++i)
    tf.setTransform(planarTransform("odom", "base_footprint", 0.01 * i, 0, 0, 0.1 * i), "test");
  const sensor_msgs::LaserScan scan = test_support::laserScan(0.0);

  EXPECT_FALSE(pipeline.mapToOdomNonBlocking());  // before the first scan: nothing to publish
  ASSERT_TRUE(pipeline.handleScan(scan, tf));
  const slam::Pose2 current = pipeline.mapToOdom();
  const std::optional<slam::Pose2> free = pipeline.mapToOdomNonBlocking();
  ASSERT_TRUE(free);
  EXPECT_EQ(free->x, current.x);
  EXPECT_EQ(free->y, current.y);
  EXPECT_EQ(free->theta, current.theta);
  // the mapper busy (its lock held, as while a cloud goes into every particle's OctoMap):
  // the last value comes back at once; the blocking read waits for the lock
  std::unique_lock<std::mutex> busy(MappingPipelineTestPeer::mapperMutex(pipeline));
  auto answer = std::async(std::launch::async, [&pipeline] { return pipeline.mapToOdomNonBlocking(); });
  const bool ready = answer.wait_for(std::chrono::seconds(5)) == std::future_status::ready;
  busy.unlock();
  ASSERT_TRUE(ready) << "mapToOdomNonBlocking waited on the mapper's lock";
  const std::optional<slam::Pose2> cached = answer.get();
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->x, current.x);
  EXPECT_EQ(cached->theta, current.theta);
}

// A robot standing at the odometry origin, 50 Hz odom -> base_footprint from 0 to 2 s,
// jumped by J = (0.3 m, 0.1 m, 10 deg) from 1.0 s on; the laser 0.15 m up. Returns J's yaw.
double standingThenJumped(tf2::BufferCore* tf) {
  tf->setTransform(planarTransform("base_footprint", "laser", 0, 0, 0.15, 0), "test", true);
  const double yaw = 10.0 * M_PI / 180.0;
  for (int i = 0; i <= 100; ++i) {
    geometry_msgs::TransformStamped t = planarTransform("odom", "base_footprint", 0, 0, 0, 0.02 * i);
    if (i >= 50) {
      t.transform.translation.x = 0.3;
      t.transform.translation.y = 0.1;
      t.transform.rotation.z = std::sin(yaw / 2);
      t.transform.rotation.w = std::cos(yaw / 2);
    }
    tf->setTransform(t, "test");
  }
  return yaw;
}

// An odometry jump (fault_injector's odom_jump: J = (0.3 m, 0.1 m, 10 deg) on the left of
// odom -> base_footprint at 1.0 s) with the robot standing still: the mapper sees no motion,
// so map -> base stays where it was and the published map -> odom takes the jump back,
// M (+) J^-1 (cos 10 deg = 0.98480775, sin 10 deg = 0.17364818: J^-1 = (-0.31280714,
// -0.04638632, -10 deg)). A message stamped between the last scan before the jump (0.9 s)
// and the one that found it (1.0 s) is dropped; one after it is taken.
TEST(PipelineTf, AnOdometryJumpGoesIntoMapToOdom) {
  ros::Time::init();
  MappingPipeline pipeline(test_support::twoParticleOptions());
  tf2::BufferCore tf(ros::Duration(100.0));
  const double yaw = standingThenJumped(&tf);
  // from 0.1 s: a tf lookup at time 0 is the latest transform
  for (int i = 1; i < 10; ++i) ASSERT_TRUE(pipeline.handleScan(test_support::laserScan(0.1 * i), tf));
  const slam::Pose2 before = pipeline.mapToOdom();
  EXPECT_NEAR(before.x, 0.0, 1e-9);  // the map frame is the odometry frame at the first scan
  EXPECT_NEAR(before.theta, 0.0, 1e-9);
  for (int i = 10; i <= 20; ++i) ASSERT_TRUE(pipeline.handleScan(test_support::laserScan(0.1 * i), tf));
  EXPECT_EQ(pipeline.infoCounts().at("odometry_jumps"), 1u);
  const slam::Pose2 after = pipeline.mapToOdom();
  EXPECT_NEAR(after.x, -0.31280714, 1e-6);
  EXPECT_NEAR(after.y, -0.04638632, 1e-6);
  EXPECT_NEAR(after.theta, -yaw, 1e-6);
  const std::optional<slam::Pose2> timer = pipeline.mapToOdomNonBlocking();  // what tf gets
  ASSERT_TRUE(timer);
  EXPECT_NEAR(timer->x, -0.31280714, 1e-6);
  EXPECT_NEAR(timer->theta, -yaw, 1e-6);
  // (the SLAM leaves a standing robot's map pose where it was: the 1e-6 figures need it)
  // map -> base = map -> odom (+) odom -> base: where it stood before the jump
  const slam::Pose2 base = slam::compose(after, slam::Pose2{0.3, 0.1, yaw});
  EXPECT_NEAR(base.x, 0.0, 1e-6);
  EXPECT_NEAR(base.y, 0.0, 1e-6);
  EXPECT_NEAR(base.theta, 0.0, 1e-6);

  geometry_msgs::PoseArray doors;
  doors.header.frame_id = "base_footprint";
  doors.header.stamp = ros::Time(0.95);
  EXPECT_FALSE(pipeline.handleDoorways(doors, tf));
  EXPECT_EQ(pipeline.drops().at("odometry_jump_window"), 1u);
  doors.header.stamp = ros::Time(1.5);
  EXPECT_TRUE(pipeline.handleDoorways(doors, tf));
  EXPECT_EQ(pipeline.drops().at("odometry_jump_window"), 1u);
}

// The same jump inside a gap between scans (0.9 s to 2.0 s: scans late or dropped): over
// the whole gap the bound is 0.8 m/s * 1.1 s + 0.05 m = 0.93 m, more than the jump's
// 0.33 m, so only the tf buffer's odometry sampled every 0.1 s in the gap tells it.
TEST(PipelineTf, AnOdometryJumpInsideAScanGapIsFoundFromTheTfBuffer) {
  ros::Time::init();
  MappingPipeline pipeline(test_support::twoParticleOptions());
  tf2::BufferCore tf(ros::Duration(100.0));
  const double yaw = standingThenJumped(&tf);
  for (int i = 1; i < 10; ++i) ASSERT_TRUE(pipeline.handleScan(test_support::laserScan(0.1 * i), tf));
  // before the next scan: a message at 1.5 s (0.33 m from 0.9 s, within 0.8 * 0.6 + 0.05)
  // has the gap up to it checked, and is dropped, not mapped with the old correction
  geometry_msgs::PoseArray early;
  early.header.frame_id = "base_footprint";
  early.header.stamp = ros::Time(1.5);
  EXPECT_FALSE(pipeline.handleDoorways(early, tf));
  EXPECT_EQ(pipeline.drops().at("odometry_jump_window"), 1u);
  ASSERT_TRUE(pipeline.handleScan(test_support::laserScan(2.0), tf));
  EXPECT_EQ(pipeline.infoCounts().at("odometry_jumps"), 1u);
  const slam::Pose2 after = pipeline.mapToOdom();
  EXPECT_NEAR(after.x, -0.31280714, 1e-6);
  EXPECT_NEAR(after.y, -0.04638632, 1e-6);
  EXPECT_NEAR(after.theta, -yaw, 1e-6);
  geometry_msgs::PoseArray doors;
  doors.header.frame_id = "base_footprint";
  doors.header.stamp = ros::Time(0.95);  // between the samples 0.9 and 1.0
  EXPECT_FALSE(pipeline.handleDoorways(doors, tf));
  doors.header.stamp = ros::Time(1.5);  // the scan at 2.0 s found the jump: now it is taken
  EXPECT_TRUE(pipeline.handleDoorways(doors, tf));
  EXPECT_EQ(pipeline.drops().at("odometry_jump_window"), 2u);
}

TEST(PipelineTf, OdometryGuardParametersAreReadAndChecked) {
  MappingNodeOptions o;
  EXPECT_TRUE(setNodeOption(&o, "odometry_max_speed", "0.5"));
  EXPECT_TRUE(setNodeOption(&o, "odometry_jump_angle_margin", "0.1"));
  EXPECT_DOUBLE_EQ(o.odometry_guard.max_speed, 0.5);
  EXPECT_DOUBLE_EQ(o.odometry_guard.rotation_margin, 0.1);
  EXPECT_DOUBLE_EQ(test_support::twoParticleOptions().odometry_guard.max_speed, 0.8);
  EXPECT_DOUBLE_EQ(test_support::twoParticleOptions().odometry_guard.max_turn_rate, 3.5);
  try {
    setNodeOption(&o, "odometry_max_turn_rate", "-1");
    FAIL() << "a negative turn rate was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odometry_max_turn_rate"), std::string::npos);
  }
}

}  // namespace
}  // namespace mapping
}  // namespace aos
