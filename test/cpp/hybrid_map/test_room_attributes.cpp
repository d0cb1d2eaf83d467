// Room attributes (thesis 5.5.7, Eq. 5.17-5.28) and the movement times over the grid.
#include <cmath>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/grid_paths.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_region.h"

namespace {

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

hm::RoomObjectMatrix kbStarFor(int object) {
  hm::RoomObjectMatrix k;
  k.at(0, object) = 0.01;
  k.at(25, object) = 0.04;  // corridor
  return k;
}

TEST(RoomAttributes, Eq517And521OnAThreeCellRoom) {
  hm::RoomAttributeOptions o;
  o.n_room = 10;
  o.n_min = 2;
  const std::vector<hm::WeightedProbability> explored{{0.1, 1}, {0.2, 1}, {0.05, 1}};
  // Eq. 5.17 (explored room): 1 - 0.9 * 0.8 * 0.95.
  EXPECT_NEAR(hm::totalObjectProbability(explored), 1.0 - 0.684, 1e-12);
  EXPECT_EQ(hm::numUnexploredCells(true, 3, o), 0.0);
  // Not explored: Eq. 5.18 max(10 - 3, 2) = 7 unexplored cells; P_avg all type 0, so
  // Eq. 5.19 gives KB*_{0,o} = 0.01; Eq. 5.20 (1.2 - 1 discovered neighbour) * 10 = 2
  // undiscovered cells of probability (0.01 + 0.04) / 60.
  const hm::RoomObjectMatrix k = kbStarFor(3);
  hm::RoomTypeDistribution avg{};
  avg[0] = 1.0;
  const double n_unex = hm::numUnexploredCells(false, 3, o);
  const double n_undis = hm::numUndiscoveredCells(false, avg, 1, o);
  const double p_unex = hm::unexploredCellProbability(avg, k, 3);
  const double p_undis = hm::undiscoveredCellProbability(k, 3);
  EXPECT_DOUBLE_EQ(n_unex, 7.0);
  EXPECT_NEAR(n_undis, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(p_unex, 0.01);
  EXPECT_NEAR(p_undis, 0.05 / 60, 1e-15);
  std::vector<hm::WeightedProbability> all = explored;
  all.push_back({p_unex, n_unex});
  all.push_back({p_undis, n_undis});
  EXPECT_NEAR(hm::totalObjectProbability(all),
              1.0 - 0.684 * std::pow(0.99, 7) * std::pow(1.0 - 0.05 / 60, 2), 1e-12);
  // A large explored part leaves N_min unexplored cells.
  EXPECT_DOUBLE_EQ(hm::numUnexploredCells(false, 50, o), 2.0);
}

TEST(RoomAttributes, CandidateShare) {
  hm::RoomAttributeOptions o;  // candidate_share 0.3, measured, n_min 200
  EXPECT_DOUBLE_EQ(hm::candidateShare(1000, 220, o), 0.22);   // the room's own share
  EXPECT_DOUBLE_EQ(hm::candidateShare(200, 80, o), 0.4);      // n_min explored: measured
  EXPECT_DOUBLE_EQ(hm::candidateShare(199, 80, o), 0.3);      // fewer: the default
  EXPECT_DOUBLE_EQ(hm::candidateShare(1000, 0, o), 0.0);      // all floor
  o.n_min = 0;
  EXPECT_DOUBLE_EQ(hm::candidateShare(0, 0, o), 0.3);         // nothing explored
  o.candidate_share_measured = false;
  EXPECT_DOUBLE_EQ(hm::candidateShare(1000, 220, o), 0.3);
  o.candidate_share = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.candidate_share = 1.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// A visited room that is not explored, from a hand-made map: 10 explored columns, 4 of them
// can hold the object (0.02 each), the rest free floor (0).
TEST(RoomAttributes, UnexploredColumnsWeighAsTheRoomsCandidateShare) {
  hm::ObjectProbabilityMap opm;
  opm.explored_columns.assign(12, 0);
  opm.data_2d.assign(12, 0.0f);
  for (int c = 0; c < 10; ++c) opm.explored_columns[static_cast<std::size_t>(c)] = 1;
  for (int c = 0; c < 4; ++c) opm.data_2d[static_cast<std::size_t>(c)] = 0.02f;
  opm.num_explored_columns = 10;
  opm.num_candidate_columns = 4;
  opm.num_occupied_columns = 4;
  opm.average_room_type[0] = 1.0;
  opm.camera_cells = 10;
  const hm::RoomObjectMatrix k = kbStarFor(3);  // KB*_{0,3} = 0.01
  hm::RoomAttributeOptions o;
  o.n_room = 30;
  o.n_min = 5;
  const hm::RoomMovement none;
  const hm::RoomAttributes a = hm::computeRoomAttributes(opm, none, 1, false, 1, k, 3, o);
  // Eq. 5.18: max(30 - 10, 5) = 20 unexplored columns; share 4 / 10 = 0.4: 8 cells of
  // KB* 0.01 (Eq. 5.19). Eq. 5.20: (1.2 - 1) * 30 = 6 undiscovered columns at the default
  // share 0.3: 1.8 cells of 0.05 / 60.
  const double p02 = static_cast<double>(0.02f);
  EXPECT_DOUBLE_EQ(a.num_unexplored, 20.0);
  EXPECT_NEAR(a.num_undiscovered, 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.candidate_share, 0.4);
  EXPECT_NEAR(a.object_probability,
              1.0 - std::pow(1.0 - p02, 4) * std::pow(0.99, 8) * std::pow(1.0 - 0.05 / 60, 1.8),
              1e-12);
  // The thesis (every column a cell): 20 and 6 cells.
  o.candidate_share = 1.0;
  o.candidate_share_measured = false;
  const hm::RoomAttributes t = hm::computeRoomAttributes(opm, none, 1, false, 1, k, 3, o);
  EXPECT_NEAR(t.object_probability,
              1.0 - std::pow(1.0 - p02, 4) * std::pow(0.99, 20) * std::pow(1.0 - 0.05 / 60, 6),
              1e-12);
  // Explored, the share does not matter: the explored columns alone.
  const hm::RoomAttributes e = hm::computeRoomAttributes(opm, none, 1, true, 1, k, 3, o);
  EXPECT_NEAR(e.object_probability, 1.0 - std::pow(1.0 - p02, 4), 1e-12);
}

TEST(RoomAttributes, Eq520CorridorsHaveMoreNeighbours) {
  hm::RoomAttributeOptions o;  // n_room 2000, N_adj 6 / 1.2
  hm::RoomTypeDistribution avg{};
  avg[25] = 0.5;  // corridor
  avg[3] = 0.5;
  // 0.5 * 6 + 0.5 * 1.2 = 3.6 expected neighbours, 2 known: 1.6 * 2000.
  EXPECT_NEAR(hm::numUndiscoveredCells(false, avg, 2, o), 3200.0, 1e-9);
  EXPECT_EQ(hm::numUndiscoveredCells(false, avg, 4, o), 0.0);  // never negative
  EXPECT_EQ(hm::numUndiscoveredCells(true, avg, 0, o), 0.0);
}

TEST(RoomAttributes, Eq522SearchTime) {
  hm::RoomAttributeOptions o;  // T_c 0.5, T_room 120, T_min 30
  EXPECT_DOUBLE_EQ(hm::fullSearchTime(true, 100, o), 50.0);
  EXPECT_DOUBLE_EQ(hm::fullSearchTime(false, 100, o), 120.0);  // max(120, 50 + 30)
  EXPECT_DOUBLE_EQ(hm::fullSearchTime(false, 300, o), 180.0);  // max(120, 150 + 30)
}

TEST(RoomAttributes, Eq527And528OnAHandMadeList) {
  // Four cells, T_r = 20 s, 10 s steps: two cells per step, sorted 0.5, 0.4 | 0.2, 0.1.
  // q1 = 1 - 0.5 * 0.6 = 0.7, q2 = 1 - 0.8 * 0.9 = 0.28; P1 = 0.7, P2 = 0.3 * 0.28 = 0.084;
  // P_r = 0.784; E = 0.7 * 10 + 0.084 * 20 + 0.216 * 20 = 13.
  const std::vector<hm::WeightedProbability> cells{{0.5, 1}, {0.2, 1}, {0.1, 1}, {0.4, 1}};
  hm::SearchTimeDistribution d = hm::expectedSearchTime(cells, 20.0, 10.0);
  ASSERT_EQ(d.step_probability.size(), 2u);
  EXPECT_NEAR(d.step_probability[0], 0.7, 1e-12);
  EXPECT_NEAR(d.step_probability[1], 0.084, 1e-12);
  EXPECT_DOUBLE_EQ(d.step_end[1], 20.0);
  EXPECT_NEAR(d.object_probability, 0.784, 1e-12);
  EXPECT_NEAR(d.object_probability, hm::totalObjectProbability(cells), 1e-12);  // Eq. 5.25
  EXPECT_NEAR(d.expected, 13.0, 1e-12);
  // T_r = 15 s: steps end at 10 and 15 s and hold 4 * 10/15 and 4 * 5/15 cells: the first
  // gets 0.5, 0.4 and 2/3 of the 0.2 cell.
  d = hm::expectedSearchTime(cells, 15.0, 10.0);
  const double q1 = 1.0 - 0.5 * 0.6 * std::pow(0.8, 2.0 / 3.0);
  const double q2 = 1.0 - std::pow(0.8, 1.0 / 3.0) * 0.9;
  ASSERT_EQ(d.step_probability.size(), 2u);
  EXPECT_NEAR(d.step_probability[0], q1, 1e-12);
  EXPECT_NEAR(d.step_probability[1], (1.0 - q1) * q2, 1e-12);
  EXPECT_NEAR(d.object_probability, 0.784, 1e-12);
  EXPECT_NEAR(d.expected, q1 * 10.0 + (1.0 - q1) * q2 * 15.0 + 0.216 * 15.0, 1e-12);
  EXPECT_LE(d.expected, 15.0);
  // An empty room searched in no time.
  d = hm::expectedSearchTime({}, 0.0, 10.0);
  EXPECT_EQ(d.expected, 0.0);
  EXPECT_THROW(hm::expectedSearchTime(cells, 10.0, 0.0), std::invalid_argument);
}

TEST(GridPaths, DijkstraAroundAWall) {
  // 5 x 5 cells of 1 m, a wall in column 2 over rows 0-3: from (0, 0) to (4, 0) through
  // the gap at (2, 4): 2 diagonals + 2 straight steps each way = 4 sqrt(2) + 4 m.
  aos::slam::TernaryMap nav;
  nav.width = nav.height = 5;
  nav.resolution = 1.0;
  nav.data.assign(25, 0);
  for (int y = 0; y < 4; ++y) nav.data[static_cast<std::size_t>(y * 5 + 2)] = 100;
  const hm::PathGrid g = hm::inflatedFreeSpace(nav, 0.0);
  const std::vector<double> d = hm::pathLengths(g, 0);
  EXPECT_NEAR(d[4], 4.0 * std::sqrt(2.0) + 4.0, 1e-12);
  EXPECT_NEAR(d[2 * 5 + 1], 1.0 + std::sqrt(2.0), 1e-12);  // (1, 2): a diagonal, a step
  nav.data[4 * 5 + 2] = 100;               // close the gap
  const std::vector<double> d2 = hm::pathLengths(hm::inflatedFreeSpace(nav, 0.0), 0);
  EXPECT_TRUE(std::isinf(d2[4]));
  // Inflation: radius 1 m blocks the 4-neighbours of an obstacle, not the diagonals.
  nav.data.assign(25, 0);
  nav.data[12] = 100;
  const hm::PathGrid gi = hm::inflatedFreeSpace(nav, 1.0);
  EXPECT_EQ(gi.passable[12], 0);
  EXPECT_EQ(gi.passable[7], 0);
  EXPECT_EQ(gi.passable[6], 1);
  EXPECT_EQ(hm::nearestPassable(gi, 2.5, 2.5, 0.9), -1);
  EXPECT_EQ(hm::nearestPassable(gi, 2.5, 2.5, 1.5), 6);  // nearest, lowest index on ties
}

// A 3.2 m x 2.0 m room at 0.05 m with walls all round and 0.5 m openings (rows 15-24) in
// the left and right walls, doorways at their centres facing out.
hm::RoomSnapshot corridorRoom() {
  hm::RoomSnapshot s;
  s.room_id = 1;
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
  s.doorways = {{4, Pose2{0.025, 1.0, M_PI}}, {7, Pose2{3.175, 1.0, 0.0}}};
  s.robot_pose = Pose2{1.0, 1.0, 0.0};
  s.voxels.resolution = 0.1;
  s.voxels.size_x = 32;
  s.voxels.size_y = 20;
  s.voxels.size_z = 2;
  s.object_id = 5;
  return s;
}

TEST(RoomAttributes, MovementTimesArePathsOverTheGrid) {
  const hm::RoomSnapshot s = corridorRoom();
  const hm::ObjectProbabilityOptions po;
  hm::RoomAttributeOptions o;  // 0.2 m/s, radius 0.18 m
  const hm::RoomRegion region = hm::computeRoomRegion(s, po);
  const hm::RoomObjectMatrix k = kbStarFor(5);
  const hm::ObjectProbabilityMap opm = hm::computeObjectProbabilityMap(s, region, k, 5, po);
  const std::vector<hm::RoomDoorway> doors{{4, s.doorways[0].pose}, {7, s.doorways[1].pose}};
  const hm::RoomAttributes a = hm::computeRoomAttributes(s, region, opm, true, 2, doors, k, 5, o);
  EXPECT_EQ(a.unreachable_paths, 0);
  ASSERT_EQ(a.doorways, (std::vector<int>{4, 7}));
  // The free cells' centre of mass is (1.6, 1.0); the nearest passable cell (31, 19)
  // (lowest index of four at equal distance). Doorways snap to row 19 of columns 0 and 63.
  // Straight along row 19: 31 cells (1.55 m) and 32 cells (1.6 m); doorway to doorway
  // 63 cells (3.15 m). At 0.2 m/s:
  EXPECT_NEAR(a.to_doorway_times[0], 1.55 / 0.2, 1e-9);
  EXPECT_NEAR(a.to_doorway_times[1], 1.60 / 0.2, 1e-9);
  EXPECT_NEAR(a.traverse_times[0][1], 3.15 / 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(a.traverse_times[0][1], a.traverse_times[1][0]);
  EXPECT_EQ(a.traverse_times[0][0], 0.0);
  // Explored room: P_r from its columns only, T_r = T_c * occupied columns; no camera.
  EXPECT_EQ(a.num_unexplored, 0.0);
  EXPECT_TRUE(a.room_type_probabilities.empty());
  EXPECT_EQ(a.dominant_room_type, -1);
  EXPECT_DOUBLE_EQ(a.search_time, 0.5 * a.num_occupied_2d);
  EXPECT_GT(a.num_occupied_2d, 0.0);
  EXPECT_GT(a.object_probability, 0.0);
  EXPECT_LT(a.object_probability, 1.0);
  EXPECT_LE(a.expected_search_time, a.search_time);
  // A box across the middle (rows 10-29) forces a detour: longer than the straight line.
  hm::RoomSnapshot b = s;
  for (int y = 10; y < 30; ++y) b.navigation.data[static_cast<std::size_t>(y * 64 + 40)] = 100;
  const hm::RoomRegion rb = hm::computeRoomRegion(b, po);
  const hm::RoomAttributes ab = hm::computeRoomAttributes(
      b, rb, hm::computeObjectProbabilityMap(b, rb, k, 5, po), true, 2, doors, k, 5, o);
  EXPECT_GT(ab.traverse_times[0][1], 3.15 / 0.2 + 1.0);
  EXPECT_EQ(ab.unreachable_paths, 0);
  // Closing the gaps (inflated, the 0.18 m robot no longer fits) leaves the straight line,
  // counted as unreachable (to_doorway from the centre reaches one doorway only).
  for (int y = 1; y < 39; ++y) b.navigation.data[static_cast<std::size_t>(y * 64 + 40)] = 100;
  const hm::RoomRegion rc = hm::computeRoomRegion(b, po);
  const hm::RoomAttributes ac = hm::computeRoomAttributes(
      b, rc, hm::computeObjectProbabilityMap(b, rc, k, 5, po), true, 2, doors, k, 5, o);
  EXPECT_NEAR(ac.traverse_times[0][1], 3.15 / 0.2, 1e-9);
  EXPECT_EQ(ac.unreachable_paths, 2);
}

TEST(RoomAttributes, UnvisitedRoomsAreOptimistic) {
  hm::RoomAttributeOptions o;
  const hm::RoomObjectMatrix k = kbStarFor(2);  // best type for object 2: corridor
  const hm::RoomAttributes a = hm::unvisitedRoomAttributes(3, 1, {6}, k, 2, o);
  EXPECT_FALSE(a.visited);
  EXPECT_FALSE(a.explored);
  // A corridor: N_unex = 2000, N_undis = (6 - 1) * 2000 = 10000 columns, each weighing the
  // candidate share 0.3: 600 and 3000 cells.
  EXPECT_DOUBLE_EQ(a.num_unexplored, 2000.0);
  EXPECT_DOUBLE_EQ(a.num_undiscovered, 10000.0);
  EXPECT_DOUBLE_EQ(a.candidate_share, 0.3);
  EXPECT_NEAR(a.object_probability,
              1.0 - std::pow(0.96, 600) * std::pow(1.0 - 0.05 / 60, 3000), 1e-12);
  o.candidate_share = 1.0;  // the thesis
  EXPECT_NEAR(hm::unvisitedRoomAttributes(3, 1, {6}, k, 2, o).object_probability,
              1.0 - std::pow(0.96, 2000) * std::pow(1.0 - 0.05 / 60, 10000), 1e-12);
  EXPECT_DOUBLE_EQ(a.search_time, 120.0);
  EXPECT_LE(a.expected_search_time, a.search_time);
  EXPECT_EQ(a.to_doorway_times, std::vector<double>{0.0});
  EXPECT_THROW(hm::unvisitedRoomAttributes(3, 1, {6}, k, -1, o), std::invalid_argument);
}

}  // namespace
