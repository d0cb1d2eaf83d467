// The fast TopologicalMap answer (per-room caches of the object-independent part, the
// Object-Probability-Map split into base + object, Dijkstra stopped at its targets) gives
// the same answer, value for value, as the full recomputation before them
// (reference_answer.h, the code of commit b9369b7 kept verbatim), on hand-made rooms.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/grid_paths.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/topological_map_answer.h"
#include "reference_answer.h"

namespace {

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

// Every field of two answers exactly equal (doubles with ==).
void expectSameAnswer(const hm::TopologicalMapAnswer& a, const hm::TopologicalMapAnswer& b,
                      const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.object_id, b.object_id);
  EXPECT_EQ(a.current_room, b.current_room);
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (std::size_t i = 0; i < a.rooms.size(); ++i) {
    SCOPED_TRACE("room " + std::to_string(i));
    const hm::RoomAttributes &x = a.rooms[i], &y = b.rooms[i];
    EXPECT_EQ(x.room_id, y.room_id);
    EXPECT_EQ(x.visited, y.visited);
    EXPECT_EQ(x.explored, y.explored);
    EXPECT_EQ(x.object_probability, y.object_probability);
    EXPECT_EQ(x.search_time, y.search_time);
    EXPECT_EQ(x.expected_search_time, y.expected_search_time);
    EXPECT_EQ(x.doorways, y.doorways);
    EXPECT_EQ(x.to_doorway_times, y.to_doorway_times);
    EXPECT_EQ(x.traverse_times, y.traverse_times);
    EXPECT_EQ(x.room_type_probabilities, y.room_type_probabilities);
    EXPECT_EQ(x.dominant_room_type, y.dominant_room_type);
    EXPECT_EQ(x.num_explored, y.num_explored);
    EXPECT_EQ(x.num_unexplored, y.num_unexplored);
    EXPECT_EQ(x.num_undiscovered, y.num_undiscovered);
    EXPECT_EQ(x.candidate_share, y.candidate_share);
    EXPECT_EQ(x.num_occupied_2d, y.num_occupied_2d);
    EXPECT_EQ(x.unreachable_paths, y.unreachable_paths);
  }
  EXPECT_EQ(a.traverse_times, b.traverse_times);
}

// A 4.0 m x 3.0 m room at 0.05 m: walls with a 0.6 m opening on the left and the right, a
// table (occupied cells and a top of occupied voxels at 0.7-0.8 m), a shelf block, a strip
// the LIDAR never saw, 60 % of the cells seen by the camera with random room-type
// distributions (so Eq. 5.10 and 5.11 both matter), free, ground and unknown voxels, and
// Object-Maps of two objects (ids 25 and 44).
hm::RoomSnapshot handMadeRoom(int id, int left_doorway, int right_doorway, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  hm::RoomSnapshot s;
  s.room_id = id;
  s.revision = 1;
  const int W = 80, H = 60;
  s.navigation.width = W;
  s.navigation.height = H;
  s.navigation.resolution = 0.05;
  s.navigation.origin_x = 0.0;
  s.navigation.origin_y = 0.0;
  s.navigation.data.assign(static_cast<std::size_t>(W * H), 0);
  auto cell = [&](int x, int y) -> std::int8_t& {
    return s.navigation.data[static_cast<std::size_t>(y * W + x)];
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool border = x == 0 || x == W - 1 || y == 0 || y == H - 1;
      const bool opening = (x == 0 || x == W - 1) && y >= 24 && y <= 35;
      if (border && !opening) cell(x, y) = 100;
    }
  for (int y = 20; y < 36; ++y)  // table, 0.8 m x 0.6 m at (2.0..2.8, 1.0..1.8)
    for (int x = 40; x < 56; ++x) cell(x, y) = 100;
  for (int y = 50; y < 58; ++y)  // shelf along the top wall
    for (int x = 10; x < 30; ++x) cell(x, y) = 100;
  for (int y = 1; y < 6; ++y)  // a strip the LIDAR never saw
    for (int x = 60; x < 79; ++x) cell(x, y) = -1;
  s.camera_seen.assign(static_cast<std::size_t>(W * H), 0);
  s.room_types.assign(static_cast<std::size_t>(W * H) * hm::kNumRoomTypes, 0.0f);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (x > 48 || u(rng) > 0.9) continue;  // the right part never seen by the camera
      const std::size_t c = static_cast<std::size_t>(y * W + x);
      s.camera_seen[c] = 1;
      float* p = &s.room_types[c * hm::kNumRoomTypes];
      double sum = 0.0;
      for (int r = 0; r < hm::kNumRoomTypes; ++r) sum += (p[r] = static_cast<float>(0.05 + u(rng)));
      p[3] += static_cast<float>(sum);  // a dominant type
      sum *= 2.0;
      for (int r = 0; r < hm::kNumRoomTypes; ++r) p[r] = static_cast<float>(p[r] / sum);
    }
  s.voxels.resolution = 0.1;
  s.voxels.size_x = 40;
  s.voxels.size_y = 30;
  s.voxels.size_z = 14;  // up to 1.4 m: the top levels lie above the robot height
  for (std::uint32_t z = 0; z < s.voxels.size_z; ++z)
    for (std::uint32_t y = 0; y < s.voxels.size_y; ++y)
      for (std::uint32_t x = 0; x < s.voxels.size_x; ++x) {
        const double r = u(rng);
        if (r < 0.3) continue;  // unknown
        hm::OccupancyVoxel v;
        v.index = s.voxels.index(x, y, z);
        const bool table = x >= 20 && x < 28 && y >= 10 && y < 18 && z == 7;
        const bool shelf = x >= 5 && x < 15 && y >= 25 && z < 10;
        v.p_occ = table || shelf ? static_cast<float>(0.6 + 0.4 * u(rng))
                                 : static_cast<float>(0.55 * u(rng));
        v.ground = z == 0 && v.p_occ < 0.5f;
        s.occupancy.push_back(v);
      }
  s.object_id = 25;
  for (std::uint32_t y = 10; y < 18; ++y)
    for (std::uint32_t x = 20; x < 28; ++x)
      s.object_map.push_back({s.voxels.index(x, y, 7), static_cast<float>(0.3 * u(rng))});
  s.object_map.push_back({s.voxels.index(8, 27, 4), 0.9f});
  s.doorways = {{left_doorway, Pose2{0.025, 1.5, M_PI}}, {right_doorway, Pose2{3.975, 1.5, 0.0}}};
  s.robot_pose = Pose2{1.0, 1.0, 0.3};
  return s;
}

// The same room with the Object-Map of another object.
hm::RoomSnapshot withObject(hm::RoomSnapshot s, int object, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.5);
  s.object_id = object;
  s.object_map.clear();
  for (std::uint32_t y = 5; y < 25; y += 3)
    for (std::uint32_t x = 2; x < 38; x += 5)
      s.object_map.push_back({s.voxels.index(x, y, 5), static_cast<float>(u(rng))});
  return s;
}

struct Home {
  hm::TopologicalMap map;
  hm::RoomSnapshot r0, r1;
  hm::RoomObjectMatrix kb_star;
  hm::ObjectProbabilityOptions po;
  hm::RoomAttributeOptions ao;

  Home() {
    // Room 0 with doorways 0 (left, to room 1) and 1 (right, to room 2, never visited);
    // the robot went through doorway 0 into room 1, which has doorway 0 on its right and
    // doorway 2 on its left (to room 3).
    map.addDoorway(0, Pose2{0.025, 1.5, M_PI});
    map.addDoorway(0, Pose2{3.975, 1.5, 0.0});
    map.setCurrentRoom(1);
    map.updateDoorwayPose(0, 1, Pose2{3.975, 1.5, 0.0});
    map.addDoorway(1, Pose2{0.025, 1.5, M_PI});
    r0 = handMadeRoom(0, 0, 1, 7);
    r1 = handMadeRoom(1, 2, 0, 11);
    kb_star = hm::kbStar(hm::loadRoomObjectCsv(std::string(AOS_SOURCE_DIR) + "/data/kb/kb.csv"), 40.0);
  }
  std::vector<const hm::RoomSnapshot*> snaps() const { return {&r0, &r1, nullptr, nullptr}; }
  hm::TopologicalMapAnswer full(int object) const {
    return hm::reference::answerTopologicalMap(map, snaps(), kb_star, object, po, ao);
  }
  hm::TopologicalMapAnswer fast(int object, hm::AttributeCache* cache) const {
    return hm::answerTopologicalMap(map, snaps(), kb_star, object, po, ao, cache);
  }
};

TEST(AnswerFastPath, SameTopologicalMapAsTheFullRecomputation) {
  Home h;
  ASSERT_EQ(h.map.numRooms(), 4);
  const hm::TopologicalMapAnswer ref = h.full(25);
  // the inputs exercise every part: camera cells and Eq. 5.11, candidates, paths
  for (int r = 0; r < 2; ++r) {
    EXPECT_GT(ref.rooms[r].object_probability, 0.0);
    EXPECT_LT(ref.rooms[r].object_probability, 1.0);
    EXPECT_GT(ref.rooms[r].num_explored, 0.0);
    EXPECT_GT(ref.rooms[r].num_occupied_2d, 0.0);
    EXPECT_EQ(ref.rooms[r].unreachable_paths, 0);
    EXPECT_GT(ref.rooms[r].to_doorway_times[0], 0.0);
  }
  // without a cache, and cold with one
  expectSameAnswer(h.fast(25, nullptr), ref, "no cache");
  hm::AttributeCache cache;
  hm::TopologicalMapAnswer a = h.fast(25, &cache);
  EXPECT_EQ(a.rooms_recomputed, 2);
  EXPECT_EQ(a.geometry_recomputed, 2);
  expectSameAnswer(a, ref, "cold cache");
  // the same again: all from the cache
  a = h.fast(25, &cache);
  EXPECT_EQ(a.rooms_recomputed, 0);
  expectSameAnswer(a, ref, "cached");
  // another object: only the object-dependent part (the geometries from the cache)
  h.r0 = withObject(h.r0, 44, 3);
  h.r1 = withObject(h.r1, 44, 5);
  a = h.fast(44, &cache);
  EXPECT_EQ(a.rooms_recomputed, 2);
  EXPECT_EQ(a.geometry_recomputed, 0);
  expectSameAnswer(a, h.full(44), "another object");
  // room 0 explored: its attributes again, its geometry from the cache
  h.map.setExplored(0, true);
  a = h.fast(44, &cache);
  EXPECT_EQ(a.rooms_recomputed, 1);
  EXPECT_EQ(a.geometry_recomputed, 0);
  expectSameAnswer(a, h.full(44), "explored");
  // room 1's maps changed (more furniture, a revision): only room 1 is recomputed, whole
  for (int y = 40; y < 48; ++y)
    for (int x = 30; x < 38; ++x) h.r1.navigation.data[static_cast<std::size_t>(y * 80 + x)] = 100;
  h.r1.occupancy.pop_back();
  ++h.r1.revision;
  a = h.fast(44, &cache);
  EXPECT_EQ(a.rooms_recomputed, 1);
  EXPECT_EQ(a.geometry_recomputed, 1);
  expectSameAnswer(a, h.full(44), "room 1 changed");
  // a refined doorway pose (room 0's doorway 1; the snapshot follows the topology)
  h.map.updateDoorwayPose(1, 0, Pose2{3.975, 1.45, 0.02});
  h.r0.doorways[1].pose = Pose2{3.975, 1.45, 0.02};
  a = h.fast(44, &cache);
  EXPECT_EQ(a.geometry_recomputed, 1);
  expectSameAnswer(a, h.full(44), "doorway refined");
  // back to the first object: room 0's geometry is the refined one, room 1's the changed one
  h.r0 = withObject(h.r0, 25, 9);
  h.r1 = withObject(h.r1, 25, 13);
  a = h.fast(25, &cache);
  EXPECT_EQ(a.geometry_recomputed, 0);
  expectSameAnswer(a, h.full(25), "first object again");
  // clear(): everything recomputed, the same numbers
  cache.clear();
  a = h.fast(25, &cache);
  EXPECT_EQ(a.geometry_recomputed, 2);
  expectSameAnswer(a, h.full(25), "after clear");
}

TEST(AnswerFastPath, ObjectProbabilityMapFromBaseEqualsTheOnePieceMap) {
  Home h;
  for (const hm::RoomSnapshot* s : {&h.r0, &h.r1}) {
    const hm::RoomRegion region = hm::computeRoomRegion(*s, h.po);
    const hm::ObjectProbabilityMap ref =
        hm::reference::computeObjectProbabilityMap(*s, region, h.kb_star, 25, h.po);
    const hm::ObjectProbabilityBase base = hm::computeObjectProbabilityBase(*s, region, h.po);
    for (const hm::ObjectProbabilityMap& m :
         {hm::computeObjectProbabilityMap(*s, region, h.kb_star, 25, h.po),
          hm::objectProbabilityMapFromBase(base, *s, h.kb_star, 25, h.po)}) {
      EXPECT_EQ(m.data, ref.data);
      EXPECT_EQ(m.data_2d, ref.data_2d);
      EXPECT_EQ(m.update_counts, ref.update_counts);
      EXPECT_EQ(m.explored_columns, ref.explored_columns);
      EXPECT_EQ(m.num_explored_columns, ref.num_explored_columns);
      EXPECT_EQ(m.num_occupied_columns, ref.num_occupied_columns);
      EXPECT_EQ(m.average_room_type, ref.average_room_type);
      EXPECT_EQ(m.camera_cells, ref.camera_cells);
    }
    std::size_t nonzero = 0;
    for (float v : ref.data_2d) nonzero += v > 0.0f;
    EXPECT_GT(nonzero, 50u);
    // the same bad input, the same error
    hm::RoomSnapshot other = withObject(*s, 44, 1);
    EXPECT_THROW(hm::objectProbabilityMapFromBase(base, other, h.kb_star, 25, h.po),
                 std::invalid_argument);
    EXPECT_THROW(hm::objectProbabilityMapFromBase(base, *s, h.kb_star, 61, h.po),
                 std::invalid_argument);
  }
}

TEST(AnswerFastPath, DijkstraStoppedAtItsTargetsGivesTheirFullLengths) {
  Home h;
  const hm::PathGrid grid = hm::inflatedFreeSpace(h.r1.navigation, 0.18);
  const long source = hm::nearestPassable(grid, 0.3, 1.5, 0.5);
  ASSERT_GE(source, 0);
  const std::vector<double> full = hm::reference::pathLengths(grid, source);
  const long a = hm::nearestPassable(grid, 1.2, 1.5, 0.5), b = hm::nearestPassable(grid, 0.6, 0.8, 0.5);
  const std::vector<double> part = hm::pathLengths(grid, source, {a, b, -1});
  EXPECT_EQ(part[static_cast<std::size_t>(a)], full[static_cast<std::size_t>(a)]);
  EXPECT_EQ(part[static_cast<std::size_t>(b)], full[static_cast<std::size_t>(b)]);
  EXPECT_TRUE(std::isfinite(full[static_cast<std::size_t>(a)]));
  EXPECT_EQ(hm::pathLengths(grid, source), full);
  // stopped early: some cell the full search reached is not settled
  std::size_t unsettled = 0;
  for (std::size_t i = 0; i < full.size(); ++i) unsettled += std::isfinite(full[i]) && !(part[i] == full[i]);
  EXPECT_GT(unsettled, 0u);
  // no target: the source alone
  EXPECT_EQ(hm::pathLengths(grid, source, {-1})[static_cast<std::size_t>(source)], 0.0);
}

}  // namespace
