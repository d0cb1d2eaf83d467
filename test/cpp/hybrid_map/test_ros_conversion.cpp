// Conversions of the hybrid-map results to the package's messages and services.
#include <cmath>

#include <gtest/gtest.h>

#include "ros_conversion.h"
#include "active_object_search/hybrid_map/room_region.h"

namespace {

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

TEST(HybridMapRosConversion, PoseRoundTrip) {
  const Pose2 p{1.5, -2.0, 2.5};
  const geometry_msgs::Pose m = hm::toPoseMsg(p);
  EXPECT_NEAR(m.orientation.z, std::sin(1.25), 1e-12);
  EXPECT_NEAR(m.orientation.w, std::cos(1.25), 1e-12);
  const Pose2 q = hm::fromPoseMsg(m);
  EXPECT_NEAR(q.x, 1.5, 1e-12);
  EXPECT_NEAR(q.y, -2.0, 1e-12);
  EXPECT_NEAR(q.theta, 2.5, 1e-12);
  geometry_msgs::Pose bad;
  bad.orientation.w = 0.0;
  EXPECT_THROW(hm::fromPoseMsg(bad), std::invalid_argument);
}

// The index layout of srv/ObjectProbabilityMap.srv, computed by the library: a 2 x 2 x 2
// grid whose only candidate voxel is (x, y, z) = (1, 1, 1), flat index
// 1 + 2 * (1 + 2 * 1) = 7, column 1 + 2 * 1 = 3. (Replaces the interface test that
// checked the formula against itself.)
TEST(HybridMapRosConversion, ObjectProbabilityMapIndexLayout) {
  hm::RoomSnapshot s;
  s.room_id = 2;
  s.navigation.width = s.navigation.height = 2;
  s.navigation.resolution = 0.1;
  s.navigation.data = {0, 0, 0, 100};  // (1, 1) occupied
  s.voxels.resolution = 0.1;
  s.voxels.origin_z = 0.0;
  s.voxels.size_x = s.voxels.size_y = s.voxels.size_z = 2;
  s.occupancy = {{s.voxels.index(1, 1, 0), 0.2f, false, 4}};  // free below
  s.robot_pose = Pose2{0.05, 0.05, 0.0};
  hm::RoomObjectMatrix k;
  k.at(0, 9) = 0.06;  // mean over the uniform room types: 0.001
  const hm::ObjectProbabilityOptions o;
  const hm::RoomRegion region = hm::computeRoomRegion(s, o);
  const hm::ObjectProbabilityMap m = hm::computeObjectProbabilityMap(s, region, k, 9, o);
  const auto r = hm::toObjectProbabilityMapResponse(m, "room_2");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.frame_id, "room_2");
  EXPECT_EQ(r.size_x, 2u);
  EXPECT_EQ(r.size_y, 2u);
  EXPECT_EQ(r.size_z, 2u);
  ASSERT_EQ(r.data.size(), 8u);
  // No camera: P_avg uniform, Eq. 5.13 = 0.001, one candidate; the Object-Map side
  // 0.01 x 0.5 fuses far below the floor 0.5 x 0.001.
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(r.data[i], i == 7 ? 0.0005 : 0.0, 1e-9) << i;
  ASSERT_EQ(r.data_2d.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(r.data_2d[i], i == 3 ? 0.0005 : 0.0, 1e-9) << i;
  EXPECT_EQ(r.update_counts[s.voxels.index(1, 1, 0)], 4);
  EXPECT_EQ(r.update_counts[3], 4);  // (1, 1, 0) = 1 + 2 * 1
  EXPECT_EQ(r.info_2d.width, 2u);
  EXPECT_EQ(r.info_2d.height, 2u);
  EXPECT_FLOAT_EQ(r.info_2d.resolution, 0.1f);
  const auto rej = hm::rejectedObjectProbabilityMap("unknown room 9");
  EXPECT_FALSE(rej.ok);
  EXPECT_EQ(rej.message, "unknown room 9");
}

TEST(HybridMapRosConversion, TopologicalMapResponseAndTransition) {
  hm::TopologicalMap map;
  map.addDoorway(0, Pose2{2.0, 1.0, 0.5});
  hm::TopologicalMapAnswer a;
  a.object_id = 25;
  a.current_room = 0;
  hm::RoomAttributes r0;
  r0.room_id = 0;
  r0.visited = true;
  r0.object_probability = 0.25;
  r0.search_time = 100.0;
  r0.expected_search_time = 60.0;
  r0.doorways = {0};
  r0.to_doorway_times = {12.5};
  r0.room_type_probabilities.assign(60, 1.0 / 60);
  r0.dominant_room_type = 38;
  hm::RoomAttributes r1;
  r1.room_id = 1;
  r1.doorways = {0};
  r1.to_doorway_times = {0.0};
  a.rooms = {r0, r1};
  a.traverse_times = {{0.0}};
  const auto res = hm::toTopologicalMapResponse(map, a);
  EXPECT_TRUE(res.ok);
  EXPECT_EQ(res.current_room, 0);
  ASSERT_EQ(res.rooms.size(), 2u);
  EXPECT_EQ(res.rooms[0].id, 0);
  EXPECT_FLOAT_EQ(res.rooms[0].object_probability, 0.25f);
  EXPECT_FLOAT_EQ(res.rooms[0].search_time, 100.0f);
  EXPECT_FLOAT_EQ(res.rooms[0].expected_search_time, 60.0f);
  EXPECT_EQ(res.rooms[0].doorways, std::vector<std::int16_t>{0});
  EXPECT_EQ(res.rooms[0].to_doorway_times, std::vector<float>{12.5f});
  EXPECT_EQ(res.rooms[0].dominant_room_type, 38);
  EXPECT_EQ(res.rooms[0].room_type_probabilities.size(), 60u);
  EXPECT_TRUE(res.rooms[0].visited);
  EXPECT_FALSE(res.rooms[1].visited);
  ASSERT_EQ(res.doorways.size(), 1u);
  EXPECT_EQ(res.doorways[0].room1, 0);
  EXPECT_EQ(res.doorways[0].room2, 1);  // set at once
  EXPECT_NEAR(hm::fromPoseMsg(res.doorways[0].door2_pose).theta, 0.5 - M_PI, 1e-9);
  EXPECT_EQ(res.doorways[0].traverse_times, std::vector<float>{0.0f});
  a.rooms.pop_back();
  EXPECT_THROW(hm::toTopologicalMapResponse(map, a), std::invalid_argument);
  EXPECT_FALSE(hm::rejectedTopologicalMap("unknown object").ok);

  hm::SwitchPlan plan;
  plan.old_room = 0;
  plan.new_room = 1;
  plan.doorway = 0;
  plan.old_to_new = Pose2{1.0, 2.0, M_PI / 2};
  const auto t = hm::toRoomTransition(plan, ros::Time(12, 5), "map");
  EXPECT_EQ(t.header.stamp, ros::Time(12, 5));
  EXPECT_EQ(t.old_room, 0);
  EXPECT_EQ(t.new_room, 1);
  EXPECT_EQ(t.doorway, 0);
  EXPECT_DOUBLE_EQ(t.old_to_new.translation.x, 1.0);
  EXPECT_DOUBLE_EQ(t.old_to_new.translation.y, 2.0);
  EXPECT_NEAR(t.old_to_new.rotation.z, std::sqrt(0.5), 1e-12);
  hm::RoomAttributes big;
  big.room_id = 40000;
  EXPECT_THROW(hm::toRoomMsg(big), std::out_of_range);
}

}  // namespace
