// 3D map and navigation map (5.5.1, 6.5.2): cloud preparation, liboctomap ray casting,
// down-projection of a known box.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "active_object_search/mapping/navigation_map.h"
#include "active_object_search/mapping/octo_mapper.h"

namespace aos {
namespace mapping {
namespace {

OctoMapperOptions opts() {
  OctoMapperOptions o;
  o.resolution = 0.1;
  o.ground_margin = 0.05;
  o.robot_height = 1.1;
  o.max_range = 3.5;
  o.downsample_leaf = 0.0;
  o.max_points = 100000;
  return o;
}

TEST(CloudPreparation, DropsInvalidAndSplitsByHeight) {
  Rigid3 base_from_camera;
  base_from_camera.t = {0.0, 0.0, 1.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const PreparedCloud c = prepareCloud(
      {{nan, 0, 1}, {1, 0, -0.98}, {1, 0, -0.5}, {1, 0, 0.5}}, base_from_camera, opts());
  EXPECT_EQ(c.input_points, 4u);
  EXPECT_EQ(c.invalid_points, 1u);
  ASSERT_EQ(c.obstacles.size(), 1u);   // z = 0.5
  EXPECT_NEAR(c.obstacles[0].z, 0.5, 1e-12);
  ASSERT_EQ(c.clear_only.size(), 2u);  // z = 0.02 (ground) and 1.5 (above the robot)
  EXPECT_NEAR(c.clear_only[0].z, 0.02, 1e-12);
  EXPECT_NEAR(c.clear_only[1].z, 1.5, 1e-12);
  EXPECT_NEAR(c.origin.z, 1.0, 1e-12);
}

TEST(CloudPreparation, VoxelDownsampleTakesCentroids) {
  const auto out = voxelDownsample({{0.01, 0.01, 0.01}, {0.15, 0, 0}, {0.03, 0.05, 0.07}}, 0.1);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x, 0.02, 1e-12);
  EXPECT_NEAR(out[0].y, 0.03, 1e-12);
  EXPECT_NEAR(out[0].z, 0.04, 1e-12);
  EXPECT_NEAR(out[1].x, 0.15, 1e-12);
  EXPECT_EQ(capPoints(std::vector<Point3>(10), 4).size(), 4u);
}

TEST(OctoMapper, RayCastMarksEndOccupiedAndRayFree) {
  OctoMapper m(opts());
  PreparedCloud c;
  c.origin = {0.05, 0.05, 0.55};
  c.obstacles = {{2.05, 0.05, 0.55}};
  c.clear_only = {{2.05, 1.05, 0.02}};  // ground: clears, never occupies
  const OctoUpdateStats s = m.processCloud(c, Rigid3{});
  EXPECT_EQ(s.occupied_cells, 1u);
  EXPECT_NEAR(m.occupancy(2.05, 0.05, 0.55), 0.7, 1e-4);  // prob_hit
  EXPECT_NEAR(m.occupancy(1.05, 0.05, 0.55), 0.4, 1e-4);  // prob_miss
  EXPECT_NEAR(m.occupancy(2.05, 1.05, 0.05), 0.4, 1e-4);  // the ground end voxel: free
  EXPECT_EQ(m.occupancy(2.15, 0.05, 0.55), -1.0);         // behind the hit: unknown
  m.processCloud(c, Rigid3{});
  // two hits: log-odds add, 0.7^2 / (0.7^2 + 0.3^2) = 0.844828
  EXPECT_NEAR(m.occupancy(2.05, 0.05, 0.55), 0.844828, 1e-4);
  // in a robot pose turned by 90 deg about z the same cloud lands at (-0.05, 2.05)
  OctoMapper r(opts());
  r.processCloud(c, fromPose2({0.0, 0.0, M_PI / 2}));
  EXPECT_NEAR(r.occupancy(-0.05, 2.05, 0.55), 0.7, 1e-4);
}

TEST(OctoMapper, CopiesShareTheTreeUntilWritten) {
  OctoMapper a(opts());
  OctoMapper b = a;
  EXPECT_TRUE(b.sharesTreeWith(a));
  PreparedCloud c;
  c.origin = {0.05, 0.05, 0.55};
  c.obstacles = {{1.05, 0.05, 0.55}};
  EXPECT_TRUE(b.processCloud(c, Rigid3{}).copied);
  EXPECT_FALSE(b.sharesTreeWith(a));
  EXPECT_EQ(a.occupancy(1.05, 0.05, 0.55), -1.0);
  EXPECT_NEAR(b.occupancy(1.05, 0.05, 0.55), 0.7, 1e-4);
  EXPECT_FALSE(b.processCloud(c, Rigid3{}).copied);  // owned now
}

TEST(NavigationMap, DownProjectionOfAKnownBox) {
  OctoMapper m(opts());
  PreparedCloud c;
  c.origin = {0.05, 0.05, 1.05};
  // a table top x in [1.0, 1.4], y in [0.0, 0.4] at 0.75 m: 4 x 4 voxels
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) c.obstacles.push_back({1.05 + 0.1 * i, 0.05 + 0.1 * j, 0.75});
  c.obstacles.push_back({1.85, 0.85, 1.05});  // centre 1.05 < robot height 1.1: projected
  c.obstacles.push_back({2.45, 0.05, 0.45});  // beyond the SLAM map's right edge (2.0 m)
  m.processCloud(c, Rigid3{});
  slam::TernaryMap slam_map;
  slam_map.width = 40;
  slam_map.height = 20;
  slam_map.resolution = 0.05;
  slam_map.data.assign(40 * 20, 0);
  const slam::TernaryMap nav = projectDown(slam_map, m, 1.1);
  ASSERT_EQ(nav.width, 50);  // grown to x = 2.5 m
  ASSERT_EQ(nav.height, 20);
  EXPECT_DOUBLE_EQ(nav.origin_x, 0.0);
  auto at = [&](int ix, int iy) { return nav.data[static_cast<std::size_t>(iy) * nav.width + ix]; };
  int occupied = 0, unknown = 0;
  for (int iy = 0; iy < nav.height; ++iy)
    for (int ix = 0; ix < nav.width; ++ix) {
      const int v = at(ix, iy);
      const bool table = ix >= 20 && ix <= 27 && iy >= 0 && iy <= 7;
      const bool high = ix >= 36 && ix <= 37 && iy >= 16 && iy <= 17;
      const bool outside = ix >= 48 && iy <= 1;
      if (table || high || outside) {
        EXPECT_EQ(v, 100) << ix << " " << iy;
        ++occupied;
      } else if (ix >= 40) {
        EXPECT_EQ(v, -1) << ix << " " << iy;
        ++unknown;
      } else {
        EXPECT_EQ(v, 0) << ix << " " << iy;
      }
    }
  EXPECT_EQ(occupied, 64 + 4 + 4);
  EXPECT_EQ(unknown, 10 * 20 - 4);
  // a lower robot (0.7 m) sees nothing to project from the table top at 0.75 m
  const slam::TernaryMap low = projectDown(slam_map, m, 0.7);
  EXPECT_EQ(low.data[5 * low.width + 22], 0);
  EXPECT_EQ(low.data[0 * low.width + 48], 100);  // the 0.45 m voxel still is
}

}  // namespace
}  // namespace mapping
}  // namespace aos
