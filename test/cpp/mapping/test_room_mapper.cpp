// RoomMapper: the particle pose at a cloud's stamp, and maps following SLAM resampling.
#include <gtest/gtest.h>

#include <cmath>

#include "../slam/synthetic_room.h"
#include "active_object_search/mapping/room_mapper.h"

namespace aos {
namespace mapping {
namespace {

std::shared_ptr<const RoomTypeSensorModel> model() {
  return std::make_shared<RoomTypeSensorModel>(
      loadRoomTypeSensorModel(std::string(AOS_SOURCE_DIR) + "/data/kb/room_type_sensor_model.csv"));
}

slam::SlamOptions slamOpts() {
  slam::SlamOptions s;
  s.linear_update = 0.0;  // process every scan
  s.angular_update = 0.0;
  s.resample_threshold = 1.0;  // resample whenever the weights differ
  s.motion = {0.2, 0.2, 0.2, 0.2};
  s.matcher.max_range = 10.0;
  s.matcher.max_urange = 10.0;
  s.seed = 7;
  return s;
}

const slam::testing::Room kRoom{-2.0, -2.0, 4.0, 3.0, 1.0, 1.0, 1.5, 1.4, true};

TEST(RoomMapper, PoseAtStampFromNearestScanPlusOdometry) {
  MappingOptions o;
  o.particles = 3;
  RoomMapper m(o, slamOpts(), model(), {1.0, 2.0, M_PI / 2});
  slam::Pose2 pose;
  EXPECT_FALSE(m.particlePoseAt(0, 1.0, {}, &pose));  // before the first scan
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {0, 0, 0}), {0.5, 0.0, 0.0}, 1.0));
  // the first scan's node is the initial pose; odometry (0.5, 0, 0) -> (0.7, 0, 0.1) is a
  // step of (0.2, 0, 0.1) in the robot frame: (1, 2, pi/2) (+) (0.2, 0, 0.1) = (1, 2.2, pi/2 + 0.1)
  ASSERT_TRUE(m.particlePoseAt(1, 1.1, {0.7, 0.0, 0.1}, &pose));
  EXPECT_NEAR(pose.x, 1.0, 1e-12);
  EXPECT_NEAR(pose.y, 2.2, 1e-12);
  EXPECT_NEAR(pose.theta, M_PI / 2 + 0.1, 1e-12);
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {0.1, 0, 0}), {0.6, 0.0, 0.0}, 2.0));
  // 1.4 is nearer the first scan (1.0), 1.6 the second (2.0)
  const slam::Pose2 n1 = m.slam().particle(0).node->parent->pose;
  const slam::Pose2 n2 = m.slam().particle(0).node->pose;
  const slam::Pose2 q{0.55, 0.05, 0.02};
  ASSERT_TRUE(m.particlePoseAt(0, 1.4, q, &pose));
  slam::Pose2 want = slam::compose(n1, slam::relative({0.5, 0.0, 0.0}, q));
  EXPECT_NEAR(pose.x, want.x, 1e-12);
  EXPECT_NEAR(pose.y, want.y, 1e-12);
  ASSERT_TRUE(m.particlePoseAt(0, 1.6, q, &pose));
  want = slam::compose(n2, slam::relative({0.6, 0.0, 0.0}, q));
  EXPECT_NEAR(pose.x, want.x, 1e-12);
  EXPECT_NEAR(pose.y, want.y, 1e-12);
}

TEST(RoomMapper, ResamplingIndicesCarryTheRightMaps) {
  MappingOptions o;
  o.particles = 6;
  RoomMapper m(o, slamOpts(), model());
  slam::Pose2 odom{0.0, 0.0, 0.0};
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, odom), odom, 0.0));
  PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{1.0, 0.0, 0.5}};
  int resamplings = 0;
  for (int step = 1; step <= 15 && resamplings < 2; ++step) {
    // every particle writes its tree, so each holds its own (distinct) tree
    const CloudUpdateStats s = m.processCloud(cloud, 0.1 * step - 0.05, odom);
    EXPECT_EQ(s.particles, 6u);
    std::vector<const octomap::OcTree*> before;
    std::vector<const ObjectMap*> objects_before;
    for (std::size_t i = 0; i < m.particleCount(); ++i) {
      before.push_back(&m.maps(i).octo.tree());
      objects_before.push_back(&m.maps(i).objects.map(0));
    }
    for (std::size_t i = 0; i < before.size(); ++i)
      for (std::size_t j = i + 1; j < before.size(); ++j) ASSERT_NE(before[i], before[j]);
    odom.x += 0.1;
    m.addScan(slam::testing::castScan(kRoom, odom), odom, 0.1 * step);
    if (!m.slam().resampledLastUpdate()) continue;
    ++resamplings;
    const auto& idx = m.slam().lastResampleIndices();
    bool duplicated = false;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      EXPECT_EQ(&m.maps(i).octo.tree(), before[idx[i]]) << "particle " << i;
      EXPECT_EQ(&m.maps(i).objects.map(0), objects_before[idx[i]]);
      for (std::size_t j = 0; j < i; ++j) duplicated |= idx[j] == idx[i];
    }
    (void)duplicated;
  }
  EXPECT_GE(resamplings, 1);
}

TEST(RoomMapper, DuplicateParticleCopiesItsMaps) {
  MappingOptions o;
  o.particles = 4;
  RoomMapper m(o, slamOpts(), model());
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {}), {}, 0.0));
  PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{1.0, 0.0, 0.5}};
  m.processCloud(cloud, 0.0, {});
  const octomap::OcTree* t2 = &m.maps(2).octo.tree();
  m.duplicateParticle(2);
  for (std::size_t i = 0; i < m.particleCount(); ++i) EXPECT_EQ(&m.maps(i).octo.tree(), t2);
}

TEST(RoomMapper, VisionUpdatesObjectAndRoomTypeMaps) {
  MappingOptions o;
  o.particles = 2;
  RoomMapper m(o, slamOpts(), model(), {1.0, 0.0, 0.0});
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {}), {}, 0.0));
  VisionInput v;
  // camera optical frame: z forward, x right, y down; mounted 1 m up looking along +x of
  // the robot: base_from_camera maps optical (0, 0, 1) to robot (1, 0, 0)
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.positions = {{2.05, 0.05, 0.55}};  // robot frame
  v.probabilities.assign(kObjectClasses, 0.0f);
  v.probabilities[3] = 1.0f;
  v.room_type_probabilities.assign(kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;  // kitchen
  m.processVision(v, 0.0, {});
  // robot at (1, 0, 0): the sample lies at (3.05, 0.05, 0.55), voxel (30, 0, 5): 0.7
  EXPECT_NEAR(m.maps(0).objects.map(3).value({30, 0, 5}), 0.7, 1e-6);
  // the cone from (1, 0) along +x: cell (1.5 m ahead) updated, the cell behind not
  const double res = o.room_type.resolution;
  const int ix = static_cast<int>(std::floor(2.5 / res)), iy = static_cast<int>(std::floor(0.01 / res));
  EXPECT_EQ(m.maps(1).room_types.seenCount(ix, iy), 1);
  EXPECT_EQ(m.maps(1).room_types.seenCount(static_cast<int>(std::floor(0.5 / res)), iy), 0);
  EXPECT_NEAR(m.maps(1).room_types.distribution(ix, iy)[38], 0.4, 1e-6);  // one sure image: V_eq
}

TEST(RoomMapper, AnImageThroughADoorwayLeavesTheRoomTypesAlone) {
  MappingOptions o;
  o.particles = 2;
  RoomMapper m(o, slamOpts(), model(), {1.0, 0.0, 0.0});
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {}), {}, 0.0));
  // a doorway 1.5 m ahead of the robot at (1, 0): (2.5, 0) in the map, facing +x
  m.processDoorways({{1.5, 0.0, 0.0}}, 0.0, {});
  ASSERT_EQ(m.maps(0).doorways.doorways().size(), 1u);
  VisionInput v;
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.probabilities.assign(2 * kObjectClasses, 0.0f);
  v.room_type_probabilities.assign(kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;  // kitchen
  const double res = o.room_type.resolution;
  const int ix = static_cast<int>(std::floor(2.0 / res)), iy = static_cast<int>(std::floor(0.01 / res));
  // both samples past the doorway, (3.5, 0) and (3.5, 0.2) in the map: another room's image
  v.positions = {{2.5, 0.0, 0.5}, {2.5, 0.2, 0.5}};
  m.processVision(v, 0.0, {});
  EXPECT_EQ(m.maps(0).room_types.seenCount(ix, iy), 0);
  EXPECT_EQ(m.roomTypeViewsSkipped(), 2u);  // one per particle
  // one of two samples on this side, (2.0, 0): share 0.5, the image counts
  v.positions = {{1.0, 0.0, 0.5}, {2.5, 0.0, 0.5}};
  m.processVision(v, 0.0, {});
  EXPECT_EQ(m.maps(0).room_types.seenCount(ix, iy), 1);
  EXPECT_NEAR(m.maps(1).room_types.distribution(ix, iy)[38], 0.4, 1e-6);  // V_eq
  EXPECT_EQ(m.roomTypeViewsSkipped(), 2u);
  // min_room_share 0 is the thesis: every image updates
  o.room_type.min_room_share = 0.0;
  RoomMapper t(o, slamOpts(), model(), {1.0, 0.0, 0.0});
  ASSERT_TRUE(t.addScan(slam::testing::castScan(kRoom, {}), {}, 0.0));
  t.processDoorways({{1.5, 0.0, 0.0}}, 0.0, {});
  v.positions = {{2.5, 0.0, 0.5}, {2.5, 0.2, 0.5}};
  t.processVision(v, 0.0, {});
  EXPECT_EQ(t.maps(0).room_types.seenCount(ix, iy), 1);
  EXPECT_EQ(t.roomTypeViewsSkipped(), 0u);
}

TEST(RoomMapper, VisionMissesWeightedByTheCameraDistance) {
  MappingOptions o;
  o.particles = 1;
  o.object.detection_near[25] = 0.6;  // spoon (config/detection_ranges.yaml)
  o.object.detection_far[25] = 1.4;
  RoomMapper m(o, slamOpts(), model(), {1.0, 0.0, 0.0});
  ASSERT_TRUE(m.addScan(slam::testing::castScan(kRoom, {}), {}, 0.0));
  VisionInput v;
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.05, 0.05, 1.05};
  // detection-free samples (robot frame) 1.0 m (0.6, 0.8, 0) and 2.0 m (1.2, 1.6, 0) from
  // the camera origin
  v.positions = {{0.65, 0.85, 1.05}, {1.25, 1.65, 1.05}};
  v.probabilities.assign(2 * kObjectClasses, 0.0f);
  v.room_type_probabilities.assign(kRoomTypes, 1.0 / kRoomTypes);
  m.processVision(v, 0.0, {});
  // robot at (1, 0, 0): voxels (16, 8, 10) and (22, 16, 10). At 1.0 m w = 0.5: ISM
  // 0.01 + 0.5 (0.005 - 0.01) = 0.0075, the posterior from the prior; at 2.0 m w = 0: prior
  EXPECT_NEAR(m.maps(0).objects.map(25).value({16, 8, 10}), 0.0075, 1e-6);
  EXPECT_NEAR(m.maps(0).objects.map(25).value({22, 16, 10}), 0.01, 1e-8);
  // person (no range configured) takes the full miss in both
  EXPECT_NEAR(m.maps(0).objects.map(0).value({16, 8, 10}), 0.005, 1e-7);
  EXPECT_NEAR(m.maps(0).objects.map(0).value({22, 16, 10}), 0.005, 1e-7);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
