// Save and restore of the topology: exact round trip, atomic writes, refused bad files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "active_object_search/hybrid_map/map_io.h"

namespace {

namespace hm = aos::hybrid_map;
namespace fs = std::filesystem;
using aos::slam::Pose2;

hm::TopologicalMap sampleMap() {
  hm::TopologicalMap map;
  map.addDoorway(0, Pose2{5.0, 0.1, 0.3});
  map.addDoorway(0, Pose2{0.0, 5.0, M_PI / 2});
  map.setCurrentRoom(1);
  map.updateDoorwayPose(0, 1, Pose2{1.0 / 3.0, -2.0, 2.9});
  map.setExplored(1, true);
  map.addDoorway(1, Pose2{7.0, 4.0, -1.0});
  return map;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("aos_hm_test_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectSame(const hm::TopologicalMap& a, const hm::TopologicalMap& b) {
  ASSERT_EQ(a.numRooms(), b.numRooms());
  ASSERT_EQ(a.numDoorways(), b.numDoorways());
  EXPECT_EQ(a.currentRoom(), b.currentRoom());
  for (int i = 0; i < a.numRooms(); ++i) {
    EXPECT_EQ(a.room(i).visited, b.room(i).visited);
    EXPECT_EQ(a.room(i).explored, b.room(i).explored);
    EXPECT_EQ(a.room(i).doorways, b.room(i).doorways);
  }
  for (int i = 0; i < a.numDoorways(); ++i) {
    const hm::Doorway &x = a.doorway(i), &y = b.doorway(i);
    EXPECT_EQ(x.room1, y.room1);
    EXPECT_EQ(x.room2, y.room2);
    EXPECT_EQ(x.pose1.x, y.pose1.x);  // bit-exact (%.17g)
    EXPECT_EQ(x.pose1.y, y.pose1.y);
    EXPECT_EQ(x.pose1.theta, y.pose1.theta);
    EXPECT_EQ(x.pose2.x, y.pose2.x);
    EXPECT_EQ(x.pose2.y, y.pose2.y);
    EXPECT_EQ(x.pose2.theta, y.pose2.theta);
  }
}

TEST(MapIo, RoundTripIsExact) {
  const hm::TopologicalMap map = sampleMap();
  TempDir dir;
  const fs::path file = dir.path / "topology.yaml";
  hm::saveTopology(map, file.string());
  expectSame(map, hm::loadTopology(file.string()));
  // Saving again over it: same bytes, no temporary left behind.
  hm::saveTopology(hm::loadTopology(file.string()), file.string());
  EXPECT_EQ(readAll(file), hm::serializeTopology(map));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) { (void)e; ++files; }
  EXPECT_EQ(files, 1);
  // A start-only map (no doorways).
  expectSame(hm::TopologicalMap(), hm::parseTopology(hm::serializeTopology(hm::TopologicalMap()), "x"));
}

TEST(MapIo, CorruptOrPartialFilesAreRefused) {
  const std::string good = hm::serializeTopology(sampleMap());
  // One changed digit.
  std::string bad = good;
  bad.replace(bad.find("room2: 2"), 8, "room2: 1");
  try {
    hm::parseTopology(bad, "t.yaml");
    FAIL() << "accepted a modified file";
  } catch (const hm::MapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t.yaml"), std::string::npos);
  }
  // Cut in the middle (partial write).
  EXPECT_THROW(hm::parseTopology(good.substr(0, good.size() / 2), "t.yaml"), hm::MapFormatError);
  // Cut at a line end: no checksum line.
  const std::string head = good.substr(0, good.rfind("checksum"));
  EXPECT_THROW(hm::parseTopology(head, "t.yaml"), hm::MapFormatError);
  EXPECT_THROW(hm::parseTopology("", "t.yaml"), hm::MapFormatError);
  EXPECT_THROW(hm::loadTopology("/nonexistent/dir/t.yaml"), hm::MapFormatError);
}

TEST(MapIo, InconsistentButIntactDocumentIsRefused) {
  // A document with a valid checksum whose doorway names a room that does not exist.
  const std::string good = hm::serializeTopology(sampleMap());
  std::string body = good.substr(0, good.rfind("checksum"));
  body.replace(body.find("room2: 2"), 8, "room2: 9");
  // Checksummed again (FNV-1a 64 of everything before the checksum line), so parsing
  // must fail on consistency, not on the checksum.
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : body) { h ^= c; h *= 1099511628211ull; }
  char sum[64];
  std::snprintf(sum, sizeof(sum), "checksum: \"fnv1a64:%016llx\"\n",
                static_cast<unsigned long long>(h));
  try {
    hm::parseTopology(body + sum, "t.yaml");
    FAIL() << "accepted an inconsistent map";
  } catch (const hm::MapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("inconsistent"), std::string::npos) << e.what();
  }
}

TEST(MapIo, FailedSaveKeepsThePreviousFile) {
  TempDir dir;
  const fs::path file = dir.path / "topology.yaml";
  hm::saveTopology(hm::TopologicalMap(), file.string());
  const std::string before = readAll(file);
  // The target is a directory: rename fails, the old content and no temporary remain.
  const fs::path blocked = dir.path / "blocked";
  fs::create_directories(blocked / "inside");
  EXPECT_THROW(hm::saveTopology(sampleMap(), blocked.string()), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(blocked));
  EXPECT_EQ(readAll(file), before);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) { (void)e; ++files; }
  EXPECT_EQ(files, 2);  // topology.yaml and blocked/
  EXPECT_THROW(hm::saveTopology(sampleMap(), (dir.path / "no" / "t.yaml").string()),
               std::runtime_error);
}

}  // namespace
