// Doorway map (5.5.4, 6.5.2): circular mean, association, running average.
#include <gtest/gtest.h>

#include <cmath>

#include "active_object_search/mapping/doorway_mapper.h"

namespace aos {
namespace mapping {
namespace {

TEST(CircularMean, AcrossPi) {
  // pi - 0.1 and -pi + 0.1 average to pi (the arithmetic mean would say 0)
  const double m = circularMean({M_PI - 0.1, -M_PI + 0.1});
  EXPECT_NEAR(std::fabs(m), M_PI, 1e-9);
  EXPECT_NEAR(circularMean({0.1, -0.1}), 0.0, 1e-12);
  // two at pi - 0.1, one at -pi + 0.3: unit vectors sum to angle -3.1090601 (worked out with
  // atan2(2 sin(pi-0.1) + sin(-pi+0.3), 2 cos(pi-0.1) + cos(-pi+0.3)))
  EXPECT_NEAR(circularMean({M_PI - 0.1, M_PI - 0.1, -M_PI + 0.3}), -3.1090601, 1e-6);
  EXPECT_NEAR(circularMean({M_PI / 2, M_PI / 2, 0.0, 0.0}), M_PI / 4, 1e-12);
}

TEST(DoorwayMapper, NewThenAveragedOverTheWindow) {
  DoorwayMapperOptions o;
  o.association_distance = 0.5;
  o.average_window = 3;
  DoorwayMapper m(o, 4);
  EXPECT_EQ(m.processDoorway({1.0, 0.0, M_PI - 0.1}), 0);
  ASSERT_EQ(m.doorways().size(), 1u);
  const Doorway& d = m.doorways()[0];
  EXPECT_EQ(d.counterpart_id, -1);
  EXPECT_EQ(d.other_room, -1);
  EXPECT_EQ(d.this_room, 4);
  ASSERT_EQ(d.pose_array.size(), 3u);  // every slot holds the first detection
  // a second detection 0.3 m away: replaces the oldest slot, average of [d2, d1, d1]
  EXPECT_EQ(m.processDoorway({1.3, 0.0, -M_PI + 0.3}), 0);
  ASSERT_EQ(m.doorways().size(), 1u);
  EXPECT_NEAR(m.doorways()[0].pose.x, (1.3 + 1.0 + 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(m.doorways()[0].pose.theta, -3.1090601, 1e-6);
  // two more: the window is [d4, d2, d3] -> d1 has dropped out
  m.processDoorway({1.1, 0.1, M_PI});
  m.processDoorway({1.2, 0.2, M_PI});
  EXPECT_NEAR(m.doorways()[0].pose.x, (1.3 + 1.1 + 1.2) / 3.0, 1e-12);
  EXPECT_NEAR(m.doorways()[0].pose.y, (0.0 + 0.1 + 0.2) / 3.0, 1e-12);
  EXPECT_EQ(m.doorways()[0].detections, 4);
  // a detection farther than the association distance is a new doorway
  EXPECT_EQ(m.processDoorway({3.0, 0.0, 0.0}), 1);
  EXPECT_EQ(m.doorways().size(), 2u);
}

TEST(DoorwayMapper, OrientationPicksTheDoorway) {
  DoorwayMapperOptions o;
  o.association_distance = 1.0;
  o.orientation_weight = 0.5;
  o.average_window = 1;
  DoorwayMapper m(o);
  m.processDoorway({0.0, 0.0, 0.0});
  m.processDoorway({2.0, 0.0, M_PI / 2});  // 2 m away: new
  ASSERT_EQ(m.doorways().size(), 2u);
  // (1.05, 0) is 1.05 m from the first (outside the association distance) and 0.95 m from
  // the second
  EXPECT_EQ(m.processDoorway({1.05, 0.0, M_PI / 2}), 1);
  // two doorways both in range: cost = distance + 0.5 |angle difference|
  DoorwayMapper n(o);
  n.processDoorway({0.0, 0.0, 0.0});
  n.processDoorway({0.0, 1.5, M_PI});
  // at (0, 0.7) facing pi: first costs 0.7 + 0.5 pi = 2.27, second 0.8 + 0 = 0.8
  EXPECT_EQ(n.processDoorway({0.0, 0.7, M_PI}), 1);
  EXPECT_NEAR(n.associationCost(n.doorways()[0], {0.0, 0.7, M_PI}), 0.7 + 0.5 * M_PI, 1e-12);
}

TEST(DoorwayMapper, ShareOfAViewInsideTheRoom) {
  // a doorway at (2, 0) facing +x (out of the room), opening +-0.6 m; camera at the origin
  Doorway d;
  d.pose = {2.0, 0.0, 0.0};
  const std::vector<Doorway> doors{d};
  // (3, 0): through the opening at y = 0; (3, 0.8): crosses x = 2 at y = 0.8 * 2/3 = 0.533;
  // (3, 1.0): at y = 0.667, beside the opening (behind the wall); (1, 0.5): before the line
  const std::vector<std::pair<double, double>> samples{{3.0, 0.0}, {3.0, 0.8}, {3.0, 1.0}, {1.0, 0.5}};
  EXPECT_DOUBLE_EQ(shareInsideRoom(samples, 0.0, 0.0, doors, 0.6), 0.5);
  // a wider opening (0.7 m) lets (3, 1.0) through as well
  EXPECT_DOUBLE_EQ(shareInsideRoom(samples, 0.0, 0.0, doors, 0.7), 0.25);
  // the camera past the line inside the opening sees every sample past it through it;
  // past the line beside the opening (the room goes on there) it sees none through it
  EXPECT_DOUBLE_EQ(shareInsideRoom(samples, 2.1, 0.1, doors, 0.6), 0.25);
  EXPECT_DOUBLE_EQ(shareInsideRoom(samples, 2.1, 0.9, doors, 0.6), 1.0);
  // a doorway facing +y at (0, 2): the sample (0.3, 3) from the origin crosses y = 2 at
  // x = 0.2, inside its opening
  Doorway up;
  up.pose = {0.0, 2.0, M_PI / 2};
  EXPECT_DOUBLE_EQ(shareInsideRoom({{0.3, 3.0}, {0.0, 1.0}}, 0.0, 0.0, {up}, 0.6), 0.5);
  // no samples, no doorways: all of it is the room
  EXPECT_DOUBLE_EQ(shareInsideRoom({}, 0.0, 0.0, doors, 0.6), 1.0);
  EXPECT_DOUBLE_EQ(shareInsideRoom(samples, 0.0, 0.0, {}, 0.6), 1.0);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
