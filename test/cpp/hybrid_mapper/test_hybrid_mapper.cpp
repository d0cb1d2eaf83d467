// HybridMapper: a synthetic drive through a doorway and back. Motion noise is off, no scan
// after the first is due and no scan match is accepted, so every particle pose is the
// odometry carried through the room transforms, and the expectations are worked by hand
// (Eq. 5.16 with 3 x 3 homogeneous matrices written out here, not the library's).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "../slam/synthetic_room.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_mapper/hybrid_mapper.h"

namespace aos {
namespace hybrid_mapper {
namespace {

using slam::Pose2;

// ---- independent rigid-transform arithmetic for the expectations ---------------------------
using Mat3 = std::array<double, 9>;
Mat3 mat(const Pose2& p) {
  const double c = std::cos(p.theta), s = std::sin(p.theta);
  return {c, -s, p.x, s, c, p.y, 0, 0, 1};
}
Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return r;
}
Mat3 inv(const Mat3& m) {  // [R t]^-1 = [R^T, -R^T t]
  return {m[0], m[3], -(m[0] * m[2] + m[3] * m[5]),
          m[1], m[4], -(m[1] * m[2] + m[4] * m[5]), 0, 0, 1};
}
Pose2 pose(const Mat3& m) { return {m[2], m[5], std::atan2(m[3], m[0])}; }
const Mat3 kFlip = mat({0.0, 0.0, M_PI});
/// Eq. 5.16: P_new = P_D_new T_flip P_D_old^-1 P_old (the transform without P_old).
Mat3 eq516(const Pose2& door_old, const Pose2& door_new) {
  return mul(mul(mat(door_new), kFlip), inv(mat(door_old)));
}

void expectPose(const Pose2& got, const Pose2& want, double tol, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, tol) << what;
  EXPECT_NEAR(got.y, want.y, tol) << what;
  EXPECT_NEAR(slam::wrapAngle(got.theta - want.theta), 0.0, tol) << what;
}

// ---- fixture -----------------------------------------------------------------------------
const slam::testing::Room kWorld{-3.0, -2.0, 4.0, 2.0, 2.5, 1.0, 3.0, 1.5, true};

HybridMapperOptions options() {
  HybridMapperOptions o;
  o.mapping.particles = 3;
  o.slam.particles = 3;
  o.slam.motion = {0.0, 0.0, 0.0, 0.0};
  o.slam.linear_update = 100.0;  // only the first scan (and a re-entry) is processed
  o.slam.angular_update = 100.0;
  o.slam.minimum_score = 1e12;   // no match accepted: poses follow the odometry exactly
  o.slam.matcher.max_range = 10.0;
  o.slam.matcher.max_urange = 10.0;
  o.slam.seed = 5;
  return o;
}

std::unique_ptr<HybridMapper> makeMapper(const HybridMapperOptions& o = options()) {
  const std::string dir = std::string(AOS_SOURCE_DIR) + "/data/kb/";
  auto model = std::make_shared<mapping::RoomTypeSensorModel>(
      mapping::loadRoomTypeSensorModel(dir + "room_type_sensor_model.csv"));
  return std::make_unique<HybridMapper>(o, model, hybrid_map::loadRoomObjectCsv(dir + "kb.csv"));
}

// The robot's true pose is its odometry (the world frame is room 0's frame).
bool scanAt(HybridMapper& m, const Pose2& odom, double stamp) {
  return m.addScan(slam::testing::castScan(kWorld, odom), odom, stamp);
}

TEST(HybridMapper, DoorwayCreatesTheRoomBehindAtOnceAndIsReportedOnce) {
  auto m = makeMapper();
  EXPECT_FALSE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {}));  // before the first scan
  EXPECT_EQ(m->staleDrops(), 1u);
  EXPECT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.05, {0.0, 0.0, 0.0}));
  std::vector<DoorwayFound> e = m->takeDoorwayEvents();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].doorway, 0);
  EXPECT_EQ(e[0].room, 0);
  EXPECT_EQ(e[0].other_room, 1);
  EXPECT_FALSE(e[0].loop_closed);
  expectPose(e[0].pose, {1.0, 0.0, 0.0}, 1e-12, "event pose");
  const hybrid_map::TopologicalMap& t = m->topology();
  ASSERT_EQ(t.numRooms(), 2);
  EXPECT_FALSE(t.room(1).visited);
  EXPECT_EQ(t.doorway(0).room2, 1);
  expectPose(t.doorway(0).pose2, {1.0, 0.0, M_PI}, 1e-12, "flipped in the room behind");
  EXPECT_EQ(m->roomMapper(1), nullptr);

  // the same doorway again: no event, no room; its pose is the running average over the
  // window of 10, whose slots a new doorway fills with its first detection: nine times
  // (1, 0, 0) and once (1.02, 0.01, 0.02): x = 10.02 / 10, y = 0.01 / 10, the circular
  // mean atan2(sin 0.02, 9 + cos 0.02)
  ASSERT_TRUE(m->processDoorways({{1.02, 0.01, 0.02}}, 0.1, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(m->takeDoorwayEvents().empty());
  EXPECT_EQ(m->topology().numRooms(), 2);
  EXPECT_EQ(m->topology().numDoorways(), 1);
  const Pose2 averaged{1.002, 0.001, std::atan2(std::sin(0.02), 9.0 + std::cos(0.02))};
  expectPose(m->topology().doorway(0).pose1, averaged, 1e-9, "averaged pose");
  // still unvisited behind: its side follows, flipped
  expectPose(m->topology().doorway(0).pose2, {averaged.x, averaged.y, averaged.theta + M_PI},
             1e-9, "follows");

  // a second doorway elsewhere: room 2
  ASSERT_TRUE(m->processDoorways({{-2.0, 1.0, M_PI / 2}}, 0.2, {0.0, 0.0, 0.0}));
  e = m->takeDoorwayEvents();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].doorway, 1);
  EXPECT_EQ(e[0].other_room, 2);
  EXPECT_EQ(m->topology().numRooms(), 3);
  EXPECT_TRUE(m->takeDoorwayEvents().empty());
}

// As door_detection reported a doorway in home (setting 4 of table 7.3): beside the robot,
// its normal almost across the heading and turned toward the robot by the +x rule (84 deg).
// Facing 84 deg, the robot at the origin would lie -(0.38 cos 84 - 0.71 sin 84) = 0.666 m
// through it, 0.805 m from it: passed at once, a switch into the room behind while still in
// this one. A doorway the topology does not know faces away from the robot instead.
TEST(HybridMapper, ANewDoorwayBesideTheRobotFacesAwayFromIt) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  const double a = 84.0 * M_PI / 180.0;
  EXPECT_GT(-(0.38 * std::cos(a) - 0.71 * std::sin(a)), 0.2);  // the case: through it
  ASSERT_TRUE(m->processDoorways({{0.38, -0.71, a}}, 0.05, {0.0, 0.0, 0.0}));
  ASSERT_EQ(m->takeDoorwayEvents().size(), 1u);
  EXPECT_EQ(m->doorwaysTurnedAway(), 1u);
  expectPose(m->topology().doorway(0).pose1, {0.38, -0.71, a - M_PI}, 1e-12, "faces away");
  scanAt(*m, {0.0, 0.0, 0.0}, 1.0);
  EXPECT_EQ(m->currentRoom(), 0);
  EXPECT_TRUE(m->takeRoomTransitions().empty());
  // the next detection (87 deg by the +x rule) is the same doorway, turned to agree
  ASSERT_TRUE(m->processDoorways({{0.27, -0.70, 87.0 * M_PI / 180.0}}, 1.05, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(m->takeDoorwayEvents().empty());
  EXPECT_EQ(m->topology().numDoorways(), 1);
  EXPECT_EQ(m->doorwaysTurnedAway(), 1u);
  EXPECT_LT(std::fabs(slam::wrapAngle(m->topology().doorway(0).pose1.theta - (a - M_PI))), 0.01);
  // through it for real: 0.3 m beyond the doorway along its normal (-0.105, -0.995)
  const Pose2 beyond{0.38 + 0.3 * std::cos(a - M_PI), -0.71 + 0.3 * std::sin(a - M_PI), a - M_PI};
  scanAt(*m, beyond, 2.0);
  EXPECT_EQ(m->currentRoom(), 1);
  // a doorway ahead keeps the +x rule's direction (no turn)
  auto ahead = makeMapper();
  ASSERT_TRUE(scanAt(*ahead, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(ahead->processDoorways({{1.0, 0.3, 0.2}}, 0.05, {0.0, 0.0, 0.0}));
  EXPECT_EQ(ahead->doorwaysTurnedAway(), 0u);
  expectPose(ahead->topology().doorway(0).pose1, {1.0, 0.3, 0.2}, 1e-12, "ahead");
}

TEST(HybridMapper, SwitchBeyondPointTwoMetresAndBackOnlyThroughTheHysteresis) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  m->takeDoorwayEvents();

  scanAt(*m, {1.15, 0.0, 0.0}, 1.0);  // 0.15 m beyond: not passed
  EXPECT_EQ(m->currentRoom(), 0);
  EXPECT_TRUE(m->takeRoomTransitions().empty());

  const mapping::RoomMapper* room0 = m->roomMapper(0);
  const std::size_t best0 = room0->bestParticleIndex();
  const octomap::OcTree* best_tree = &room0->maps(best0).octo.tree();
  const Pose2 m2o_before = m->mapToOdom();

  scanAt(*m, {1.21, 0.0, 0.0}, 2.0);  // 0.21 m beyond, 0.21 m away: passed
  EXPECT_EQ(m->currentRoom(), 1);
  std::vector<RoomTransition> tr = m->takeRoomTransitions();
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_EQ(tr[0].old_room, 0);
  EXPECT_EQ(tr[0].new_room, 1);
  EXPECT_EQ(tr[0].doorway, 0);
  EXPECT_TRUE(tr[0].fresh_room);
  EXPECT_DOUBLE_EQ(tr[0].stamp, 2.0);
  // Eq. 5.16 with door_old (1, 0, 0), door_new (1, 0, pi): the identity (the unvisited
  // room's frame coincides with the old one)
  const Mat3 t01 = eq516({1.0, 0.0, 0.0}, {1.0, 0.0, M_PI});
  expectPose(tr[0].old_to_new, pose(t01), 1e-12, "old_to_new");
  EXPECT_TRUE(m->takeRoomTransitions().empty());  // reported once
  EXPECT_TRUE(m->topology().room(1).visited);

  // the new filter: every particle at Eq. 5.16 of the old best pose
  const mapping::RoomMapper* room1 = m->roomMapper(1);
  ASSERT_NE(room1, nullptr);
  EXPECT_EQ(room1->particleCount(), 3u);
  const Pose2 want = pose(mul(t01, mat({1.21, 0.0, 0.0})));
  for (std::size_t i = 0; i < room1->particleCount(); ++i)
    expectPose(room1->slam().particle(i).pose, want, 1e-12, "new room particle");
  EXPECT_EQ(room1->slam().processedScans(), 1u);  // the switching scan is its first
  // the old room keeps only its best particle: every particle is a copy of it
  for (std::size_t i = 0; i < room0->particleCount(); ++i)
    EXPECT_EQ(&room0->maps(i).octo.tree(), best_tree) << i;
  // map -> odom continuous: old_to_new (+) the old one
  expectPose(m->mapToOdom(), pose(mul(t01, mat(m2o_before))), 1e-12, "map -> odom");

  // back: in room 1 the doorway faces out of room 1 at (1, 0, pi); 0.15 m through it
  // (x = 0.85) is not a pass, 0.21 m (x = 0.79) is
  scanAt(*m, {1.0, 0.0, 0.0}, 3.0);
  scanAt(*m, {0.85, 0.0, 0.0}, 4.0);
  EXPECT_EQ(m->currentRoom(), 1);
  EXPECT_TRUE(m->takeRoomTransitions().empty());
  const std::size_t processed0 = room0->slam().processedScans();
  scanAt(*m, {0.79, 0.0, 0.0}, 5.0);
  EXPECT_EQ(m->currentRoom(), 0);
  tr = m->takeRoomTransitions();
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_EQ(tr[0].old_room, 1);
  EXPECT_EQ(tr[0].new_room, 0);
  EXPECT_FALSE(tr[0].fresh_room);
  // re-entry: the known room's best particle duplicated (its maps), moved to Eq. 5.16 of
  // room 1's best pose, and this scan processed at once
  EXPECT_EQ(m->roomMapper(0), room0);
  for (std::size_t i = 0; i < room0->particleCount(); ++i) {
    EXPECT_EQ(&room0->maps(i).octo.tree(), best_tree) << i;
    expectPose(room0->slam().particle(i).pose, {0.79, 0.0, 0.0}, 1e-12, "re-entered");
  }
  EXPECT_EQ(room0->slam().processedScans(), processed0 + 1);
  expectPose(m->mapToOdom(), {0.0, 0.0, 0.0}, 1e-12, "map -> odom back in room 0");
}

TEST(HybridMapper, ReenteringAKnownRoomFollowsEq516OfTheRefinedDoorway) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  scanAt(*m, {1.21, 0.0, 0.0}, 1.0);
  ASSERT_EQ(m->currentRoom(), 1);
  m->takeRoomTransitions();
  m->takeDoorwayEvents();

  // just through, the door camera still sees the passed doorway behind, facing the robot's
  // +x (into room 1): the same doorway (0.21 m from its pose here), turned round to face
  // out of room 1: no new room, no change
  ASSERT_TRUE(m->processDoorways({{-0.21, 0.0, 0.0}}, 1.05, {1.21, 0.0, 0.0}));
  EXPECT_TRUE(m->takeDoorwayEvents().empty());
  EXPECT_EQ(m->topology().numRooms(), 2);
  expectPose(m->topology().doorway(0).pose2, {1.0, 0.0, M_PI}, 1e-12, "far side ignored");

  // in room 1, turned round, the robot sees the doorway facing out of room 1 a little off
  // the flipped pose: (1.05, 0.02, pi + 0.05). Room 1's doorway map averages it with the
  // window of 10 the first detection (1, 0, pi) filled: x = (9 + 1.05) / 10,
  // y = 0.02 / 10, angle pi + atan2(sin 0.05, 9 + cos 0.05)
  const Pose2 robot{1.5, 0.0, M_PI};
  scanAt(*m, robot, 2.0);
  const Pose2 seen{1.05, 0.02, M_PI + 0.05};
  ASSERT_TRUE(m->processDoorways({slam::relative(robot, seen)}, 2.1, robot));
  EXPECT_TRUE(m->takeDoorwayEvents().empty());  // the passed doorway, not a new one
  ASSERT_EQ(m->topology().numDoorways(), 1);
  const Pose2 door1{1.005, 0.002, M_PI + std::atan2(std::sin(0.05), 9.0 + std::cos(0.05))};
  expectPose(m->topology().doorway(0).pose2, door1, 1e-9, "refined in room 1");
  expectPose(m->topology().doorway(0).pose1, {1.0, 0.0, 0.0}, 1e-12, "room 0 keeps its pose");

  // along the doorway's axis (angle a = door1.theta - pi = 0.0055) the robot at (0.9, 0)
  // is 0.105 cos a + 0.002 sin a = 0.105 m through it: no switch
  scanAt(*m, {0.9, 0.0, M_PI}, 3.0);
  EXPECT_EQ(m->currentRoom(), 1);
  const Pose2 p_old{0.78, 0.0, M_PI};  // 0.225 cos a + 0.002 sin a = 0.225 m: passed
  scanAt(*m, p_old, 4.0);
  ASSERT_EQ(m->currentRoom(), 0);
  const std::vector<RoomTransition> tr = m->takeRoomTransitions();
  ASSERT_EQ(tr.size(), 1u);
  const Mat3 t10 = eq516(door1, {1.0, 0.0, 0.0});
  expectPose(tr[0].old_to_new, pose(t10), 1e-9, "old_to_new");
  const Pose2 want = pose(mul(t10, mat(p_old)));
  const mapping::RoomMapper* room0 = m->roomMapper(0);
  for (std::size_t i = 0; i < room0->particleCount(); ++i)
    expectPose(room0->slam().particle(i).pose, want, 1e-9, "Eq. 5.16 in room 0");
  // map -> odom: room 1's was the identity (its poses are the odometry), now T
  expectPose(m->mapToOdom(), pose(t10), 1e-9, "map -> odom jumps by old_to_new");
}

TEST(HybridMapper, ALoopRemovesThePlaceholderRoomAndShiftsTheMappers) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  // doorway 0 (to placeholder room 1) at (-2, 1) facing +y, doorway 1 (room 2) at (1, 0)
  ASSERT_TRUE(m->processDoorways({{-2.0, 1.0, M_PI / 2}}, 0.0, {0.0, 0.0, 0.0}));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.1, {0.0, 0.0, 0.0}));
  ASSERT_EQ(m->takeDoorwayEvents().size(), 2u);
  scanAt(*m, {1.21, 0.0, 0.0}, 1.0);
  ASSERT_EQ(m->currentRoom(), 2);
  const mapping::RoomMapper* entered = m->roomMapper(2);
  const std::uint64_t rev = m->revision(2);
  // from room 2 (its frame is room 0's: Eq. 5.16 of doorway 1 is the identity) a doorway at
  // (-2, 1) facing -y, away from the robot at y = 1.5: flipped it is doorway 0's pose in
  // room 0, so it closes the loop
  const Pose2 robot{1.5, 1.5, 0.0};
  scanAt(*m, robot, 2.0);
  ASSERT_TRUE(m->processDoorways({slam::relative(robot, {-2.0, 1.0, -M_PI / 2})}, 2.1, robot));
  const std::vector<DoorwayFound> e = m->takeDoorwayEvents();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(e[0].loop_closed);
  EXPECT_EQ(e[0].doorway, 0);
  EXPECT_EQ(e[0].removed_room, 1);
  EXPECT_EQ(e[0].room, 1);        // room 2 is room 1 now
  EXPECT_EQ(e[0].other_room, 0);
  EXPECT_EQ(m->topology().numRooms(), 2);
  EXPECT_EQ(m->currentRoom(), 1);
  EXPECT_EQ(m->roomMapper(1), entered);
  EXPECT_EQ(m->roomMapper(2), nullptr);
  EXPECT_GE(m->revision(1), rev);
  EXPECT_EQ(m->revision(2), 0u);
  const auto s = m->snapshot(1, 3);
  EXPECT_EQ(s->room_id, 1);
  ASSERT_EQ(s->doorways.size(), 2u);  // doorway 1 (entered by) and doorway 0 (the loop)
  EXPECT_EQ(s->doorways[0].id, 1);
  EXPECT_EQ(s->doorways[1].id, 0);
  EXPECT_EQ(m->topologicalMapAnswer(3).rooms.size(), 2u);
}

// Room 0's map from its one scan at the origin (facing +x, 180 deg): the wall x = 4 is hit
// by the beam along y = 0, so a point beyond it is out of sight; (3, -1) is in sight at
// hypot(3, 1) = 3.1623 m, and out of reach at 3 m.
TEST(HybridMapper, PathDistanceInSightStopsAtOccupiedCells) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  const slam::TiledGrid& grid = m->roomMapper(0)->slam().particle(0).grid;
  const std::vector<Pose2> path{{0.0, 0.0, 0.0}, {-5.0, 0.0, 0.0}};
  EXPECT_NEAR(pathDistanceInSight(grid, path, {3.0, -1.0, 0.0}, 5.0, 0.25), std::hypot(3.0, 1.0),
              1e-12);
  EXPECT_TRUE(std::isinf(pathDistanceInSight(grid, path, {3.0, -1.0, 0.0}, 3.0, 0.25)));
  EXPECT_TRUE(std::isinf(pathDistanceInSight(grid, path, {4.3, 0.02, 0.0}, 5.0, 0.25)));
  // the segment (3, -1) -> (0, 0) crosses x = 1.5 at y = -0.5: through the opening of a
  // doorway at (1.5, -0.3) (0.2 m off its centre, half width 0.6), beside one at (1.5, 1.5)
  EXPECT_TRUE(std::isinf(pathDistanceInSight(grid, path, {3.0, -1.0, 0.0}, 5.0, 0.25,
                                             {{1.5, -0.3, 0.0}}, 0.6)));
  EXPECT_TRUE(std::isinf(pathDistanceInSight(grid, path, {3.0, -1.0, 0.0}, 5.0, 0.25,
                                             {{1.5, -0.3, M_PI}}, 0.6)));  // either facing
  EXPECT_NEAR(pathDistanceInSight(grid, path, {3.0, -1.0, 0.0}, 5.0, 0.25,
                                  {{1.5, 1.5, 0.0}}, 0.6), std::hypot(3.0, 1.0), 1e-12);
  // behind the scan (x < 0) every cell is unknown, which lets the sight through; (-5, 0)
  // is 4.72 m away, out of reach: the origin at 0.5 m
  EXPECT_NEAR(pathDistanceInSight(grid, path, {-0.3, 0.4, 0.0}, 0.55, 0.25), 0.5, 1e-12);
}

// Room 0 -> room 1 (frame = room 0's) through doorway 0 at (1, 0); in room 1 a doorway at
// (0.4, 0.3) facing -x (0.67 m from doorway 0: another one) that room 0 never saw makes
// unvisited room 2 behind it. The robot passes it at (0.19, 0.3): carried into room 0 (the
// identity: doorway 0 unrefined) it lies hypot(0.19, 0.3) = 0.355 m from room 0's path
// (its scan at the origin; the pose it left by, 0.21 m through doorway 0, is room 1's), on
// the same side of both doorways and in sight. Within known_room_distance 1 m the switch
// enters room 0 and room 2 is removed; within 0.3 m it starts room 2 (the thesis).
TEST(HybridMapper, PassingIntoAPlaceholderWhereTheRobotStoodInAKnownRoomEntersIt) {
  for (const double reach : {1.0, 0.3}) {
    HybridMapperOptions o = options();
    o.topology.known_room_distance = reach;
    auto m = makeMapper(o);
    ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
    ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
    scanAt(*m, {1.21, 0.0, 0.0}, 1.0);
    ASSERT_EQ(m->currentRoom(), 1);
    const Pose2 robot{1.5, 0.0, M_PI};
    scanAt(*m, robot, 2.0);
    ASSERT_TRUE(m->processDoorways({slam::relative(robot, {0.4, 0.3, M_PI})}, 2.1, robot));
    ASSERT_EQ(m->topology().numRooms(), 3);
    ASSERT_EQ(m->topology().doorway(1).room2, 2);
    m->takeRoomTransitions();
    const mapping::RoomMapper* room0 = m->roomMapper(0);
    const Pose2 through{0.19, 0.3, M_PI};
    scanAt(*m, through, 3.0);
    const std::vector<RoomTransition> tr = m->takeRoomTransitions();
    ASSERT_EQ(tr.size(), 1u) << reach;
    EXPECT_EQ(tr[0].old_room, 1);
    EXPECT_EQ(tr[0].doorway, 1);
    if (reach == 1.0) {
      EXPECT_EQ(tr[0].new_room, 0);
      EXPECT_FALSE(tr[0].fresh_room);
      EXPECT_EQ(tr[0].joined_placeholder, 2);
      EXPECT_EQ(m->currentRoom(), 0);
      ASSERT_EQ(m->topology().numRooms(), 2);
      EXPECT_EQ(m->roomsJoined(), 1u);
      EXPECT_EQ(m->roomsRemoved(), 1u);
      const hybrid_map::Doorway& d = m->topology().doorway(1);
      EXPECT_EQ(d.room1, 1);
      EXPECT_EQ(d.room2, 0);
      expectPose(d.pose2, {0.4, 0.3, 0.0}, 1e-12, "the doorway in room 0");
      // Eq. 5.16 through (0.4, 0.3, pi) and (0.4, 0.3, 0) is the identity
      expectPose(tr[0].old_to_new, {0.0, 0.0, 0.0}, 1e-12, "old_to_new");
      EXPECT_EQ(m->roomMapper(0), room0);
      for (std::size_t i = 0; i < room0->particleCount(); ++i)
        expectPose(room0->slam().particle(i).pose, through, 1e-12, "re-entered room 0");
      EXPECT_EQ(m->topologicalMapAnswer(3).rooms.size(), 2u);
    } else {
      EXPECT_EQ(tr[0].new_room, 2);
      EXPECT_TRUE(tr[0].fresh_room);
      EXPECT_EQ(tr[0].joined_placeholder, -1);
      EXPECT_EQ(m->topology().numRooms(), 3);
      EXPECT_EQ(m->roomsJoined(), 0u);
    }
  }
}

// One-sided recognition of a loop's doorway (roomSeenBehind). Room 0 (scans processed every
// 0.5 m, no match accepted: poses are the odometry) is mapped from the origin and, when
// `north`, from (0, 0.8) and (0, 1.6) facing +y; doorway 0 at (1, 0) leads into room 1
// (its frame is room 0's: Eq. 5.16 of an unrefined doorway is the identity). In room 1 at
// (1.5, 0) the door camera finds a doorway at (0.6, 1.0) facing +y (away from the robot)
// that room 0 never saw. Carried into room 0 and flipped it is (0.6, 1.0, -pi/2); its far
// side, (0.6, 1.25), (0.6, 1.5), (0.6, 1.75), is free in room 0's map and 0.69, 0.61 and
// 0.62 m from (0, 1.6) in sight: the doorway leads into room 0, no placeholder is kept.
// Without the northern drive the nearest pose, the origin, sees those cells only through
// the doorway's own opening (the segment to (0.6, 1.25) crosses y = 1 at x = 0.48, 0.12 m
// off its centre): the room behind stays unvisited, as with known_room_sight 0.
TEST(HybridMapper, ADoorwayWhoseFarSideAKnownRoomSawFreeLeadsIntoThatRoom) {
  for (const std::string& c : {std::string("north"), std::string("origin only"),
                               std::string("off")}) {
    HybridMapperOptions o = options();
    o.slam.linear_update = 0.5;
    if (c == "off") o.topology.known_room_sight = 0.0;
    auto m = makeMapper(o);
    ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
    ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
    double t = 1.0;
    if (c != "origin only") {
      scanAt(*m, {0.0, 0.8, M_PI / 2}, t++);
      scanAt(*m, {0.0, 1.6, M_PI / 2}, t++);
      scanAt(*m, {0.5, 0.0, 0.0}, t++);
    }
    scanAt(*m, {1.21, 0.0, 0.0}, t++);
    ASSERT_EQ(m->currentRoom(), 1) << c;
    const Pose2 robot{1.5, 0.0, M_PI};
    scanAt(*m, robot, t);
    m->takeDoorwayEvents();
    ASSERT_TRUE(m->processDoorways({slam::relative(robot, {0.6, 1.0, M_PI / 2})}, t, robot));
    const std::vector<DoorwayFound> e = m->takeDoorwayEvents();
    ASSERT_EQ(e.size(), 1u) << c;
    EXPECT_EQ(e[0].doorway, 1) << c;
    EXPECT_EQ(e[0].room, 1) << c;
    expectPose(m->topology().doorway(1).pose1, {0.6, 1.0, M_PI / 2}, 1e-9, c + ": in room 1");
    if (c == "north") {
      EXPECT_TRUE(e[0].loop_closed);
      EXPECT_EQ(e[0].other_room, 0);
      EXPECT_EQ(e[0].removed_room, 2);
      EXPECT_EQ(m->topology().numRooms(), 2);
      EXPECT_EQ(m->roomsSeenBehind(), 1u);
      EXPECT_EQ(m->roomsRemoved(), 1u);
      const hybrid_map::Doorway& d = m->topology().doorway(1);
      EXPECT_EQ(d.room1, 1);
      EXPECT_EQ(d.room2, 0);
      expectPose(d.pose2, {0.6, 1.0, -M_PI / 2}, 1e-9, "the doorway in room 0");
      EXPECT_EQ(m->topologicalMapAnswer(3).rooms.size(), 2u);
    } else {
      EXPECT_FALSE(e[0].loop_closed) << c;
      EXPECT_EQ(e[0].other_room, 2) << c;
      EXPECT_EQ(m->topology().numRooms(), 3) << c;
      EXPECT_EQ(m->roomsSeenBehind(), 0u) << c;
      EXPECT_FALSE(m->topology().room(2).visited) << c;
    }
  }
}

// The same rule at a doorway turned round at a switch (the R2V loop home's case). Room 0
// has one scan, at (0, 1.1) facing +y (its map: the half plane y >= 1.1), and doorway 0 at
// (1, 0) into room 1 (frame = room 0's). In room 1, standing at (1.6, 1.5) beyond a doorway
// at (1.6, 1.0) it has not seen, the robot finds it: turned away from the robot it faces -y,
// and its far side as detected, (1.6, 0.75 .. 0.25), is unknown in room 0's map: no join,
// placeholder room 2. Driving back, 0.21 m "through" it at (1.6, 0.79), the robot stands
// 0.88 m from where it stood in room 1 (1.21, 0): the doorway is turned round to face +y,
// and its far side now, (1.6, 1.25 .. 1.75), is free in room 0's map, 1.60-1.73 m from
// (0, 1.1) in sight: the doorway leads into room 0 (pose there (1.6, 1.0, -pi/2)), the
// placeholder is removed, no switch, and a DoorwayFound tells of the loop and the removal.
TEST(HybridMapper, ADoorwayTurnedRoundAtASwitchLeadsIntoTheRoomThatSawItsFarSide) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 1.1, M_PI / 2}, 0.0));
  ASSERT_TRUE(m->processDoorways({slam::relative({0.0, 1.1, M_PI / 2}, {1.0, 0.0, 0.0})}, 0.0,
                                 {0.0, 1.1, M_PI / 2}));
  scanAt(*m, {1.21, 0.0, 0.0}, 1.0);
  ASSERT_EQ(m->currentRoom(), 1);
  ASSERT_EQ(m->takeRoomTransitions().size(), 1u);
  const Pose2 beyond{1.6, 1.5, -M_PI / 2};
  scanAt(*m, beyond, 2.0);
  m->takeDoorwayEvents();
  ASSERT_TRUE(m->processDoorways({slam::relative(beyond, {1.6, 1.0, M_PI / 2})}, 2.0, beyond));
  ASSERT_EQ(m->doorwaysTurnedAway(), 1u);
  expectPose(m->topology().doorway(1).pose1, {1.6, 1.0, -M_PI / 2}, 1e-9, "turned away");
  ASSERT_EQ(m->topology().numRooms(), 3);
  EXPECT_EQ(m->roomsSeenBehind(), 0u);
  std::vector<DoorwayFound> e = m->takeDoorwayEvents();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_FALSE(e[0].loop_closed);
  EXPECT_EQ(e[0].other_room, 2);
  scanAt(*m, {1.6, 0.79, -M_PI / 2}, 3.0);
  EXPECT_TRUE(m->takeRoomTransitions().empty());
  EXPECT_EQ(m->currentRoom(), 1);
  EXPECT_EQ(m->doorwaysTurnedAtSwitch(), 1u);
  EXPECT_EQ(m->roomsSeenBehind(), 1u);
  ASSERT_EQ(m->topology().numRooms(), 2);
  const hybrid_map::Doorway& d = m->topology().doorway(1);
  EXPECT_EQ(d.room1, 1);
  EXPECT_EQ(d.room2, 0);
  expectPose(d.pose1, {1.6, 1.0, M_PI / 2}, 1e-9, "turned round");
  expectPose(d.pose2, {1.6, 1.0, -M_PI / 2}, 1e-9, "the doorway in room 0");
  e = m->takeDoorwayEvents();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].doorway, 1);
  EXPECT_EQ(e[0].room, 1);
  EXPECT_EQ(e[0].other_room, 0);
  EXPECT_TRUE(e[0].loop_closed);
  EXPECT_EQ(e[0].removed_room, 2);
}

// The robot stood at the origin, drove to (1.7, 0) and only then found a doorway at
// (1.2, 0), behind it: faced away from the robot, it faces -x, into the room the robot
// came from. Driving back, 0.21 m "through" it at (0.99, 0) the robot stands 0.99 m from
// where it stood in this room (the origin; the way since it came within 1 m of the doorway
// is left out), with nothing between: no switch, the doorway is turned round. The next
// pass, forward to (1.41, 0), is a switch into the room behind.
TEST(HybridMapper, PassingADoorwayBackToWhereTheRobotStoodTurnsTheDoorwayRound) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  const Pose2 beyond{1.7, 0.0, M_PI};
  scanAt(*m, beyond, 1.0);
  ASSERT_TRUE(m->processDoorways({slam::relative(beyond, {1.2, 0.0, 0.0})}, 1.1, beyond));
  ASSERT_EQ(m->doorwaysTurnedAway(), 1u);
  expectPose(m->topology().doorway(0).pose1, {1.2, 0.0, M_PI}, 1e-9, "faces the way back");
  m->takeDoorwayEvents();
  scanAt(*m, {0.99, 0.0, M_PI}, 2.0);
  EXPECT_TRUE(m->takeRoomTransitions().empty());
  EXPECT_EQ(m->currentRoom(), 0);
  EXPECT_EQ(m->doorwaysTurnedAtSwitch(), 1u);
  expectPose(m->topology().doorway(0).pose1, {1.2, 0.0, 0.0}, 1e-9, "turned round");
  expectPose(m->topology().doorway(0).pose2, {1.2, 0.0, M_PI}, 1e-9, "the room behind's");
  EXPECT_EQ(m->topology().numRooms(), 2);
  scanAt(*m, {1.41, 0.0, 0.0}, 3.0);
  const std::vector<RoomTransition> tr = m->takeRoomTransitions();
  ASSERT_EQ(tr.size(), 1u);
  EXPECT_EQ(tr[0].new_room, 1);
  EXPECT_TRUE(tr[0].fresh_room);
  EXPECT_EQ(m->doorwaysTurnedAtSwitch(), 1u);
}

TEST(HybridMapper, BeforeTheFirstCloudTheViewConeIsWhatTheCameraSaw) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  mapping::VisionInput v;  // optical z along the robot's x, 1 m up
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.positions = {{1.25, 0.05, 0.55}};
  v.probabilities.assign(mapping::kObjectClasses, 0.0f);
  v.room_type_probabilities.assign(mapping::kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;
  ASSERT_TRUE(m->processVision(v, 0.1, {0.0, 0.0, 0.0}));
  ASSERT_EQ(m->currentMapper().maps(0).octo.leafCount(), 0u);  // no 3D map yet
  const auto s = m->snapshot(0, 3);
  const slam::TernaryMap& g = s->navigation;
  auto cellAt = [&](double x, double y) {
    return static_cast<std::size_t>(std::floor((y - g.origin_y) / g.resolution)) * g.width +
           static_cast<std::size_t>(std::floor((x - g.origin_x) / g.resolution));
  };
  // the cone from (0, 0) along +x, 3.5 m: 1.325 m ahead counts (it does not once a cloud
  // ended its ray at 1.05 m, the test below), behind the robot not
  EXPECT_EQ(s->camera_seen[cellAt(1.325, 0.025)], 1);
  EXPECT_NEAR(s->room_types[cellAt(1.325, 0.025) * hybrid_map::kNumRoomTypes + 38], 0.4, 1e-6);  // V_eq
  EXPECT_EQ(s->camera_seen[cellAt(-0.525, 0.025)], 0);
}

TEST(HybridMapper, SnapshotHoldsTheCellsAKnownCloudOccupied) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.5, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  auto before = m->snapshot(0, 3);
  auto cellAt = [](const slam::TernaryMap& g, double x, double y) {
    const int ix = static_cast<int>(std::floor((x - g.origin_x) / g.resolution));
    const int iy = static_cast<int>(std::floor((y - g.origin_y) / g.resolution));
    return static_cast<std::size_t>(iy) * g.width + ix;
  };
  EXPECT_EQ(before->navigation.data[cellAt(before->navigation, 1.025, 0.025)], 0);  // LIDAR: free

  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{1.05, 0.05, 0.55}};
  mapping::CloudUpdateStats stats;
  ASSERT_TRUE(m->processCloud(cloud, 0.1, {0.0, 0.0, 0.0}, &stats));
  EXPECT_EQ(stats.particles, 3u);
  mapping::VisionInput v;  // optical z along the robot's x, 1 m up
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.positions = {{1.25, 0.05, 0.55}};  // before the doorway at 1.5 m: this room's image
  v.probabilities.assign(mapping::kObjectClasses, 0.0f);
  v.probabilities[3] = 1.0f;
  v.room_type_probabilities.assign(mapping::kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;
  ASSERT_TRUE(m->processVision(v, 0.2, {0.0, 0.0, 0.0}));

  auto s = m->snapshot(0, 3);
  EXPECT_NE(s->revision, before->revision);
  EXPECT_EQ(s->room_id, 0);
  EXPECT_EQ(s->object_id, 3);
  const hybrid_map::VoxelGridGeometry& g = s->voxels;
  EXPECT_DOUBLE_EQ(g.resolution, 0.1);
  // global voxel key (floor(x / 0.1), ...) -> the snapshot's flat index
  auto voxel = [&](int kx, int ky, int kz) {
    const int x = kx - static_cast<int>(std::lround(g.origin_x / g.resolution));
    const int y = ky - static_cast<int>(std::lround(g.origin_y / g.resolution));
    const int z = kz - static_cast<int>(std::lround(g.origin_z / g.resolution));
    EXPECT_TRUE(x >= 0 && y >= 0 && z >= 0 && x < static_cast<int>(g.size_x) &&
                y < static_cast<int>(g.size_y) && z < static_cast<int>(g.size_z));
    return g.index(x, y, z);
  };
  auto find = [&](std::uint32_t index) -> const hybrid_map::OccupancyVoxel* {
    for (const auto& o : s->occupancy)
      if (o.index == index) return &o;
    return nullptr;
  };
  // the obstacle point (1.05, 0.05, 0.55): voxel (10, 0, 5), one hit: P = prob_hit 0.7
  const hybrid_map::OccupancyVoxel* hit = find(voxel(10, 0, 5));
  ASSERT_NE(hit, nullptr);
  EXPECT_NEAR(hit->p_occ, 0.7, 1e-4);
  EXPECT_FALSE(hit->ground);
  // half way along the ray from (0, 0, 1): (0.525, 0.025, 0.775), voxel (5, 0, 7), one miss
  const hybrid_map::OccupancyVoxel* miss = find(voxel(5, 0, 7));
  ASSERT_NE(miss, nullptr);
  EXPECT_NEAR(miss->p_occ, 0.4, 1e-4);
  EXPECT_EQ(find(voxel(10, 5, 5)), nullptr);  // never seen: absent
  EXPECT_EQ(s->occupancy.size(), m->currentMapper().maps(0).octo.leafCount());
  // the occupied voxel below the robot's height is projected into the navigation map
  EXPECT_EQ(s->navigation.data[cellAt(s->navigation, 1.025, 0.025)], 100);
  ASSERT_EQ(s->lidar_seen.size(), s->navigation.data.size());
  EXPECT_EQ(s->lidar_seen[cellAt(s->navigation, 1.025, 0.025)], 1);
  // the object sample at (1.25, 0.05, 0.55): voxel (12, 0, 5), Eq. 5.3-5.5 from the prior
  // 0.01 with ism = V_hit = 0.7 gives 0.7
  ASSERT_EQ(s->object_map.size(), 1u);
  EXPECT_EQ(s->object_map[0].index, voxel(12, 0, 5));
  EXPECT_NEAR(s->object_map[0].p, 0.7, 1e-6);
  // the room-type cone from (0, 0) along +x: kitchen 0.3 (V_eq) on the cloud's ray, where
  // the 3D map knows the column (0.525 m ahead); behind the robot nothing
  ASSERT_EQ(s->camera_seen.size(), s->navigation.data.size());
  const std::size_t ahead = cellAt(s->navigation, 0.525, 0.025);
  EXPECT_EQ(s->camera_seen[ahead], 1);
  EXPECT_NEAR(s->room_types[ahead * hybrid_map::kNumRoomTypes + 38], 0.4, 1e-6);  // V_eq
  EXPECT_EQ(s->camera_seen[cellAt(s->navigation, -0.525, 0.025)], 0);
  // 1.325 m ahead the cone updated the Room-Type-Map, but the ray ended at 1.05 m: the 3D
  // map does not know that column, so the camera did not see it (C_seen of Eq. 5.10)
  const mapping::RoomTypeMapper& types = m->currentMapper().maps(0).room_types;
  EXPECT_GT(types.seenCount(static_cast<int>(std::floor(1.325 / 0.05)), 0), 0);
  EXPECT_EQ(s->camera_seen[cellAt(s->navigation, 1.325, 0.025)], 0);
  ASSERT_EQ(s->doorways.size(), 1u);
  EXPECT_EQ(s->doorways[0].id, 0);
  expectPose(s->doorways[0].pose, {1.5, 0.0, 0.0}, 1e-12, "snapshot doorway");
  expectPose(s->robot_pose, {0.0, 0.0, 0.0}, 1e-12, "robot pose");
  // nothing changed: the same snapshot
  EXPECT_EQ(m->snapshot(0, 3).get(), s.get());
  EXPECT_THROW(m->snapshot(1, 3), std::invalid_argument);  // unvisited
  EXPECT_THROW(m->snapshot(5, 3), std::out_of_range);
  EXPECT_THROW(m->snapshot(0, 61), std::out_of_range);
}

TEST(HybridMapper, SnapshotOfAnotherObjectEqualsARebuiltOne) {
  // a second object's snapshot of unchanged maps is a copy of the first with the
  // Object-Map replaced (snapshotForObject): equal, field for field, to a rebuilt one
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.5, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{1.05, 0.05, 0.55}, {1.25, -0.35, 0.25}};
  ASSERT_TRUE(m->processCloud(cloud, 0.1, {0.0, 0.0, 0.0}));
  mapping::VisionInput v;
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.positions = {{2.05, 0.05, 0.55}, {1.25, -0.35, 0.25}};
  v.probabilities.assign(2 * mapping::kObjectClasses, 0.0f);
  v.probabilities[3] = 1.0f;
  v.probabilities[mapping::kObjectClasses + 5] = 0.8f;
  v.room_type_probabilities.assign(mapping::kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;
  ASSERT_TRUE(m->processVision(v, 0.2, {0.0, 0.0, 0.0}));
  const auto s3 = m->snapshot(0, 3);
  const auto s5 = m->snapshot(0, 5);
  EXPECT_NE(s3.get(), s5.get());
  EXPECT_EQ(m->snapshot(0, 5).get(), s5.get());  // cached as before
  const mapping::RoomMapper& rm = m->currentMapper();
  const hybrid_map::RoomSnapshot ref = makeRoomSnapshot(rm, rm.bestParticleIndex(), 5);
  const hybrid_map::RoomSnapshot& got = *s5;
  EXPECT_EQ(got.object_id, 5);
  EXPECT_EQ(got.navigation.data, ref.navigation.data);
  EXPECT_EQ(got.navigation.width, ref.navigation.width);
  EXPECT_EQ(got.navigation.origin_x, ref.navigation.origin_x);
  EXPECT_EQ(got.navigation.origin_y, ref.navigation.origin_y);
  EXPECT_EQ(got.lidar_seen, ref.lidar_seen);
  EXPECT_EQ(got.camera_seen, ref.camera_seen);
  EXPECT_EQ(got.room_types, ref.room_types);
  EXPECT_EQ(got.voxels.origin_x, ref.voxels.origin_x);
  EXPECT_EQ(got.voxels.origin_z, ref.voxels.origin_z);
  EXPECT_EQ(got.voxels.size_x, ref.voxels.size_x);
  EXPECT_EQ(got.voxels.size_y, ref.voxels.size_y);
  EXPECT_EQ(got.voxels.size_z, ref.voxels.size_z);
  ASSERT_EQ(got.occupancy.size(), ref.occupancy.size());
  for (std::size_t i = 0; i < ref.occupancy.size(); ++i) {
    EXPECT_EQ(got.occupancy[i].index, ref.occupancy[i].index);
    EXPECT_EQ(got.occupancy[i].p_occ, ref.occupancy[i].p_occ);
    EXPECT_EQ(got.occupancy[i].ground, ref.occupancy[i].ground);
  }
  ASSERT_EQ(got.object_map.size(), ref.object_map.size());
  ASSERT_FALSE(ref.object_map.empty());
  for (std::size_t i = 0; i < ref.object_map.size(); ++i) {
    EXPECT_EQ(got.object_map[i].index, ref.object_map[i].index);
    EXPECT_EQ(got.object_map[i].p, ref.object_map[i].p);
  }
  EXPECT_EQ(got.doorways.size(), s3->doorways.size());
  EXPECT_EQ(got.revision, s3->revision);
  // an Object-Map that would change the 3D grid is not swapped in
  SnapshotBounds b;
  makeRoomSnapshot(rm, rm.bestParticleIndex(), 3, &b);
  hybrid_map::RoomSnapshot out;
  EXPECT_TRUE(snapshotForObject(*s3, b, rm, rm.bestParticleIndex(), 5, &out));
  b.grid[3] -= 1;
  EXPECT_FALSE(snapshotForObject(*s3, b, rm, rm.bestParticleIndex(), 5, &out));
  // markChanged: a new revision, so a rebuilt snapshot
  m->markChanged(0);
  EXPECT_NE(m->snapshot(0, 5)->revision, s5->revision);
  EXPECT_THROW(m->markChanged(1), std::out_of_range);  // unvisited: no maps
}

TEST(HybridMapper, ServicesAnswerFromSnapshotsAndRecomputeOnlyChangedRooms) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  hybrid_map::TopologicalMapAnswer a = m->topologicalMapAnswer(3);
  ASSERT_EQ(a.rooms.size(), 2u);
  EXPECT_EQ(a.rooms_recomputed, 1);  // room 1 is unvisited: optimistic, not computed
  EXPECT_FALSE(a.rooms[1].visited);
  ASSERT_EQ(a.traverse_times.size(), 1u);
  EXPECT_EQ(m->topologicalMapAnswer(3).rooms_recomputed, 0);  // nothing changed
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{0.55, -0.45, 0.35}};
  ASSERT_TRUE(m->processCloud(cloud, 0.1, {0.0, 0.0, 0.0}));
  EXPECT_EQ(m->topologicalMapAnswer(3).rooms_recomputed, 1);
  m->setExplored(0);
  EXPECT_TRUE(m->topology().room(0).explored);
  EXPECT_EQ(m->topologicalMapAnswer(3).rooms_recomputed, 1);  // explored is in the key
  EXPECT_THROW(m->setExplored(7), std::out_of_range);

  const hybrid_map::ObjectProbabilityMap opm = m->objectProbabilityMap(0, 3);
  const auto s = m->snapshot(0, 3);
  EXPECT_EQ(opm.room_id, 0);
  EXPECT_EQ(opm.object_id, 3);
  EXPECT_EQ(opm.geometry.size_x, s->voxels.size_x);
  EXPECT_EQ(opm.data.size(), s->voxels.numVoxels());
  EXPECT_THROW(m->objectProbabilityMap(1, 3), std::invalid_argument);

  // the service thread's own MapQueries on a capture gives the same answer
  MapQueries q(m->kbStar(), m->options().probability, m->options().attributes);
  const MapCapture c = m->capture(3);
  ASSERT_EQ(c.snapshots.size(), 2u);
  EXPECT_EQ(c.snapshots[1], nullptr);
  const hybrid_map::TopologicalMapAnswer b = q.topologicalMap(c);
  const hybrid_map::TopologicalMapAnswer a2 = m->topologicalMapAnswer(3);
  ASSERT_EQ(b.rooms.size(), a2.rooms.size());
  EXPECT_DOUBLE_EQ(b.rooms[0].object_probability, a2.rooms[0].object_probability);
  EXPECT_DOUBLE_EQ(b.rooms[0].expected_search_time, a2.rooms[0].expected_search_time);
}

TEST(HybridMapper, StaleDataAfterASwitchIsDroppedAndCounted) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}}, 0.0, {0.0, 0.0, 0.0}));
  scanAt(*m, {1.21, 0.0, 0.0}, 2.0);
  ASSERT_EQ(m->currentRoom(), 1);
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{1.0, 0.0, 0.5}};
  EXPECT_FALSE(m->processCloud(cloud, 1.9, {1.2, 0.0, 0.0}));  // taken in room 0
  EXPECT_EQ(m->staleDrops(), 1u);
  EXPECT_TRUE(m->processCloud(cloud, 2.1, {1.21, 0.0, 0.0}));
  EXPECT_EQ(m->staleDrops(), 1u);
}

TEST(HybridMapper, DoorwaysToBlockAreTheCurrentRoomsAndDrawAsWalls) {
  auto m = makeMapper();
  ASSERT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  ASSERT_TRUE(m->processDoorways({{1.05, 0.0, 0.0}, {-2.0, 1.0, M_PI / 2}}, 0.0, {}));
  std::vector<DoorwayBlock> b = m->doorwaysToBlock();
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].doorway, 0);
  EXPECT_DOUBLE_EQ(b[0].half_width, m->options().probability.doorway_block_half_width);
  expectPose(b[0].pose, {1.05, 0.0, 0.0}, 1e-12, "block pose");

  // a wall across a doorway at x = 1.05 facing +x, half width 0.55, on a 0.1 m grid from
  // (-2, -2): column floor(3.05 / 0.1) = 30, rows floor(1.45 / 0.1) = 14 .. floor(2.55 / 0.1) = 25
  slam::TernaryMap g;
  g.width = g.height = 40;
  g.resolution = 0.1;
  g.origin_x = g.origin_y = -2.0;
  g.data.assign(1600, 0);
  const std::size_t changed = drawDoorwayBlocks(&g, {{0, {1.05, 0.0, 0.0}, 0.55}});
  EXPECT_EQ(changed, 12u);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      EXPECT_EQ(g.data[y * 40 + x], (x == 30 && y >= 14 && y <= 25) ? 100 : 0) << x << "," << y;
  EXPECT_EQ(drawDoorwayBlocks(&g, {{0, {1.05, 0.0, 0.0}, 0.55}}), 0u);  // already walls
}

TEST(HybridMapper, BadOptionsNameTheField) {
  HybridMapperOptions o = options();
  o.map_switch.max_distance = 0.1;
  try {
    makeMapper(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_distance"), std::string::npos) << e.what();
  }
  o = options();
  o.topology.known_room_distance = -0.5;
  try {
    makeMapper(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known_room_distance"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hybrid_mapper
}  // namespace aos
