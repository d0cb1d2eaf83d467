// The ROS boundary without a master: parameters, and every bad input of issue 11 item 4
// counted by reason (tf from a tf2::BufferCore filled by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

#include <sensor_msgs/point_cloud2_iterator.h>

#include "active_object_search/hybrid_map/map_io.h"
#include "mapping_pipeline.h"
#include "pipeline_test_support.h"

namespace aos {
namespace mapping {
namespace {

const std::string kSource = AOS_SOURCE_DIR;

MappingNodeOptions defaults() { return test_support::twoParticleOptions(); }

TEST(MappingParameters, ShippedYamlLoads) {
  MappingNodeOptions o;
  applyYaml(readFlatYaml(kSource + "/config/mapping.yaml"), &o);
  EXPECT_EQ(o.mapping.particles, 10);  // mapping_node overrides mapping.particles
  EXPECT_EQ(o.mapping.octo.max_points, 500);
  EXPECT_DOUBLE_EQ(o.mapping.octo.prob_miss, 0.45);  // the node's, not liboctomap's 0.4
  EXPECT_DOUBLE_EQ(o.mapping.room_type.v_eq, 0.4);
  EXPECT_DOUBLE_EQ(o.mapping.room_type.cap, 0.8);
  EXPECT_DOUBLE_EQ(o.mapping.octo.resolution, 0.1);
  EXPECT_DOUBLE_EQ(o.mapping.object.resolution, 0.1);
  EXPECT_DOUBLE_EQ(o.mapping.object.v_hit, 0.7);
  EXPECT_DOUBLE_EQ(o.slam.matcher.max_range, 4.0);
  EXPECT_TRUE(o.max_range_set);
  EXPECT_DOUBLE_EQ(o.probability.room_occupied_margin, 0.7);
  EXPECT_DOUBLE_EQ(o.mapping.room_type.min_room_share, 0.5);
  EXPECT_DOUBLE_EQ(o.topology.known_room_distance, 1.0);
  EXPECT_DOUBLE_EQ(o.topology.loop_association_angle, 0.7854);
  // the opening of "an image through a doorway" is the room region's virtual wall
  applyYaml({{"mapping", {{"doorway_block_half_width", "0.45"}}}}, &o);
  EXPECT_DOUBLE_EQ(o.mapping.room_type.doorway_half_width, 0.45);
}

TEST(MappingParameters, ShippedDetectionRangesLoad) {
  MappingNodeOptions o;
  const std::string classes = kSource + "/data/coco_classes.txt";
  applyDetectionRangesYaml(readFlatYaml(kSource + "/config/detection_ranges.yaml"), classes, &o);
  // spoon (object id 25): {near: 1.0, far: 1.6}; cell phone (48): {near: 1.2, far: 2.5}
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_near[25], 1.0);
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_far[25], 1.6);
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_near[48], 1.2);
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_far[48], 2.5);
  // dining table (41) is not listed: default {near: 3.5, far: 3.5}
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_near[41], 3.5);
  EXPECT_DOUBLE_EQ(o.mapping.object.detection_far[41], 3.5);
  validate(o.mapping);
  // an entry that is no flow mapping, or an unknown class, names the entry
  for (const auto& bad : std::vector<std::pair<std::string, std::string>>{
           {"spoon", "0.6"}, {"spork", "{near: 0.6, far: 1.4}"}, {"spoon", "{near: 1.4, far: 0.6}"}}) {
    try {
      applyDetectionRangesYaml({{"detection_ranges", {{bad.first, bad.second}}}}, classes, &o);
      ADD_FAILURE() << bad.first << ": " << bad.second << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("detection_ranges/" + bad.first), std::string::npos)
          << e.what();
    }
  }
  // no section: nothing changes
  MappingNodeOptions p;
  applyDetectionRangesYaml({{"mapping", {}}}, classes, &p);
  EXPECT_EQ(p.mapping.object.detection_far[25], std::numeric_limits<double>::infinity());
}

TEST(MappingParameters, BadValuesNameTheParameter) {
  auto message = [](const std::string& section, const std::string& key, const std::string& value) {
    MappingNodeOptions o;
    try {
      applyYaml({{section, {{key, value}}}}, &o);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("mapping", "v_hit", "1.5").find("v_hit"), std::string::npos);
  EXPECT_NE(message("mapping_node", "particles", "0").find("particles"), std::string::npos);
  EXPECT_NE(message("mapping_node", "max_points", "2.5").find("max_points"), std::string::npos);
  EXPECT_NE(message("mapping_node", "room_type_cap", "abc").find("room_type_cap"), std::string::npos);
  EXPECT_NE(message("mapping_node", "no_such_key", "1").find("no_such_key"), std::string::npos);
  EXPECT_NE(message("mapping_node", "cloud_interval", "-1").find("cloud_interval"), std::string::npos);
  EXPECT_EQ(message("mapping", "gaussian_sigma", "0.5"), "");  // a Python-side key: ignored
  EXPECT_NE(message("topology", "known_room_distance", "-1").find("known_room_distance"),
            std::string::npos);
  EXPECT_NE(message("topology", "loop_distance", "1").find("loop_distance"), std::string::npos);
  EXPECT_NE(message("mapping", "room_occupied_margin", "-0.1").find("room_occupied_margin"),
            std::string::npos);
  MappingNodeOptions o = defaults();
  o.mapping.octo.clamp_min = 0.99;
  try {
    MappingPipeline p(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("octomap_clamp_min"), std::string::npos);
  }
}

using test_support::planarTransform;

class PipelineTest : public ::testing::Test {
 protected:
  PipelineTest() : pipeline(defaults()), tf(ros::Duration(100.0)) {
    ros::Time::init();  // the throttled log messages read the clock
    tf.setTransform(planarTransform("base_footprint", "laser", 0, 0, 0.15, 0), "test", true);
    tf.setTransform(planarTransform("base_footprint", "camera", 0, 0, 1.0, 0), "test", true);
    for (int i = 0; i <= 20; ++i)
      tf.setTransform(planarTransform("odom", "base_footprint", 0.01 * i, 0, 0, 0.1 * i), "test");
  }
  sensor_msgs::LaserScan scan(double stamp) const { return test_support::laserScan(stamp); }
  sensor_msgs::PointCloud2 cloud(double stamp, int w, int h, float value) const {
    sensor_msgs::PointCloud2 c;
    c.header.frame_id = "camera";
    c.header.stamp = ros::Time(stamp);
    sensor_msgs::PointCloud2Modifier m(c);
    m.setPointCloud2FieldsByString(1, "xyz");
    m.resize(static_cast<std::size_t>(w) * h);
    c.width = w;
    c.height = h;
    c.row_step = c.point_step * w;
    sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
    for (; x != x.end(); ++x, ++y, ++z) {
      *x = 1.0f;
      *y = 0.0f;
      *z = value;
    }
    return c;
  }
  active_object_search::VisionResult vision(double stamp, int probs, int room_types) const {
    active_object_search::VisionResult v;
    v.header.frame_id = "camera";
    v.header.stamp = ros::Time(stamp);
    v.camera_pose_stamp = v.header.stamp;
    v.odom_frame = "odom";
    active_object_search::DetectionSample s;
    s.position.x = 0.0;
    s.position.y = 0.0;
    s.position.z = 1.5;
    s.probabilities.assign(probs, 0.0f);
    v.samples.push_back(s);
    v.room_type_probabilities.assign(room_types, 1.0f / 60.0f);
    return v;
  }
  MappingPipeline pipeline;
  tf2::BufferCore tf;
};

TEST_F(PipelineTest, BadInputsAreCountedDrops) {
  EXPECT_FALSE(pipeline.prepareCloud(cloud(0.0, 4, 3, 1.0f), tf));  // nothing before a scan
  EXPECT_EQ(pipeline.drops().at("before_first_scan"), 1u);
  ASSERT_TRUE(pipeline.handleScan(scan(0.0), tf));
  sensor_msgs::LaserScan fewer = scan(0.1);
  fewer.ranges.resize(300);
  EXPECT_FALSE(pipeline.handleScan(fewer, tf));
  EXPECT_EQ(pipeline.drops().at("wrong_beam_geometry"), 1u);
  // clouds: empty, not organized, all NaN, no tf at the stamp; then a good one
  EXPECT_FALSE(pipeline.prepareCloud(cloud(0.5, 0, 0, 1.0f), tf));
  EXPECT_EQ(pipeline.drops().at("empty_cloud"), 1u);
  EXPECT_FALSE(pipeline.prepareCloud(cloud(0.5, 12, 1, 1.0f), tf));
  EXPECT_EQ(pipeline.drops().at("unorganized_cloud"), 1u);
  EXPECT_FALSE(pipeline.prepareCloud(cloud(0.5, 4, 3, std::numeric_limits<float>::quiet_NaN()), tf));
  EXPECT_EQ(pipeline.drops().at("nan_cloud"), 1u);
  EXPECT_FALSE(pipeline.prepareCloud(cloud(50.0, 4, 3, 1.0f), tf));  // odometry ends at 2 s
  EXPECT_EQ(pipeline.drops().at("no_tf"), 1u);
  auto job = pipeline.prepareCloud(cloud(0.5, 4, 3, 1.0f), tf);
  ASSERT_TRUE(job);
  EXPECT_EQ(job->cloud.kept_points, 1u);  // 12 equal points: one voxel
  EXPECT_NEAR(job->odometry.x, 0.05, 1e-9);
  pipeline.integrateCloud(*job);
  EXPECT_EQ(pipeline.clouds(), 1u);
  // vision: wrong probability count, wrong room-type count, then a good one
  EXPECT_FALSE(pipeline.handleVision(vision(1.0, 60, 60), tf));
  EXPECT_EQ(pipeline.drops().at("wrong_probability_count"), 1u);
  EXPECT_FALSE(pipeline.handleVision(vision(1.0, 61, 59), tf));
  EXPECT_EQ(pipeline.drops().at("wrong_room_type_count"), 1u);
  active_object_search::VisionResult nan_sample = vision(1.0, 61, 60);
  nan_sample.samples[0].position.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(pipeline.handleVision(nan_sample, tf));  // the message is used, the sample not
  EXPECT_EQ(pipeline.drops().at("bad_samples"), 1u);
  EXPECT_EQ(pipeline.visionResults(), 1u);
  // doorways: one NaN pose skipped and counted, the other mapped
  geometry_msgs::PoseArray doors;
  doors.header.frame_id = "base_footprint";
  doors.header.stamp = ros::Time(1.0);
  doors.poses.resize(2);
  doors.poses[0].orientation.w = 1.0;
  doors.poses[0].position.x = 2.0;
  doors.poses[1].orientation.w = 1.0;
  doors.poses[1].position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(pipeline.handleDoorways(doors, tf));
  EXPECT_EQ(pipeline.drops().at("nan_doorway_pose"), 1u);
  const geometry_msgs::PoseArray out = pipeline.doorways(ros::Time(1.0));
  ASSERT_EQ(out.poses.size(), 1u);
  // robot at odometry x = 0.1 at t = 1 s, map = odom at the first scan: doorway at 2.1
  EXPECT_NEAR(out.poses[0].position.x, 2.1, 0.05);
  // maps published ternary
  const nav_msgs::OccupancyGrid nav = pipeline.navigationMap(ros::Time(1.0));
  ASSERT_GT(nav.data.size(), 0u);
  for (std::int8_t v : nav.data) EXPECT_TRUE(v == -1 || v == 0 || v == 100);
}

// Out of order (issue 17's out_of_order.yaml, duplicate.yaml): a scan at or before the
// previous one's stamp is dropped (the SLAM took the step back and forth as motion); a
// cloud or vision result within the interval of the last one taken is skipped whichever
// side it lies on, and an older one taken does not move the reference back.
TEST_F(PipelineTest, OutOfOrderScansAreDroppedAndOlderCloudsDoNotDefeatTheInterval) {
  ASSERT_TRUE(pipeline.handleScan(scan(0.1), tf));
  ASSERT_TRUE(pipeline.handleScan(scan(0.3), tf));
  EXPECT_FALSE(pipeline.handleScan(scan(0.2), tf));  // overtaken by 0.3
  EXPECT_FALSE(pipeline.handleScan(scan(0.3), tf));  // the same stamp again
  EXPECT_EQ(pipeline.drops().at("scan_out_of_order"), 2u);
  EXPECT_TRUE(pipeline.handleScan(scan(0.4), tf));
  EXPECT_EQ(pipeline.scans(), 3u);
  // clouds, cloud_interval 0.4 s
  auto info = [this](const char* key) {
    const auto counts = pipeline.infoCounts();
    return counts.count(key) ? counts.at(key) : 0u;
  };
  ASSERT_TRUE(pipeline.prepareCloud(cloud(1.0, 4, 3, 1.0f), tf));
  EXPECT_FALSE(pipeline.prepareCloud(cloud(0.8, 4, 3, 1.0f), tf));   // 0.2 s before it
  EXPECT_FALSE(pipeline.prepareCloud(cloud(1.2, 4, 3, 1.0f), tf));   // 0.2 s after it
  EXPECT_EQ(info("clouds_skipped_by_interval"), 2u);
  EXPECT_TRUE(pipeline.prepareCloud(cloud(0.5, 4, 3, 1.0f), tf));    // 0.5 s before: a view
  EXPECT_FALSE(pipeline.prepareCloud(cloud(1.3, 4, 3, 1.0f), tf));   // still 1.0's interval
  EXPECT_TRUE(pipeline.prepareCloud(cloud(1.45, 4, 3, 1.0f), tf));
  EXPECT_EQ(info("clouds_skipped_by_interval"), 3u);
  // vision results, vision_interval 0.4 s
  EXPECT_TRUE(pipeline.handleVision(vision(1.0, 61, 60), tf));
  EXPECT_FALSE(pipeline.handleVision(vision(0.9, 61, 60), tf));
  EXPECT_FALSE(pipeline.handleVision(vision(1.3, 61, 60), tf));
  EXPECT_TRUE(pipeline.handleVision(vision(1.5, 61, 60), tf));
  EXPECT_EQ(info("vision_skipped_by_interval"), 2u);
}

// ~save, ~load and ~load_on_start through the pipeline (docs/mapping.md): a map saved by one
// pipeline is loaded by another at its first scan ("respawn") and answers the same; a
// corrupt directory is refused by loadMap (the map kept) and at the first scan (a new map).
TEST_F(PipelineTest, SavedMapLoadsAtTheFirstScanOfAnotherPipeline) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "aos_pipeline_map_XXXXXX").string();
  ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
  const std::string dir = tmpl + "/map", bad = tmpl + "/bad";
  EXPECT_THROW(pipeline.saveMap(dir), std::runtime_error);  // nothing before the first scan
  EXPECT_THROW(pipeline.loadMap(dir), std::runtime_error);
  ASSERT_TRUE(pipeline.handleScan(scan(0.0), tf));
  auto job = pipeline.prepareCloud(cloud(0.5, 4, 3, 1.0f), tf);
  ASSERT_TRUE(job);
  pipeline.integrateCloud(*job);
  ASSERT_TRUE(pipeline.handleVision(vision(1.0, 61, 60), tf));
  const auto before = pipeline.answerTopologicalMap(25);
  ASSERT_TRUE(before.ok) << before.message;
  EXPECT_NE(pipeline.saveMap(dir).find("saved 1 rooms"), std::string::npos);

  MappingPipeline respawned(defaults());
  respawned.loadAtFirstScan(dir);
  ASSERT_TRUE(respawned.handleScan(scan(0.0), tf));  // the robot where it was at the save
  EXPECT_EQ(respawned.mapsLoaded(), 1u);
  const auto after = respawned.answerTopologicalMap(25);
  ASSERT_TRUE(after.ok) << after.message;
  ASSERT_EQ(after.rooms.size(), before.rooms.size());
  EXPECT_EQ(after.rooms[0].room_type_probabilities.size(), 60u);  // the vision result's cone
  EXPECT_FLOAT_EQ(after.rooms[0].object_probability, before.rooms[0].object_probability);
  EXPECT_FLOAT_EQ(after.rooms[0].search_time, before.rooms[0].search_time);
  EXPECT_FLOAT_EQ(after.rooms[0].expected_search_time, before.rooms[0].expected_search_time);
  // without the load, the same first scan gives another map (no camera data)
  MappingPipeline fresh(defaults());
  ASSERT_TRUE(fresh.handleScan(scan(0.0), tf));
  EXPECT_TRUE(fresh.answerTopologicalMap(25).rooms[0].room_type_probabilities.empty());

  // a corrupt copy: refused by loadMap naming the file (the map kept), and at a first scan
  std::filesystem::copy(dir, bad, std::filesystem::copy_options::recursive);
  {
    std::fstream f(bad + "/room_0/room_types.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x7f');
  }
  try {
    respawned.loadMap(bad);
    ADD_FAILURE() << "a corrupt directory was loaded";
  } catch (const hybrid_map::MapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("room_0/room_types.bin"), std::string::npos) << e.what();
  }
  EXPECT_FLOAT_EQ(respawned.answerTopologicalMap(25).rooms[0].object_probability,
                  before.rooms[0].object_probability);
  MappingPipeline refused(defaults());
  refused.loadAtFirstScan(bad);
  ASSERT_TRUE(refused.handleScan(scan(0.0), tf));
  EXPECT_EQ(refused.mapsLoaded(), 0u);  // a new map instead
  std::error_code ec;
  std::filesystem::remove_all(tmpl, ec);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
