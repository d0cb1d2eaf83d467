// Object-Probability-Map (thesis 5.5.5, Eq. 5.10-5.15) and the room region, hand-computed.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_region.h"

namespace {

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

TEST(KnowledgeBase, Eq512AndTheShippedMatrices) {
  EXPECT_NEAR(hm::kbStarEntry(0.5, 2.0), 1.0 - std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(hm::kbStarEntry(0.75, 2.0), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(hm::kbStarEntry(0.3, 1.0), 0.3);
  // data/kb/kb_star.csv was written by the Python knowledge-base builder with N_v = 40:
  // Eq. 5.12 here reproduces it from kb.csv to its printed precision (%.6e).
  const std::string dir = std::string(AOS_SOURCE_DIR) + "/data/kb/";
  const hm::RoomObjectMatrix kb = hm::loadRoomObjectCsv(dir + "kb.csv");
  const hm::RoomObjectMatrix shipped = hm::loadRoomObjectCsv(dir + "kb_star.csv");
  const hm::RoomObjectMatrix mine = hm::kbStar(kb, 40.0);
  for (std::size_t i = 0; i < mine.values.size(); ++i)
    ASSERT_NEAR(mine.values[i], shipped.values[i], 1e-6 * shipped.values[i] + 1e-15) << i;
  EXPECT_THROW(hm::loadRoomObjectCsv(dir + "no_such_file.csv"), std::runtime_error);
  EXPECT_THROW(hm::loadRoomObjectCsv(dir + "room_similarity.csv"), std::runtime_error);
}

TEST(ObjectProbability, Eq514FusionAndEq510Average) {
  EXPECT_NEAR(hm::fuseObjectProbability(0.2, 0.5), 0.2, 1e-12);  // 0.1 / (0.1 + 0.4)
  EXPECT_NEAR(hm::fuseObjectProbability(0.2, 0.7), 0.14 / (0.14 + 0.24), 1e-12);
  EXPECT_NEAR(hm::fuseObjectProbability(0.01, 0.01), 1e-4 / (1e-4 + 0.99 * 0.99), 1e-15);
  EXPECT_DOUBLE_EQ(hm::fuseObjectProbability(0.0, 1.0), 0.5);
  // Eq. 5.10 on three cells, the middle one not seen.
  std::vector<float> rt(3 * 60, 0.0f);
  rt[0 * 60 + 4] = 1.0f;
  rt[1 * 60 + 9] = 1.0f;
  rt[2 * 60 + 4] = 0.5f;
  rt[2 * 60 + 7] = 0.5f;
  std::size_t used = 0;
  const auto avg = hm::averageRoomType(rt, {1, 0, 1}, &used);
  EXPECT_EQ(used, 2u);
  EXPECT_NEAR(avg[4], 0.75, 1e-12);
  EXPECT_NEAR(avg[7], 0.25, 1e-12);
  EXPECT_NEAR(avg[9], 0.0, 1e-12);
  const auto uniform = hm::averageRoomType(rt, {0, 0, 0}, &used);
  EXPECT_EQ(used, 0u);
  EXPECT_NEAR(uniform[0], 1.0 / 60, 1e-12);
}

TEST(ObjectProbability, Eq511GaussianEstimate) {
  // 7 x 7 grid, sigma 1 cell (kernel -3..3), one camera cell right of the centre, of type 0.
  // 1D weights exp(-k^2/2) / 2.505949: g(0) = 0.399050, g(1) = 0.242036; the camera cell
  // weighs g(1) g(0) = 0.0965848 at the centre, every other c2 contributes P_avg (uniform).
  const int w = 7, h = 7;
  std::vector<float> rt(static_cast<std::size_t>(w * h * 60), 0.0f);
  std::vector<std::uint8_t> cam(w * h, 0), want(w * h, 0);
  cam[3 * w + 4] = 1;
  rt[(3 * w + 4) * 60 + 0] = 1.0f;
  want[3 * w + 3] = 1;
  hm::RoomTypeDistribution avg;
  avg.fill(1.0 / 60);
  const auto est = hm::estimateRoomTypes(w, h, rt, cam, avg, 1.0, want);
  double s = 0.0;
  for (int k = -3; k <= 3; ++k) s += std::exp(-0.5 * k * k);
  const double weight = std::exp(-0.5) / (s * s);
  EXPECT_NEAR(weight, 0.0965848, 1e-6);
  const double* p = &est[static_cast<std::size_t>((3 * w + 3) * 60)];
  // (accumulated in single precision)
  EXPECT_NEAR(p[0], 1.0 / 60 + weight * (1.0 - 1.0 / 60), 1e-7);
  EXPECT_NEAR(p[5], 1.0 / 60 - weight / 60, 1e-8);
  double sum = 0.0;
  for (int r = 0; r < 60; ++r) sum += p[r];
  EXPECT_NEAR(sum, 1.0, 1e-7);
  EXPECT_EQ(est[0], 0.0);  // not wanted: not computed
}

// A 3-column room (0.1 m cells, 3 levels): column 0 free floor, column 1 an obstacle,
// column 2 free but not reachable from the room (outside).
hm::RoomSnapshot threeColumnRoom() {
  hm::RoomSnapshot s;
  s.room_id = 0;
  s.navigation.width = 3;
  s.navigation.height = 1;
  s.navigation.resolution = 0.1;
  s.navigation.data = {0, 100, 0};
  s.lidar_seen = {1, 1, 1};
  s.camera_seen = {1, 0, 0};
  s.room_types.assign(3 * 60, 0.0f);
  s.room_types[0] = 0.5f;  // column 0: half type 0, half type 1
  s.room_types[1] = 0.5f;
  s.voxels.resolution = 0.1;
  s.voxels.size_x = 3;
  s.voxels.size_y = 1;
  s.voxels.size_z = 3;
  // Column 1: z = 0 occupied (0.8), z = 1 free (0.3), z = 2 ground (0.9, flagged).
  s.occupancy = {{s.voxels.index(1, 0, 0), 0.8f, false, 7},
                 {s.voxels.index(1, 0, 1), 0.3f, false, 2},
                 {s.voxels.index(1, 0, 2), 0.9f, true, 1}};
  s.object_id = 0;
  s.object_map = {{s.voxels.index(1, 0, 0), 0.6f}};
  s.robot_pose = Pose2{0.05, 0.05, 0.0};
  // The free column 2 is reached neither by the flood fill (column 1 blocks it) nor by the
  // occupied margin (which adds occupied cells only).
  return s;
}

hm::RoomObjectMatrix twoTypeKbStar() {
  hm::RoomObjectMatrix k;
  k.at(0, 0) = 0.02;
  k.at(1, 0) = 0.04;
  return k;
}

TEST(ObjectProbabilityMap, ThreeColumnRoomByHand) {
  const hm::RoomSnapshot s = threeColumnRoom();
  hm::ObjectProbabilityOptions o;
  o.robot_height = 0.15;  // z = 0 (centre 0.05) over free floor is drivable
  const hm::RoomRegion region = hm::computeRoomRegion(s, o);
  EXPECT_EQ(region.in_room, (std::vector<std::uint8_t>{1, 1, 0}));
  const hm::ObjectProbabilityMap m = hm::computeObjectProbabilityMap(s, region, twoTypeKbStar(), 0, o);
  ASSERT_EQ(m.data.size(), 9u);
  EXPECT_EQ(m.num_explored_columns, 2u);
  EXPECT_EQ(m.num_candidate_columns, 1u);  // column 1; column 0 is free floor
  EXPECT_EQ(m.camera_cells, 1u);
  EXPECT_NEAR(m.average_room_type[0], 0.5, 1e-12);
  // Eq. 5.13 for both columns (column 1 by Eq. 5.11 = P_avg, the only camera cell being
  // P_avg itself): 0.5 * 0.02 + 0.5 * 0.04 = 0.03.
  // Column 0 lies over a free navigation cell: no candidate at any height (z = 1, 2 are
  // unknown but above robot_height, and free floor holds no object), all 0.
  for (int z = 0; z < 3; ++z) EXPECT_EQ(m.data[0 + 3 * z], 0.0f);
  EXPECT_EQ(m.data_2d[0], 0.0f);
  // Column 1: only z = 0 is a candidate (z = 1 free, z = 2 ground): a_v = 0.03;
  // Object side 0.6 x 0.8 = 0.48 (Eq. 5.6); Eq. 5.14: 0.0144 / (0.0144 + 0.97 * 0.52).
  const double p10 = 0.0144 / (0.0144 + 0.97 * 0.52);
  EXPECT_NEAR(m.data[1 + 3 * 0], p10, 1e-7);
  EXPECT_EQ(m.data[1 + 3 * 1], 0.0f);
  EXPECT_EQ(m.data[1 + 3 * 2], 0.0f);
  EXPECT_NEAR(m.data_2d[1], p10, 1e-7);
  EXPECT_EQ(m.update_counts[1 + 3 * 0], 7);
  // Column 2 is outside the room.
  for (int z = 0; z < 3; ++z) EXPECT_EQ(m.data[2 + 3 * z], 0.0f);
  EXPECT_EQ(m.data_2d[2], 0.0f);
}

TEST(ObjectProbabilityMap, CandidatesLieBelowTheRobotHeightOverObstacles) {
  // The same room with column 1's z = 1 voxel never seen (unknown) and robot_height 0.25:
  // z = 0 (centre 0.05) and z = 1 (0.15) are in the 3D map's band, z = 2 (0.25) is not.
  hm::RoomSnapshot s = threeColumnRoom();
  s.occupancy.erase(s.occupancy.begin() + 1);
  hm::ObjectProbabilityOptions o;
  o.robot_height = 0.25;
  const hm::RoomRegion region = hm::computeRoomRegion(s, o);
  const hm::ObjectProbabilityMap m = hm::computeObjectProbabilityMap(s, region, twoTypeKbStar(), 0, o);
  // column 0 over free floor: nothing, at any height
  for (int z = 0; z < 3; ++z) EXPECT_EQ(m.data[0 + 3 * z], 0.0f);
  // column 1: candidates z = 0 (occupied) and z = 1 (unknown); a_c = 0.03 (Eq. 5.13)
  // spread: a_v = 1 - 0.97^(1/2) = 0.0151142.
  const double a_v = 1.0 - std::sqrt(0.97);
  EXPECT_NEAR(a_v, 0.0151142, 1e-7);
  // z = 0: Object side 0.6 x 0.8 = 0.48, Eq. 5.14: a_v 0.48 / (a_v 0.48 + (1 - a_v) 0.52)
  const double p0 = a_v * 0.48 / (a_v * 0.48 + (1.0 - a_v) * 0.52);
  EXPECT_NEAR(m.data[1 + 3 * 0], p0, 1e-7);
  // z = 1: prior 0.01 x unknown occupancy 0.5 fuses far below the floor 0.5 a_v
  EXPECT_NEAR(m.data[1 + 3 * 1], 0.5 * a_v, 1e-7);
  EXPECT_EQ(m.data[1 + 3 * 2], 0.0f);  // above the band (and ground)
  EXPECT_NEAR(m.data_2d[1], 1.0 - (1.0 - p0) * (1.0 - 0.5 * a_v), 1e-7);
}

TEST(ObjectProbabilityMap, BadInputIsAClearError) {
  hm::RoomSnapshot s = threeColumnRoom();
  const hm::ObjectProbabilityOptions o;
  const hm::RoomRegion region = hm::computeRoomRegion(s, o);
  EXPECT_THROW(hm::computeObjectProbabilityMap(s, region, twoTypeKbStar(), 61, o),
               std::invalid_argument);
  EXPECT_THROW(hm::computeObjectProbabilityMap(s, region, twoTypeKbStar(), 3, o),
               std::invalid_argument);  // snapshot holds object 0's map
  s.occupancy.push_back({9, 0.5f, false, 0});
  EXPECT_THROW(hm::computeObjectProbabilityMap(s, region, twoTypeKbStar(), 0, o),
               std::invalid_argument);
  s = threeColumnRoom();
  s.lidar_seen = {1, 1};
  EXPECT_THROW(hm::computeRoomRegion(s, o), std::invalid_argument);
}

TEST(RoomRegion, OccupiedMarginTakesACountersBack) {
  // 2 m x 1 m at 0.05 m: a counter 0.6 m deep (columns 0-11) along the west side, free
  // floor from column 12 on, the robot at (1.5, 0.5). The counter's column 12 - k lies k
  // steps (8-connected) from the floor: a margin of 0.5 m (10 steps) takes columns 2-11, the
  // shipped 0.7 m (14 steps) the whole counter, its back at 0.6 m included.
  hm::RoomSnapshot s;
  s.navigation.width = 40;
  s.navigation.height = 20;
  s.navigation.resolution = 0.05;
  s.navigation.data.assign(800, 0);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 12; ++x) s.navigation.data[static_cast<std::size_t>(y * 40 + x)] = 100;
  s.robot_pose = Pose2{1.5, 0.5, 0.0};
  hm::ObjectProbabilityOptions o;
  o.room_occupied_margin = 0.5;
  const hm::RoomRegion narrow = hm::computeRoomRegion(s, o);
  o.room_occupied_margin = 0.7;
  const hm::RoomRegion deep = hm::computeRoomRegion(s, o);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 12; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * 40 + x);
      EXPECT_EQ(narrow.in_room[i] != 0, x >= 2) << x << "," << y;
      EXPECT_TRUE(deep.in_room[i] != 0) << x << "," << y;
    }
  EXPECT_EQ(narrow.num_occupied, 200u);
  EXPECT_EQ(deep.num_occupied, 240u);
}

TEST(RoomRegion, DoorwayBoundsTheRoom) {
  // 2 m x 2 m at 0.1 m, a wall at x = 1.0-1.1 m (column 10) with a 0.6 m opening (rows
  // 7-12) and the doorway at its centre (1.05, 1.0) facing +x. Everything seen.
  hm::RoomSnapshot s;
  s.navigation.width = 20;
  s.navigation.height = 20;
  s.navigation.resolution = 0.1;
  s.navigation.data.assign(400, 0);
  for (int y = 0; y < 20; ++y)
    if (y < 7 || y > 12) s.navigation.data[static_cast<std::size_t>(y * 20 + 10)] = 100;
  s.doorways = {{0, Pose2{1.05, 1.0, 0.0}}};
  s.robot_pose = Pose2{0.3, 0.5, 0.0};
  const hm::RoomRegion r = hm::computeRoomRegion(s, hm::ObjectProbabilityOptions());
  EXPECT_TRUE(r.seeded);
  auto in = [&](const hm::RoomRegion& g, int x, int y) {
    return g.in_room[static_cast<std::size_t>(y * 20 + x)] != 0;
  };
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x <= 9; ++x) EXPECT_TRUE(in(r, x, y)) << x << "," << y;
    EXPECT_TRUE(in(r, 10, y)) << y;  // the wall, and the doorway line on the room side
    for (int x = 12; x < 20; ++x) EXPECT_FALSE(in(r, x, y)) << x << "," << y;
  }
  EXPECT_EQ(r.num_occupied, 14u);
  EXPECT_EQ(r.num_cells, 220u);
  // The robot standing beyond the doorway does not seed the other room.
  s.robot_pose = Pose2{1.4, 1.0, 0.0};
  const hm::RoomRegion r2 = hm::computeRoomRegion(s, hm::ObjectProbabilityOptions());
  EXPECT_TRUE(in(r2, 3, 10));
  EXPECT_FALSE(in(r2, 15, 10));
  // A NaN robot pose is no seed (the doorway seeds the room); a NaN doorway is skipped.
  s.robot_pose = Pose2{std::nan(""), 1.0, 0.0};
  s.doorways.push_back({1, Pose2{std::nan(""), 0.0, 0.0}});
  const hm::RoomRegion rn = hm::computeRoomRegion(s, hm::ObjectProbabilityOptions());
  EXPECT_TRUE(in(rn, 3, 10));
  EXPECT_FALSE(in(rn, 15, 10));
  s.robot_pose = Pose2{1.4, 1.0, 0.0};
  s.doorways.pop_back();
  // Without doorways the robot seeds, and the opening lets the fill through.
  s.doorways.clear();
  const hm::RoomRegion r3 = hm::computeRoomRegion(s, hm::ObjectProbabilityOptions());
  EXPECT_TRUE(in(r3, 15, 10));
  EXPECT_TRUE(in(r3, 3, 10));
}

}  // namespace
