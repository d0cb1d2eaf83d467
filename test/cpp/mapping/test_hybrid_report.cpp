// mapping_offline --hybrid-report on a hand-made two-room input (hybrid_report.h): one
// visited room and the unvisited room behind the one doorway found in it; the counts, the
// save + load comparison, the field-by-field difference and the percentile.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <unistd.h>

#include "hybrid_report.h"
#include "pipeline_test_support.h"

namespace aos {
namespace mapping {
namespace {

using test_support::laserScan;
using test_support::twoParticleOptions;

geometry_msgs::TransformStamped planar(const std::string& parent, const std::string& child,
                                       double x, double z, double stamp) {
  return test_support::planarTransform(parent, child, x, 0.0, z, stamp);
}

class HybridReportTest : public ::testing::Test {
 protected:
  HybridReportTest() : pipeline(twoParticleOptions()), tf(ros::Duration(100.0)) {
    ros::Time::init();
    tf.setTransform(planar("base_footprint", "laser", 0, 0.15, 0), "test", true);
    for (int i = 0; i <= 20; ++i)
      tf.setTransform(planar("odom", "base_footprint", 0.01 * i, 0, 0.1 * i), "test");
    dir_ = (std::filesystem::temp_directory_path() / "aos_hybrid_report_XXXXXX").string();
    if (::mkdtemp(dir_.data()) == nullptr) dir_.clear();
  }
  ~HybridReportTest() override {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  /// Room 0 mapped from one scan, one doorway 2 m ahead: room 1 behind it, unvisited.
  void twoRooms() {
    ASSERT_TRUE(pipeline.handleScan(laserScan(0.0), tf));
    geometry_msgs::PoseArray doors;
    doors.header.frame_id = "base_footprint";
    doors.header.stamp = ros::Time(1.0);
    doors.poses.resize(1);
    doors.poses[0].position.x = 2.0;
    doors.poses[0].orientation.w = 1.0;
    ASSERT_TRUE(pipeline.handleDoorways(doors, tf));
  }
  MappingPipeline pipeline;
  tf2::BufferCore tf;
  std::string dir_;
};

TEST(HybridReportPercentile, NearestRank) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 95), 19.0);  // 19 of 20 values at or below 19
  EXPECT_DOUBLE_EQ(percentile(v, 100), 20.0);
  EXPECT_DOUBLE_EQ(percentile(v, 50), 10.0);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 95), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 95)));
}

TEST_F(HybridReportTest, RefusedWithoutAMap) {
  ASSERT_FALSE(dir_.empty());
  EXPECT_THROW(hybridReport(pipeline, laserScan(0.0), tf, dir_ + "/map", 25, 3), std::runtime_error);
}

TEST_F(HybridReportTest, TwoRoomsOneDoorwayNoSwitchAndTheLoadedMapAnswersTheSame) {
  ASSERT_FALSE(dir_.empty());
  twoRooms();
  const HybridReport r = hybridReport(pipeline, laserScan(0.0), tf, dir_ + "/map", 25, 5);
  EXPECT_EQ(r.rooms, 2);
  EXPECT_EQ(r.visited_rooms, 1);
  EXPECT_EQ(r.doorways, 1);
  EXPECT_EQ(r.switches, 0u);
  EXPECT_EQ(r.topo_calls, 5u);
  EXPECT_EQ(r.opm_calls, 5u);  // the visited room only
  EXPECT_GT(r.topo_wall_ms_p95, 0.0);
  EXPECT_GT(r.topo_cpu_ms_p95, 0.0);
  EXPECT_GT(r.topo_cold_wall_ms_p95, 0.0);
  EXPECT_GT(r.topo_object_wall_ms_p95, 0.0);
  EXPECT_GT(r.opm_wall_ms_p95, 0.0);
  EXPECT_TRUE(r.save_load_identical) << r.difference;
  EXPECT_EQ(r.detailLine().rfind("hybrid_map: visited_rooms=1 topo_calls=5 per pattern", 0), 0u)
      << r.detailLine();
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/map/topology.yaml"));
  const std::string line = r.line();
  EXPECT_EQ(line.rfind("rooms=2 doorways=1 switches=0 topo_srv_ms_p95=", 0), 0u) << line;
  EXPECT_NE(line.find(" save_load_identical=1"), std::string::npos) << line;
}

TEST_F(HybridReportTest, ProfileAndFigureDataOfEveryVisitedRoom) {
  ASSERT_FALSE(dir_.empty());
  EXPECT_TRUE(profileRooms(pipeline, 25, 2).empty());  // no map: nothing
  twoRooms();
  const std::vector<RoomProfile> p = profileRooms(pipeline, 25, 2);
  ASSERT_EQ(p.size(), 1u);  // the visited room
  EXPECT_EQ(p[0].room, 0);
  EXPECT_EQ(p[0].particles, 2u);
  EXPECT_EQ(p[0].doorways, 1);
  EXPECT_GT(p[0].nav_width, 0);
  EXPECT_GT(p[0].region_cells, 0u);
  EXPECT_EQ(p[0].objects_same_grid, 61);  // no Object-Map: every object the same grid
  EXPECT_GE(p[0].snapshot_ms, 0.0);
  EXPECT_EQ(p[0].line().rfind("hybrid_profile: room=0 particles=2 nav=", 0), 0u) << p[0].line();
  EXPECT_EQ(writeRoomFigureData(pipeline, dir_ + "/rooms", {25, 44}), 1);
  for (const char* f : {"room.yaml", "navigation_map.pgm", "navigation_map.yaml", "region.npy",
                        "room_type_best.npy", "opm_25.npy", "opm_44.npy"})
    EXPECT_TRUE(std::filesystem::exists(dir_ + "/rooms/room_0/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/rooms/room_1"));  // unvisited: no maps
  EXPECT_THROW(writeRoomFigureData(pipeline, dir_ + "/rooms", {}), std::invalid_argument);
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST_F(HybridReportTest, OutputDirectoryHoldsEveryVisitedRoomsMaps) {
  ASSERT_FALSE(dir_.empty());
  EXPECT_THROW(pipeline.writeOutputDirectory(dir_ + "/out"), std::runtime_error);  // no scan
  twoRooms();
  pipeline.writeOutputDirectory(dir_ + "/out");
  // the current room in the top folder, every visited room under rooms/ (room 1 behind
  // the doorway is unvisited: not listed, no folder)
  EXPECT_EQ(readText(dir_ + "/out/rooms/rooms.yaml"), "current_room: 0\nvisited_rooms:\n  - 0\n");
  for (const std::string d : {"/out/", "/out/rooms/room_0/"})
    for (const char* f : {"navigation_map.pgm", "navigation_map.yaml", "slam_map.pgm",
                          "room_types.npy", "room_types_seen.npy", "object_cells.npy",
                          "occupied_voxels.npy", "doorways.yaml", "trajectory.csv"})
      EXPECT_TRUE(std::filesystem::exists(dir_ + d + f)) << d << f;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/out/rooms/room_1"));
  // the value of an untouched cell: the options' prior (Eq. 5.3) and the OctoMap resolution
  const MappingNodeOptions o = twoParticleOptions();
  std::ostringstream want;
  want.precision(9);
  want << "prior: " << o.mapping.object.prior << "\nresolution: " << o.mapping.octo.resolution
       << "\n";
  EXPECT_EQ(readText(dir_ + "/out/object_maps.yaml"), want.str());
  EXPECT_EQ(readText(dir_ + "/out/rooms/room_0/object_maps.yaml"), want.str());
  EXPECT_EQ(readText(dir_ + "/out/trajectory.csv"),
            readText(dir_ + "/out/rooms/room_0/trajectory.csv"));
}

TEST_F(HybridReportTest, DifferenceNamesTheFirstDifferingField) {
  twoRooms();
  const auto a = pipeline.answerTopologicalMap(25);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_EQ(a.rooms.size(), 2u);
  ASSERT_EQ(a.doorways.size(), 1u);
  EXPECT_EQ(topologicalMapDifference(a, a), "");
  auto b = a;
  b.rooms[1].search_time += 1e-6f * (1.0f + std::fabs(b.rooms[1].search_time));
  EXPECT_EQ(topologicalMapDifference(a, b).rfind("rooms[1].search_time: ", 0), 0u)
      << topologicalMapDifference(a, b);
  b = a;
  b.doorways[0].door2_pose.position.y += 0.01;
  EXPECT_EQ(topologicalMapDifference(a, b).rfind("doorways[0].door2_pose", 0), 0u);
  b = a;
  b.rooms.pop_back();
  EXPECT_EQ(topologicalMapDifference(a, b), "rooms: 2 vs 1");
  b = a;
  b.current_room = 1;
  EXPECT_EQ(topologicalMapDifference(a, b).rfind("current_room", 0), 0u);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
