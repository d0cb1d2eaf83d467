// Save and restore of the hybrid map (map_store.h, docs/hybrid_map.md "Save and restore"):
// each layer's file round trip on hand-made maps with known values (exact equality), the
// container's refusals (truncated, wrong checksum, wrong kind), and the whole directory:
// a two-room map saved, loaded into a fresh mapper ("restart") and into the running one,
// giving the same TopologicalMap answer; a partial or corrupt directory refused naming the
// file, the current map kept; a failed save keeps the previous directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <unistd.h>

#include "../slam/synthetic_room.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_mapper/hybrid_mapper.h"
#include "active_object_search/hybrid_mapper/map_store.h"

namespace aos {
namespace hybrid_mapper {
namespace {

namespace fs = std::filesystem;
using slam::Pose2;

const slam::testing::Room kWorld{-3.0, -2.0, 4.0, 2.0, 2.5, 1.0, 3.0, 1.5, true};

HybridMapperOptions options() {
  HybridMapperOptions o;
  o.mapping.particles = 3;
  o.slam.particles = 3;
  o.slam.motion = {0.0, 0.0, 0.0, 0.0};
  o.slam.linear_update = 100.0;
  o.slam.angular_update = 100.0;
  o.slam.minimum_score = 1e12;
  o.slam.matcher.max_range = 10.0;
  o.slam.matcher.max_urange = 10.0;
  o.slam.seed = 5;
  return o;
}

std::shared_ptr<const mapping::RoomTypeSensorModel> model() {
  static auto m = std::make_shared<mapping::RoomTypeSensorModel>(mapping::loadRoomTypeSensorModel(
      std::string(AOS_SOURCE_DIR) + "/data/kb/room_type_sensor_model.csv"));
  return m;
}

std::unique_ptr<HybridMapper> makeMapper() {
  return std::make_unique<HybridMapper>(
      options(), model(),
      hybrid_map::loadRoomObjectCsv(std::string(AOS_SOURCE_DIR) + "/data/kb/kb.csv"));
}

bool scanAt(HybridMapper& m, const Pose2& odom, double stamp) {
  return m.addScan(slam::testing::castScan(kWorld, odom), odom, stamp);
}

// a fresh directory for one test, removed at the end
class TempDir {
 public:
  TempDir() {
    std::string t = (fs::temp_directory_path() / "aos_map_store_XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string path(const std::string& sub = "") const { return sub.empty() ? path_ : path_ + "/" + sub; }

 private:
  std::string path_;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
void spit(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << bytes;
}

template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const MapFormatError& e) {
    return e.what();
  }
  return "";
}

// ---- the container ----------------------------------------------------------------------------
TEST(MapStore, ContainerRoundTripAndRefusals) {
  const std::string payload("\x01\x00\x02hello", 8);
  const std::string bytes = encodeContainer("object_maps", payload);
  // magic 8 + version 4 + kind length 4 + "object_maps" 11 + payload length 8 + 8 + sum 8
  EXPECT_EQ(bytes.size(), 8u + 4 + 4 + 11 + 8 + 8 + 8);
  EXPECT_EQ(bytes.substr(0, 8), std::string("AOSHMAP\0", 8));
  EXPECT_EQ(decodeContainer(bytes, "object_maps", "f"), payload);
  // truncated by one byte, or to the header
  EXPECT_NE(errorOf([&] { decodeContainer(bytes.substr(0, bytes.size() - 1), "object_maps", "f.bin"); })
                .find("f.bin: truncated"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { decodeContainer(bytes.substr(0, 20), "object_maps", "f.bin"); }).find("f.bin"),
            std::string::npos);
  // one payload bit flipped: the checksum
  std::string flipped = bytes;
  flipped[36] ^= 0x10;
  EXPECT_NE(errorOf([&] { decodeContainer(flipped, "object_maps", "f.bin"); }).find("checksum mismatch"),
            std::string::npos);
  // another kind, another format, trailing bytes
  EXPECT_NE(errorOf([&] { decodeContainer(bytes, "room_types", "f.bin"); }).find("expected 'room_types'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { decodeContainer("P5\n3 3\n255\n", "room_types", "f.bin"); }).find("wrong magic"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { decodeContainer(bytes + "x", "object_maps", "f.bin"); }).find("after the checksum"),
            std::string::npos);
}

// ---- each layer, hand-made, exact ---------------------------------------------------------------
TEST(MapStore, SlamGridRoundTripIsExact) {
  slam::TiledGrid g(0.05);
  slam::Cell& a = g.mutableCell(3, 4);
  a.hits = 2, a.visits = 7, a.sum_dx = 0.0125f, a.sum_dy = -0.003f;
  slam::Cell& b = g.mutableCell(-40, 70);  // another tile, negative index
  b.hits = 0, b.visits = 1;
  const slam::TiledGrid r = parseSlamGrid(serializeSlamGrid(g), "slam_grid.bin", 0.05);
  EXPECT_EQ(r.tileCount(), 2u);
  slam::CellIndex lo, hi, rlo, rhi;
  ASSERT_TRUE(g.bounds(&lo, &hi));
  ASSERT_TRUE(r.bounds(&rlo, &rhi));
  EXPECT_EQ(lo.x, rlo.x);
  EXPECT_EQ(hi.y, rhi.y);
  ASSERT_NE(r.cell(3, 4), nullptr);
  EXPECT_EQ(r.cell(3, 4)->hits, 2);
  EXPECT_EQ(r.cell(3, 4)->visits, 7);
  EXPECT_EQ(r.cell(3, 4)->sum_dx, 0.0125f);
  EXPECT_EQ(r.cell(3, 4)->sum_dy, -0.003f);
  EXPECT_EQ(r.cell(-40, 70)->visits, 1);
  EXPECT_EQ(r.cell(0, 0)->visits, 0);    // same tile as (3, 4): allocated, empty
  EXPECT_EQ(r.cell(100, 100), nullptr);  // never allocated
  const slam::TernaryMap t0 = slam::toTernaryMap(g), t1 = slam::toTernaryMap(r);
  EXPECT_EQ(t0.width, t1.width);
  EXPECT_EQ(t0.data, t1.data);
  EXPECT_NE(errorOf([&] { parseSlamGrid(serializeSlamGrid(g), "slam_grid.bin", 0.1); }).find("resolution"),
            std::string::npos);
}

TEST(MapStore, ObjectMapsRoundTripIsExact) {
  mapping::ObjectMapperOptions o;
  mapping::ObjectMapper m(o);
  m.set(25, {1, 2, 3}, 0.7);
  m.set(25, {-5, 0, 7}, 0.123456789);  // stored as float
  m.set(0, {0, 0, 0}, 0.0);
  m.set(60, {100, -100, 2}, 1.0);
  const std::string bytes = serializeObjectMaps(m);
  mapping::ObjectMapper r(o);
  parseObjectMaps(bytes, "object_maps.bin", &r);
  EXPECT_EQ(r.touchedCells(), 4u);
  EXPECT_EQ(r.map(25).value({1, 2, 3}), static_cast<double>(0.7f));
  EXPECT_EQ(r.map(25).value({-5, 0, 7}), static_cast<double>(0.123456789f));
  EXPECT_EQ(r.map(0).value({0, 0, 0}), 0.0);
  EXPECT_EQ(r.map(60).value({100, -100, 2}), 1.0);
  EXPECT_FALSE(r.map(25).touched({1, 2, 4}));
  EXPECT_EQ(r.map(25).value({1, 2, 4}), o.prior);
  EXPECT_EQ(serializeObjectMaps(r), bytes);  // and back to the same bytes
  // a map made with another prior is refused
  mapping::ObjectMapperOptions other = o;
  other.prior = 0.02;
  mapping::ObjectMapper wrong(other);
  EXPECT_NE(errorOf([&] { parseObjectMaps(bytes, "object_maps.bin", &wrong); }).find("prior"),
            std::string::npos);
  // truncated in the middle of the cells: the container refuses it
  mapping::ObjectMapper t(o);
  EXPECT_NE(errorOf([&] { parseObjectMaps(bytes.substr(0, bytes.size() - 30), "object_maps.bin", &t); })
                .find("object_maps.bin: truncated"),
            std::string::npos);
}

TEST(MapStore, RoomTypesRoundTripIsExact) {
  mapping::RoomTypeMapperOptions o;
  mapping::RoomTypeMapper m(o, model());
  std::vector<float> p(mapping::kRoomTypes, 0.1f / 59.0f);
  p[38] = 0.9f;
  m.setCell(4, -2, p.data(), 3);
  std::vector<float> q(mapping::kRoomTypes, 1.0f / 60.0f);
  q[0] = 0.5f;
  m.setCell(-17, 30, q.data(), 65535);
  const std::string bytes = serializeRoomTypes(m);
  mapping::RoomTypeMapper r(o, model());
  parseRoomTypes(bytes, "room_types.bin", &r);
  EXPECT_EQ(r.seenCount(4, -2), 3);
  EXPECT_EQ(r.seenCount(-17, 30), 65535);
  EXPECT_EQ(r.seenCount(5, -2), 0);
  EXPECT_EQ(r.distribution(4, -2), p);
  EXPECT_EQ(r.distribution(-17, 30), q);
  EXPECT_EQ(r.distribution(5, -2), std::vector<float>(mapping::kRoomTypes, 1.0f / 60.0f));
  int x0, y0, x1, y1;
  ASSERT_TRUE(r.bounds(&x0, &y0, &x1, &y1));
  EXPECT_EQ(x0, -17);
  EXPECT_EQ(y0, -2);
  EXPECT_EQ(x1, 4);
  EXPECT_EQ(y1, 30);
  EXPECT_EQ(serializeRoomTypes(r), bytes);
}

TEST(MapStore, OctreeAndRoomStateRoundTripsAreExact) {
  octomap::OcTree t(0.1);
  t.updateNode(octomap::point3d(0.55f, 0.15f, 0.35f), true);
  t.updateNode(octomap::point3d(0.55f, 0.15f, 0.35f), true);
  t.updateNode(octomap::point3d(-1.05f, 2.25f, 0.05f), false);
  const std::shared_ptr<octomap::OcTree> r = parseOctree(serializeOctree(t), "octomap.ot");
  EXPECT_EQ(r->getNumLeafNodes(), t.getNumLeafNodes());
  EXPECT_EQ(r->search(0.55, 0.15, 0.35)->getLogOdds(), t.search(0.55, 0.15, 0.35)->getLogOdds());
  EXPECT_EQ(r->search(-1.05, 2.25, 0.05)->getLogOdds(), t.search(-1.05, 2.25, 0.05)->getLogOdds());
  EXPECT_EQ(r->search(3.0, 3.0, 0.5), nullptr);
  EXPECT_NE(errorOf([&] { parseOctree("# not an octree\n", "octomap.ot"); }).find("octomap.ot"),
            std::string::npos);

  RoomState s;
  s.room_id = 2;
  s.pose = {1.25, -0.5, 3.0};
  s.odometry = {10.0, 20.0, -1.0};
  s.stamp = 123.456;
  s.doorway_next_id = 4;
  mapping::Doorway d;
  d.id = 3;
  d.pose = {1.0, 2.0, 0.1};
  d.pose_array = {{1.0, 2.0, 0.1}, {1.1, 2.1, 0.2}};
  d.oldest = 1;
  d.this_room = 2;
  d.detections = 17;
  s.doorways = {d};
  const RoomState b = parseRoomState(serializeRoomState(s), "room_state.bin");
  EXPECT_EQ(b.room_id, 2);
  EXPECT_EQ(b.pose.theta, 3.0);
  EXPECT_EQ(b.odometry.y, 20.0);
  EXPECT_EQ(b.stamp, 123.456);
  EXPECT_EQ(b.doorway_next_id, 4);
  ASSERT_EQ(b.doorways.size(), 1u);
  EXPECT_EQ(b.doorways[0].pose_array[1].y, 2.1);
  EXPECT_EQ(b.doorways[0].oldest, 1u);
  EXPECT_EQ(b.doorways[0].detections, 17);
  EXPECT_EQ(b.doorways[0].counterpart_id, -1);
}

// ---- the whole map --------------------------------------------------------------------------
// A two-room map: room 0 with a cloud, a vision result and two doorways, a drive into room
// 1 through doorway 0, a cloud there; room 2 stays unvisited.
std::unique_ptr<HybridMapper> twoRoomMap() {
  auto m = makeMapper();
  EXPECT_TRUE(scanAt(*m, {0.0, 0.0, 0.0}, 0.0));
  EXPECT_TRUE(m->processDoorways({{1.0, 0.0, 0.0}, {-2.0, 1.0, M_PI / 2}}, 0.05, {0.0, 0.0, 0.0}));
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{0.55, -0.45, 0.35}, {-1.05, 0.55, 0.65}};
  cloud.clear_only = {{0.8, 0.8, 0.02}};
  EXPECT_TRUE(m->processCloud(cloud, 0.1, {0.0, 0.0, 0.0}));
  mapping::VisionInput v;
  v.base_from_camera.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  v.base_from_camera.t = {0.0, 0.0, 1.0};
  v.positions = {{0.55, -0.45, 0.35}, {-1.05, 0.55, 0.65}};
  v.probabilities.assign(2 * mapping::kObjectClasses, 0.0f);
  v.probabilities[25] = 0.8f;
  v.room_type_probabilities.assign(mapping::kRoomTypes, 0.0);
  v.room_type_probabilities[38] = 1.0;
  EXPECT_TRUE(m->processVision(v, 0.2, {0.0, 0.0, 0.0}));
  scanAt(*m, {1.21, 0.0, 0.0}, 2.0);  // through doorway 0: room 1
  EXPECT_EQ(m->currentRoom(), 1);
  cloud.obstacles = {{0.5, 0.3, 0.5}};
  EXPECT_TRUE(m->processCloud(cloud, 2.1, {1.21, 0.0, 0.0}));
  m->setExplored(0);
  m->takeDoorwayEvents();
  m->takeRoomTransitions();
  return m;
}

void expectSameAnswer(const hybrid_map::TopologicalMapAnswer& a,
                      const hybrid_map::TopologicalMapAnswer& b) {
  EXPECT_EQ(a.current_room, b.current_room);
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (std::size_t i = 0; i < a.rooms.size(); ++i) {
    const hybrid_map::RoomAttributes &x = a.rooms[i], &y = b.rooms[i];
    const std::string r = "room " + std::to_string(i);
    EXPECT_EQ(x.visited, y.visited) << r;
    EXPECT_EQ(x.explored, y.explored) << r;
    EXPECT_EQ(x.doorways, y.doorways) << r;
    EXPECT_NEAR(x.object_probability, y.object_probability, 1e-12) << r;
    EXPECT_NEAR(x.search_time, y.search_time, 1e-9) << r;
    EXPECT_NEAR(x.expected_search_time, y.expected_search_time, 1e-9) << r;
    EXPECT_EQ(x.num_explored, y.num_explored) << r;
    EXPECT_EQ(x.num_occupied_2d, y.num_occupied_2d) << r;
    EXPECT_EQ(x.dominant_room_type, y.dominant_room_type) << r;
    ASSERT_EQ(x.to_doorway_times.size(), y.to_doorway_times.size()) << r;
    for (std::size_t j = 0; j < x.to_doorway_times.size(); ++j)
      EXPECT_NEAR(x.to_doorway_times[j], y.to_doorway_times[j], 1e-9) << r;
    ASSERT_EQ(x.room_type_probabilities.size(), y.room_type_probabilities.size()) << r;
    for (std::size_t j = 0; j < x.room_type_probabilities.size(); ++j)
      EXPECT_NEAR(x.room_type_probabilities[j], y.room_type_probabilities[j], 1e-12) << r;
  }
  EXPECT_EQ(a.traverse_times, b.traverse_times);
}

TEST(MapStore, SavedMapLoadsIntoAFreshMapperWithTheSameAnswer) {
  TempDir tmp;
  auto m = twoRoomMap();
  const hybrid_map::TopologicalMapAnswer before = m->topologicalMapAnswer(25);
  ASSERT_EQ(before.rooms.size(), 3u);
  EXPECT_GT(before.rooms[0].object_probability, 0.0);
  const std::string dir = tmp.path("home_map");
  EXPECT_GT(saveHybridMap(*m, dir), 0u);
  EXPECT_TRUE(hasSavedMap(dir));
  for (const char* f : {"manifest.yaml", "topology.yaml", "room_0/octomap.ot", "room_0/slam_map.pgm",
                        "room_0/navigation_map.yaml", "room_1/object_maps.bin", "room_1/room_types.bin"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(dir) / f)) << f;
  EXPECT_FALSE(fs::exists(fs::path(dir) / "room_2"));  // unvisited: no maps
  // nothing but the directory is left in its parent (no temporary sibling)
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
  const std::string pgm = slurp(dir + "/room_0/slam_map.pgm");
  EXPECT_EQ(pgm.substr(0, 3), "P5\n");

  // "restart": a fresh mapper (no scan yet) loads it
  auto fresh = makeMapper();
  loadHybridMap(dir, fresh.get());
  ASSERT_TRUE(fresh->initialized());
  EXPECT_EQ(fresh->currentRoom(), 1);
  EXPECT_TRUE(fresh->topology().room(0).explored);
  expectSameAnswer(before, fresh->topologicalMapAnswer(25));
  // the maps themselves: the best particle's, in every particle
  for (int room : {0, 1}) {
    const mapping::RoomMapper& a = *m->roomMapper(room);
    const mapping::RoomMapper& b = *fresh->roomMapper(room);
    EXPECT_EQ(b.particleCount(), 3u);
    const std::size_t ia = a.bestParticleIndex();
    for (std::size_t ib = 0; ib < b.particleCount(); ++ib) {
      EXPECT_EQ(a.navigationMap(ia).data, b.navigationMap(ib).data) << room;
      EXPECT_EQ(a.maps(ia).octo.leafCount(), b.maps(ib).octo.leafCount()) << room;
      EXPECT_EQ(a.maps(ia).objects.touchedCells(), b.maps(ib).objects.touchedCells()) << room;
      EXPECT_EQ(a.maps(ia).doorways.doorways().size(), b.maps(ib).doorways.doorways().size()) << room;
      EXPECT_EQ(a.slam().particle(ia).pose.x, b.slam().particle(ib).pose.x) << room;
    }
  }
  EXPECT_NEAR(fresh->mapToOdom().x, m->mapToOdom().x, 1e-12);
  EXPECT_NEAR(fresh->mapToOdom().theta, m->mapToOdom().theta, 1e-12);

  // mapping goes on after the restore: the next scan moves by the odometry since the save,
  // a cloud is mapped at once, the way back into room 0 re-enters the restored room
  const Pose2 m2o = fresh->mapToOdom();
  scanAt(*fresh, {1.3, 0.0, 0.0}, 3.0);
  EXPECT_EQ(fresh->currentRoom(), 1);
  EXPECT_NEAR(fresh->mapToOdom().x, m2o.x, 1e-9);  // no motion noise: map -> odom unchanged
  EXPECT_NEAR(fresh->mapToOdom().y, m2o.y, 1e-9);
  EXPECT_GT(std::hypot(fresh->robotPose().x - m->robotPose().x,
                       fresh->robotPose().y - m->robotPose().y), 0.089);
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{0.6, 0.2, 0.5}};
  mapping::CloudUpdateStats stats;
  ASSERT_TRUE(fresh->processCloud(cloud, 3.1, {1.3, 0.0, 0.0}, &stats));
  EXPECT_EQ(stats.particles, 3u);
  scanAt(*fresh, {0.75, 0.0, 0.0}, 4.0);
  EXPECT_EQ(fresh->currentRoom(), 0);
  ASSERT_EQ(fresh->takeRoomTransitions().size(), 1u);
}

TEST(MapStore, LoadIntoTheRunningMapperAndResave) {
  TempDir tmp;
  auto m = twoRoomMap();
  const hybrid_map::TopologicalMapAnswer before = m->topologicalMapAnswer(25);
  const std::string dir = tmp.path("map");
  saveHybridMap(*m, dir);
  // the map changes, then the saved one is loaded back over it
  mapping::PreparedCloud cloud;
  cloud.origin = {0.0, 0.0, 1.0};
  cloud.obstacles = {{0.3, -0.3, 0.3}};
  ASSERT_TRUE(m->processCloud(cloud, 2.5, {1.21, 0.0, 0.0}));
  loadHybridMap(dir, m.get());
  expectSameAnswer(before, m->topologicalMapAnswer(25));
  // saving again over the previous directory: the same files, the same bytes
  const std::string topo = slurp(dir + "/topology.yaml"), grid = slurp(dir + "/room_0/slam_grid.bin");
  saveHybridMap(*m, dir);
  EXPECT_EQ(slurp(dir + "/topology.yaml"), topo);
  EXPECT_EQ(slurp(dir + "/room_0/slam_grid.bin"), grid);
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path()), fs::directory_iterator()), 1);
}

TEST(MapStore, PartialOrCorruptDirectoriesAreRefusedNamingTheFile) {
  TempDir tmp;
  auto m = twoRoomMap();
  const std::string dir = tmp.path("map");
  saveHybridMap(*m, dir);
  auto target = twoRoomMap();
  target->setExplored(1);  // marks the map the refusals must keep
  const hybrid_map::TopologicalMapAnswer kept = target->topologicalMapAnswer(25);
  auto copy = [&](const std::string& name) {
    const std::string c = tmp.path(name);
    fs::copy(dir, c, fs::copy_options::recursive);
    return c;
  };
  // truncated OctoMap
  std::string bad = copy("truncated");
  const std::string ot = slurp(bad + "/room_1/octomap.ot");
  spit(bad + "/room_1/octomap.ot", ot.substr(0, ot.size() / 2));
  std::string e = errorOf([&] { loadHybridMap(bad, target.get()); });
  EXPECT_NE(e.find("room_1/octomap.ot"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // one byte of an object map changed
  bad = copy("corrupt");
  std::string om = slurp(bad + "/room_0/object_maps.bin");
  om[om.size() / 2] ^= 0x01;
  spit(bad + "/room_0/object_maps.bin", om);
  e = errorOf([&] { loadHybridMap(bad, target.get()); });
  EXPECT_NE(e.find("room_0/object_maps.bin"), std::string::npos) << e;
  EXPECT_NE(e.find("checksum"), std::string::npos) << e;
  // a missing room file
  bad = copy("missing");
  fs::remove(bad + "/room_0/room_types.bin");
  e = errorOf([&] { loadHybridMap(bad, target.get()); });
  EXPECT_NE(e.find("room_0/room_types.bin"), std::string::npos) << e;
  // no manifest (a partial directory, or none at all)
  bad = copy("no_manifest");
  fs::remove(bad + "/manifest.yaml");
  e = errorOf([&] { loadHybridMap(bad, target.get()); });
  EXPECT_NE(e.find("manifest.yaml"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { loadHybridMap(tmp.path("nothing"), target.get()); }).find("nothing"),
            std::string::npos);
  // a manifest cut short
  bad = copy("manifest_cut");
  const std::string man = slurp(bad + "/manifest.yaml");
  spit(bad + "/manifest.yaml", man.substr(0, man.size() - 40));
  e = errorOf([&] { loadHybridMap(bad, target.get()); });
  EXPECT_NE(e.find("manifest.yaml"), std::string::npos) << e;
  // every refusal kept the current map
  EXPECT_TRUE(target->topology().room(1).explored);
  expectSameAnswer(kept, target->topologicalMapAnswer(25));
}

TEST(MapStore, AFailedSaveKeepsThePreviousDirectory) {
  TempDir tmp;
  auto m = twoRoomMap();
  const std::string dir = tmp.path("map");
  saveHybridMap(*m, dir);
  const std::string topo = slurp(dir + "/topology.yaml");
  // a directory that holds something else is never overwritten
  const std::string other = tmp.path("photos");
  fs::create_directory(other);
  spit(other + "/holiday.jpg", "jpeg");
  EXPECT_THROW(saveHybridMap(*m, other), std::runtime_error);
  EXPECT_EQ(slurp(other + "/holiday.jpg"), "jpeg");
  // a save whose temporary sibling cannot be made (parent not writable) fails, the
  // previous map stays whole and loadable
  if (::geteuid() != 0) {  // root writes anyway
    fs::permissions(tmp.path(), fs::perms::owner_read | fs::perms::owner_exec);
    m->setExplored(1);
    EXPECT_THROW(saveHybridMap(*m, dir), std::runtime_error);
    fs::permissions(tmp.path(), fs::perms::owner_all);
    EXPECT_EQ(slurp(dir + "/topology.yaml"), topo);
  }
  auto fresh = makeMapper();
  loadHybridMap(dir, fresh.get());
  EXPECT_FALSE(fresh->topology().room(1).explored);
  // no map before the first scan: nothing to save
  EXPECT_THROW(saveHybridMap(*makeMapper(), tmp.path("empty")), std::runtime_error);
}

}  // namespace
}  // namespace hybrid_mapper
}  // namespace aos
