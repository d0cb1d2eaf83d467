// Topological map (thesis 5.5.6, loops beyond it) and the room switch (6.5.2, Eq. 5.16).
#include <cmath>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/room_switch.h"
#include "active_object_search/hybrid_map/room_transform.h"
#include "active_object_search/hybrid_map/topological_map.h"

namespace {

using aos::hybrid_map::MapSwitchOptions;
using aos::hybrid_map::TopologicalMap;
using aos::slam::Pose2;
namespace hm = aos::hybrid_map;

void expectPose(const Pose2& p, double x, double y, double theta, double tol = 1e-9) {
  EXPECT_NEAR(p.x, x, tol);
  EXPECT_NEAR(p.y, y, tol);
  EXPECT_NEAR(aos::slam::wrapAngle(p.theta - theta), 0.0, tol) << p.theta << " vs " << theta;
}

TEST(Topology, NewDoorwayMakesUnvisitedRoomBehindItAtOnce) {
  TopologicalMap map;
  ASSERT_EQ(map.numRooms(), 1);
  EXPECT_TRUE(map.room(0).visited);
  const auto r = map.addDoorway(0, Pose2{2.0, 1.0, 0.3});
  EXPECT_EQ(r.doorway, 0);
  EXPECT_EQ(r.new_room, 1);
  EXPECT_FALSE(r.loop_closed);
  ASSERT_EQ(map.numRooms(), 2);
  EXPECT_FALSE(map.room(1).visited);
  const hm::Doorway& d = map.doorway(0);
  EXPECT_EQ(d.room1, 0);
  EXPECT_EQ(d.room2, 1);  // set from the start, not -1 "until passed"
  expectPose(d.pose1, 2.0, 1.0, 0.3);
  expectPose(d.pose2, 2.0, 1.0, 0.3 + M_PI);  // flipped, same frame
  EXPECT_EQ(map.room(1).doorways, std::vector<int>{0});
  EXPECT_EQ(map.room(0).doorways, std::vector<int>{0});
  // The new room's frame coincides with room 0's: Eq. 5.16 is the identity.
  const auto t = map.roomTransform(0, 1);
  ASSERT_TRUE(t.has_value());
  expectPose(*t, 0.0, 0.0, 0.0);
  // Refining the pose in room 0 moves the unvisited room's copy with it.
  map.updateDoorwayPose(0, 0, Pose2{2.1, 1.0, 0.25});
  expectPose(map.doorway(0).pose2, 2.1, 1.0, 0.25 + M_PI);
  EXPECT_EQ(map.numAdjacentRooms(0), 1);
  EXPECT_THROW(map.addDoorway(5, Pose2{}), std::out_of_range);
  EXPECT_THROW(map.addDoorway(0, Pose2{std::nan(""), 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(map.updateDoorwayPose(0, 0, Pose2{0.0, 0.0, INFINITY}), std::invalid_argument);
  EXPECT_EQ(map.numDoorways(), 1);
}

TEST(RoomTransform, Eq516HandComputedAndRoundTrip) {
  // Old room: doorway at (2, 0) facing +x. New room: the same doorway at (5, 5) facing +y
  // (out of the new room). Robot 0.3 m through the doorway, 0.1 m to its left, heading 0.2.
  const Pose2 door_old{2.0, 0.0, 0.0}, door_new{5.0, 5.0, M_PI / 2};
  const Pose2 p_old{2.3, 0.1, 0.2};
  // By hand: in the old doorway frame (0.3, 0.1, 0.2); T_flip: (-0.3, -0.1, 0.2 + pi);
  // P_D_new: rotate by pi/2 (x, y) -> (-y, x) = (0.1, -0.3), add (5, 5).
  const Pose2 p_new = hm::poseInNewRoom(p_old, door_old, door_new);
  expectPose(p_new, 5.1, 4.7, 0.2 + 1.5 * M_PI);
  // Back through the same doorway from the new room: the original pose.
  expectPose(hm::poseInNewRoom(p_new, door_new, door_old), 2.3, 0.1, 0.2);
  // The transform form agrees.
  expectPose(aos::slam::compose(hm::doorwayTransform(door_old, door_new), p_old), 5.1, 4.7,
             0.2 + 1.5 * M_PI);
}

TEST(RoomSwitch, PassedDecisionThresholds) {
  const MapSwitchOptions o;  // 0.2 m, 1 m
  const Pose2 door{2.0, 0.0, 0.0};
  EXPECT_FALSE(hm::doorwayPassed(Pose2{2.19, 0.0, 0.0}, door, o));
  EXPECT_TRUE(hm::doorwayPassed(Pose2{2.21, 0.0, 0.0}, door, o));
  EXPECT_TRUE(hm::doorwayPassed(Pose2{2.5, 0.8, 0.0}, door, o));    // 0.94 m away
  EXPECT_FALSE(hm::doorwayPassed(Pose2{2.5, 0.95, 0.0}, door, o));  // 1.07 m away
  EXPECT_FALSE(hm::doorwayPassed(Pose2{1.5, 0.0, 0.0}, door, o));   // still in front
  // Rotated doorway: facing +y at (0, 3); 0.3 m beyond is y = 3.3.
  EXPECT_TRUE(hm::doorwayPassed(Pose2{0.0, 3.3, 1.0}, Pose2{0.0, 3.0, M_PI / 2}, o));
  EXPECT_FALSE(hm::doorwayPassed(Pose2{0.3, 3.0, 1.0}, Pose2{0.0, 3.0, M_PI / 2}, o));
}

TEST(RoomSwitch, HysteresisBothWays) {
  const MapSwitchOptions o;
  TopologicalMap map;
  map.addDoorway(0, Pose2{2.0, 0.0, 0.0});
  const Pose2 m2o{0.5, -0.2, 0.1};
  EXPECT_FALSE(hm::planRoomSwitch(map, Pose2{2.19, 0.0, 0.0}, m2o, o).has_value());
  auto plan = hm::planRoomSwitch(map, Pose2{2.21, 0.0, 0.0}, m2o, o);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->old_room, 0);
  EXPECT_EQ(plan->new_room, 1);
  EXPECT_EQ(plan->doorway, 0);
  EXPECT_TRUE(plan->fresh_filter);  // never visited
  EXPECT_TRUE(plan->old_room_keep_best_only);
  expectPose(plan->new_pose, 2.21, 0.0, 0.0);  // same frame at first entry
  hm::applyRoomSwitch(map, *plan);
  EXPECT_EQ(map.currentRoom(), 1);
  EXPECT_TRUE(map.room(1).visited);
  // Now in room 1 the doorway faces -x: going back 0.3 m (x = 1.91, 0.09 m on room 0's
  // side) does not switch back; 0.21 m past it on room 0's side does.
  EXPECT_FALSE(hm::planRoomSwitch(map, Pose2{2.21, 0.0, M_PI}, m2o, o).has_value());
  EXPECT_FALSE(hm::planRoomSwitch(map, Pose2{1.91, 0.0, M_PI}, m2o, o).has_value());
  plan = hm::planRoomSwitch(map, Pose2{1.79, 0.0, M_PI}, m2o, o);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->new_room, 0);
  EXPECT_FALSE(plan->fresh_filter);  // known room: duplicate its best particle
  EXPECT_THROW(hm::applyRoomSwitch(map, hm::SwitchPlan{}), std::logic_error);
}

TEST(RoomSwitch, MapToOdomFollowsTheRoomFrame) {
  // Two rooms whose frames differ (room 1's doorway refined in its own frame).
  TopologicalMap map;
  map.addDoorway(0, Pose2{2.0, 0.0, 0.0});
  map.setCurrentRoom(1);
  map.updateDoorwayPose(0, 1, Pose2{-1.0, 4.0, M_PI / 2});  // room 1 frame
  map.setCurrentRoom(0);
  const Pose2 m2o{0.5, -0.2, 0.1};
  const Pose2 best{2.3, 0.1, 0.2};
  const auto plan = hm::planRoomSwitch(map, best, m2o, MapSwitchOptions());
  ASSERT_TRUE(plan.has_value());
  EXPECT_FALSE(plan->fresh_filter);
  // Robot in room 1: doorway (-1, 4) facing +y, robot 0.3 m inside: hand computation as
  // in Eq516HandComputedAndRoundTrip: (-1 + 0.1, 4 - 0.3).
  expectPose(plan->new_pose, -0.9, 3.7, 0.2 + 1.5 * M_PI);
  // The odom pose of the robot is unchanged: new map->odom (+) odom = new pose.
  const Pose2 odom = aos::slam::compose(aos::slam::inverse(m2o), best);
  const Pose2 again = aos::slam::compose(plan->new_map_to_odom, odom);
  expectPose(again, -0.9, 3.7, 0.2 + 1.5 * M_PI);
}

// A hall (room 0) with doorways to a living room and a kitchen, and a door between the
// living room and the kitchen: the robot goes hall -> living room -> kitchen and finds the
// kitchen's door back into the hall. The living room's frame differs from the hall's by
// G (its doorway pose refined in its own map), so the match needs the chain of transforms.
struct LoopWorld {
  TopologicalMap map;
  Pose2 g{1.0, -2.0, 0.3};  // hall frame -> living-room frame
  Pose2 inLiving(const Pose2& hall_pose) const { return aos::slam::compose(g, hall_pose); }
  LoopWorld() {
    map.addDoorway(0, Pose2{5.0, 0.0, 0.0});         // doorway 0 -> room 1 (living room)
    map.addDoorway(0, Pose2{0.0, 5.0, M_PI / 2});    // doorway 1 -> room 2 (kitchen?)
    map.setCurrentRoom(1);                           // through doorway 0
    map.updateDoorwayPose(0, 1, inLiving(hm::flipped(Pose2{5.0, 0.0, 0.0})));
    // Living room -> kitchen door at hall coordinates (7, 4) facing +y.
    const auto r = map.addDoorway(1, inLiving(Pose2{7.0, 4.0, M_PI / 2}));
    EXPECT_FALSE(r.loop_closed);  // far from the hall's kitchen doorway
    EXPECT_EQ(r.new_room, 3);
    map.setCurrentRoom(3);
  }
};

TEST(Topology, LoopThroughChainOfTransformsConnectsKnownRoom) {
  LoopWorld w;
  ASSERT_EQ(w.map.numRooms(), 4);
  // In the kitchen (frame = living room's): the door to the hall, 0.3 m off its true place
  // (hall coordinates (0.3, 5), facing -y, out of the kitchen).
  const auto r = w.map.addDoorway(3, w.inLiving(Pose2{0.3, 5.0, -M_PI / 2}));
  EXPECT_TRUE(r.loop_closed);
  EXPECT_EQ(r.doorway, 1);       // the hall's doorway, now connected
  EXPECT_EQ(r.removed_room, 2);  // its placeholder room is gone
  EXPECT_EQ(r.loop_room, 0);
  EXPECT_EQ(r.new_room, -1);
  ASSERT_EQ(w.map.numRooms(), 3);
  ASSERT_EQ(w.map.numDoorways(), 3);
  EXPECT_EQ(w.map.currentRoom(), 2);  // the kitchen, renumbered from 3
  const hm::Doorway& d = w.map.doorway(1);
  EXPECT_EQ(d.room1, 0);
  EXPECT_EQ(d.room2, 2);
  EXPECT_EQ(w.map.doorway(2).room1, 1);
  EXPECT_EQ(w.map.doorway(2).room2, 2);
  EXPECT_EQ(w.map.numAdjacentRooms(0), 2);
  EXPECT_EQ(w.map.numAdjacentRooms(1), 2);
  EXPECT_EQ(w.map.numAdjacentRooms(2), 2);
  for (const hm::Room& room : w.map.rooms()) EXPECT_TRUE(room.visited);
  // Every doorway is listed by exactly its two rooms.
  EXPECT_NO_THROW(TopologicalMap::fromParts(w.map.rooms(), w.map.doorways(), 2,
                                            aos::hybrid_map::TopologyOptions()));
}

TEST(Topology, DoorwayFarFromAnyKnownOneMakesARoom) {
  LoopWorld w;
  // 1.5 m off (beyond the 1 m association distance): a new room.
  auto r = w.map.addDoorway(3, w.inLiving(Pose2{1.5, 5.0, -M_PI / 2}));
  EXPECT_FALSE(r.loop_closed);
  EXPECT_EQ(r.new_room, 4);
  // Right place, wrong heading (facing into the kitchen): no loop either.
  LoopWorld w2;
  r = w2.map.addDoorway(3, w2.inLiving(Pose2{0.0, 5.0, M_PI / 2}));
  EXPECT_FALSE(r.loop_closed);
}

// The hall never saw its door to the kitchen: hall (0) -> living room (1) -> kitchen (2),
// and the kitchen finds that door, which makes an unvisited room (3) behind it. The robot
// then passes it and stands where it stood in the hall: joinKnownRoom rewires the doorway.
TEST(Topology, JoinKnownRoomRewiresThePlaceholdersDoorwayThroughTheChain) {
  TopologicalMap map;
  const Pose2 g{1.0, -2.0, 0.3};  // hall frame -> living-room (and kitchen) frame
  auto inLiving = [&](const Pose2& hall) { return aos::slam::compose(g, hall); };
  map.addDoorway(0, Pose2{5.0, 0.0, 0.0});  // doorway 0 -> room 1
  map.setCurrentRoom(1);
  map.updateDoorwayPose(0, 1, inLiving(hm::flipped(Pose2{5.0, 0.0, 0.0})));
  ASSERT_EQ(map.addDoorway(1, inLiving(Pose2{7.0, 4.0, M_PI / 2})).new_room, 2);
  map.setCurrentRoom(2);
  // the kitchen's door to the hall at hall (0, 5), facing -y (out of the kitchen)
  const auto r = map.addDoorway(2, inLiving(Pose2{0.0, 5.0, -M_PI / 2}));
  ASSERT_FALSE(r.loop_closed);  // the hall has no doorway there
  ASSERT_EQ(r.new_room, 3);
  ASSERT_EQ(r.doorway, 2);

  EXPECT_THROW(map.joinKnownRoom(0, 2), std::invalid_argument);  // both sides visited
  EXPECT_THROW(map.joinKnownRoom(2, 2), std::invalid_argument);  // its own room
  EXPECT_THROW(map.joinKnownRoom(2, 3), std::invalid_argument);  // the placeholder itself
  ASSERT_EQ(map.numRooms(), 4);

  EXPECT_EQ(map.joinKnownRoom(2, 0), 3);
  ASSERT_EQ(map.numRooms(), 3);
  ASSERT_EQ(map.numDoorways(), 3);
  const hm::Doorway& d = map.doorway(2);
  EXPECT_EQ(d.room1, 2);
  EXPECT_EQ(d.room2, 0);
  // kitchen -> hall is G^-1: the flipped door, (0, 5) facing +y in hall coordinates
  expectPose(d.pose2, 0.0, 5.0, M_PI / 2);
  EXPECT_EQ(map.room(0).doorways, (std::vector<int>{0, 2}));
  EXPECT_EQ(map.numAdjacentRooms(0), 2);
  EXPECT_EQ(map.currentRoom(), 2);
  for (const hm::Room& room : map.rooms()) EXPECT_TRUE(room.visited);
  // Eq. 5.16 through the joined doorway agrees with the chain through the living room:
  // G^-1 = (-R(-0.3) (1, -2), -0.3) = (-0.364296, 2.206193, -0.3) by hand
  expectPose(hm::doorwayTransform(d.pose1, d.pose2), -0.364296, 2.206193, -0.3, 1e-6);
  EXPECT_NO_THROW(TopologicalMap::fromParts(map.rooms(), map.doorways(), 2,
                                            aos::hybrid_map::TopologyOptions()));
}

TEST(Topology, FromPartsRefusesInconsistentLists) {
  TopologicalMap map;
  map.addDoorway(0, Pose2{2.0, 0.0, 0.0});
  auto rooms = map.rooms();
  auto doorways = map.doorways();
  EXPECT_NO_THROW(TopologicalMap::fromParts(rooms, doorways, 0, hm::TopologyOptions()));
  rooms[1].doorways.clear();
  EXPECT_THROW(TopologicalMap::fromParts(rooms, doorways, 0, hm::TopologyOptions()),
               std::invalid_argument);
  rooms = map.rooms();
  doorways[0].room2 = 7;
  EXPECT_THROW(TopologicalMap::fromParts(rooms, doorways, 0, hm::TopologyOptions()),
               std::invalid_argument);
  EXPECT_THROW(TopologicalMap::fromParts(rooms, map.doorways(), 3, hm::TopologyOptions()),
               std::invalid_argument);
}

}  // namespace
