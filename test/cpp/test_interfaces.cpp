// Every generated message, service and action type of the package can be included from
// C++, and the composite ones survive a serialisation round trip with their field values
// (foundation issue). ObjectProbabilityMap's flat index (x + size_x * (y + size_y * z)) is
// tested with the mapping code that fills it, not here: writing and reading the same
// element tested nothing.
#include <gtest/gtest.h>

#include <ros/serialization.h>

#include <active_object_search/DetectionSample.h>
#include <active_object_search/DoorwayMsg.h>
#include <active_object_search/HighConfidenceObjects.h>
#include <active_object_search/HighLevelTaskAction.h>
#include <active_object_search/ObjectProbabilityMap.h>
#include <active_object_search/RoomMsg.h>
#include <active_object_search/RoomTransition.h>
#include <active_object_search/SearchObjectAction.h>
#include <active_object_search/TopologicalMap.h>
#include <active_object_search/VisionResult.h>

namespace aos = active_object_search;
namespace ser = ros::serialization;

template <typename T>
T roundTrip(const T& in) {
  const uint32_t size = ser::serializationLength(in);
  std::vector<uint8_t> buffer(size);
  ser::OStream out(buffer.data(), size);
  ser::serialize(out, in);
  T result;
  ser::IStream back(buffer.data(), size);
  ser::deserialize(back, result);
  return result;
}

TEST(Interfaces, VisionResultRoundTrip) {
  aos::VisionResult msg;
  msg.header.frame_id = "main_camera_optical_frame";
  msg.header.stamp = ros::Time(12, 500);
  aos::DetectionSample sample;
  sample.position.x = 1.5;
  sample.position.z = -0.25;
  sample.probabilities.assign(61, 0.0f);
  sample.probabilities[60] = 0.75f;
  msg.samples.push_back(sample);
  msg.room_type_probabilities.assign(60, 1.0f / 60.0f);
  const aos::VisionResult back = roundTrip(msg);
  ASSERT_EQ(back.samples.size(), 1u);
  EXPECT_DOUBLE_EQ(back.samples[0].position.x, 1.5);
  EXPECT_DOUBLE_EQ(back.samples[0].position.z, -0.25);
  EXPECT_FLOAT_EQ(back.samples[0].probabilities[60], 0.75f);
  EXPECT_EQ(back.room_type_probabilities.size(), 60u);
  EXPECT_EQ(back.header.frame_id, "main_camera_optical_frame");
  EXPECT_EQ(back.header.stamp, ros::Time(12, 500));
}

TEST(Interfaces, TopologicalMapResponseRoundTrip) {
  aos::TopologicalMap::Response res;
  res.current_room = 1;
  aos::RoomMsg room;
  room.id = 1;
  room.object_probability = 0.4f;
  room.doorways = {0, 2};
  room.to_doorway_times = {3.0f, 7.5f};
  res.rooms.push_back(room);
  aos::DoorwayMsg door;
  door.room1 = 1;
  door.room2 = -1;
  door.door1_pose.orientation.w = 1.0;
  door.traverse_times = {-1.0f, 4.0f};
  res.doorways.push_back(door);
  const aos::TopologicalMap::Response back = roundTrip(res);
  ASSERT_EQ(back.rooms.size(), 1u);
  EXPECT_EQ(back.rooms[0].doorways[1], 2);
  EXPECT_FLOAT_EQ(back.rooms[0].to_doorway_times[1], 7.5f);
  EXPECT_EQ(back.doorways[0].room2, -1);
  EXPECT_FLOAT_EQ(back.doorways[0].traverse_times[0], -1.0f);
}

TEST(Interfaces, ActionConstantsAndTypes) {
  EXPECT_EQ(aos::HighLevelTaskGoal::MOVE_THROUGH_DOORWAY, 0);
  EXPECT_EQ(aos::HighLevelTaskGoal::SEARCH, 3);
  EXPECT_EQ(aos::HighLevelTaskResult::SUCCEEDED, 0);
  EXPECT_EQ(aos::HighLevelTaskResult::NEW_DOORWAY_FOUND, 3);
  aos::SearchObjectGoal goal;
  goal.object_class = "spoon";
  EXPECT_EQ(roundTrip(goal).object_class, "spoon");
  aos::HighConfidenceObjects hco;
  hco.object_types = {5, 7};
  hco.confidences = {0.95f, 0.91f};
  EXPECT_EQ(roundTrip(hco).object_types[1], 7);
  aos::RoomTransition rt;
  rt.old_room = 0;
  rt.new_room = 2;
  rt.old_to_new.rotation.w = 1.0;
  EXPECT_EQ(roundTrip(rt).new_room, 2);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
