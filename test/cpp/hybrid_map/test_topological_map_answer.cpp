// The TopologicalMap answer over several rooms: doorway traverse matrix and the cache.
#include <cmath>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/topological_map_answer.h"

namespace {

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

// A 3.2 m x 2.0 m room at 0.05 m, walls all round, 0.5 m openings in the left and right
// walls (doorway to doorway along the grid: 3.15 m, see test_room_attributes.cpp).
hm::RoomSnapshot room(int id, int left_doorway, int right_doorway) {
  hm::RoomSnapshot s;
  s.room_id = id;
  s.navigation.width = 64;
  s.navigation.height = 40;
  s.navigation.resolution = 0.05;
  s.navigation.data.assign(64 * 40, 0);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool border = x == 0 || x == 63 || y == 0 || y == 39;
      const bool opening = (x == 0 || x == 63) && y >= 15 && y <= 24;
      if (border && !opening) s.navigation.data[static_cast<std::size_t>(y * 64 + x)] = 100;
    }
  s.doorways = {{left_doorway, Pose2{0.025, 1.0, M_PI}}, {right_doorway, Pose2{3.175, 1.0, 0.0}}};
  s.robot_pose = Pose2{1.0, 1.0, 0.0};
  s.voxels.resolution = 0.1;
  s.voxels.size_x = 32;
  s.voxels.size_y = 20;
  s.voxels.size_z = 2;
  s.object_id = 5;
  return s;
}

TEST(TopologicalMapAnswer, TraverseMatrixAndCache) {
  // Room 0 with doorways 0 (left, to room 1) and 1 (right, to room 2); the robot enters
  // room 1 through doorway 0, whose frame puts doorway 0 at its right wall, and finds
  // doorway 2 in its left wall (to room 3).
  hm::TopologicalMap map;
  map.addDoorway(0, Pose2{0.025, 1.0, M_PI});
  map.addDoorway(0, Pose2{3.175, 1.0, 0.0});
  map.setCurrentRoom(1);
  map.updateDoorwayPose(0, 1, Pose2{3.175, 1.0, 0.0});
  map.addDoorway(1, Pose2{0.025, 1.0, M_PI});
  ASSERT_EQ(map.numRooms(), 4);
  const hm::RoomSnapshot r0 = room(0, 0, 1);
  hm::RoomSnapshot r1 = room(1, 2, 0);
  std::vector<const hm::RoomSnapshot*> snaps{&r0, &r1, nullptr, nullptr};
  hm::RoomObjectMatrix k;
  k.at(0, 5) = 0.01;
  const hm::ObjectProbabilityOptions po;
  const hm::RoomAttributeOptions ao;
  hm::AttributeCache cache;
  hm::TopologicalMapAnswer a = hm::answerTopologicalMap(map, snaps, k, 5, po, ao, &cache);
  EXPECT_EQ(a.rooms_recomputed, 2);
  EXPECT_EQ(a.current_room, 1);
  ASSERT_EQ(a.rooms.size(), 4u);
  EXPECT_TRUE(a.rooms[0].visited);
  EXPECT_FALSE(a.rooms[2].visited);
  EXPECT_FALSE(a.rooms[3].visited);
  ASSERT_EQ(a.traverse_times.size(), 3u);
  EXPECT_NEAR(a.traverse_times[0][1], 3.15 / 0.2, 1e-9);  // through room 0
  EXPECT_NEAR(a.traverse_times[1][0], 3.15 / 0.2, 1e-9);
  EXPECT_NEAR(a.traverse_times[0][2], 3.15 / 0.2, 1e-9);  // through room 1
  EXPECT_EQ(a.traverse_times[1][2], -1.0);                 // no shared room
  EXPECT_EQ(a.traverse_times[2][1], -1.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.traverse_times[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)], 0.0);
  for (const hm::RoomAttributes& r : a.rooms) {
    EXPECT_GT(r.object_probability, 0.0);
    EXPECT_LT(r.object_probability, 1.0);
    EXPECT_LE(r.expected_search_time, r.search_time);
  }
  // Nothing changed: everything from the cache, the same numbers.
  hm::TopologicalMapAnswer b = hm::answerTopologicalMap(map, snaps, k, 5, po, ao, &cache);
  EXPECT_EQ(b.rooms_recomputed, 0);
  EXPECT_EQ(b.rooms[1].object_probability, a.rooms[1].object_probability);
  // Room 1's maps changed: only it is recomputed; room 0 explored: it too.
  ++r1.revision;
  EXPECT_EQ(hm::answerTopologicalMap(map, snaps, k, 5, po, ao, &cache).rooms_recomputed, 1);
  map.setExplored(0, true);
  b = hm::answerTopologicalMap(map, snaps, k, 5, po, ao, &cache);
  EXPECT_EQ(b.rooms_recomputed, 1);
  EXPECT_LT(b.rooms[0].object_probability, a.rooms[0].object_probability);  // no unexplored cells
  // Another object is another entry.
  EXPECT_EQ(hm::answerTopologicalMap(map, snaps, k, 6, po, ao, &cache).rooms_recomputed, 2);
  // Bad input.
  EXPECT_THROW(hm::answerTopologicalMap(map, snaps, k, 61, po, ao), std::invalid_argument);
  snaps[1] = nullptr;
  EXPECT_THROW(hm::answerTopologicalMap(map, snaps, k, 5, po, ao), std::invalid_argument);
  snaps.pop_back();
  EXPECT_THROW(hm::answerTopologicalMap(map, snaps, k, 5, po, ao), std::invalid_argument);
}

}  // namespace
