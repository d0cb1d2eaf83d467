// Output files: map_server PGM / YAML and .npy headers.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "active_object_search/mapping/map_export.h"

namespace aos {
namespace mapping {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(MapExport, PgmTopRowFirstAndTernaryPixels) {
  slam::TernaryMap m;
  m.width = 2;
  m.height = 2;
  m.resolution = 0.05;
  m.origin_x = -1.0;
  m.origin_y = 2.0;
  m.data = {100, 0, -1, 0};  // row 0 (south): occupied, free; row 1 (north): unknown, free
  const std::string path = ::testing::TempDir() + "export_test.pgm";
  writePgm(path, m);
  const std::string s = slurp(path);
  ASSERT_GE(s.size(), 4u);
  EXPECT_EQ(s.substr(0, 3), "P5\n");
  const std::string px = s.substr(s.size() - 4);
  EXPECT_EQ(static_cast<unsigned char>(px[0]), 205);  // north row first
  EXPECT_EQ(static_cast<unsigned char>(px[1]), 254);
  EXPECT_EQ(static_cast<unsigned char>(px[2]), 0);
  EXPECT_EQ(static_cast<unsigned char>(px[3]), 254);
  writeMapYaml(path + ".yaml", "export_test.pgm", m);
  const std::string y = slurp(path + ".yaml");
  EXPECT_NE(y.find("origin: [-1, 2, 0.0]"), std::string::npos) << y;
  EXPECT_NE(y.find("resolution: 0.05"), std::string::npos);
  EXPECT_NE(y.find("occupied_thresh: 0.65"), std::string::npos);
  std::remove(path.c_str());
  std::remove((path + ".yaml").c_str());
}

TEST(MapExport, NpyHeader) {
  const std::string h = npyHeader("<f4", {3, 4, 60});
  EXPECT_EQ(h.size() % 64, 0u);
  EXPECT_EQ(h.substr(1, 5), "NUMPY");
  EXPECT_EQ(h[6], 1);
  EXPECT_EQ(h[7], 0);
  EXPECT_EQ(static_cast<std::size_t>(static_cast<unsigned char>(h[8])) + 10, h.size());
  EXPECT_NE(h.find("'shape': (3, 4, 60), }"), std::string::npos) << h;
  EXPECT_NE(npyHeader("<f4", {7}).find("'shape': (7,), }"), std::string::npos);
  EXPECT_EQ(h.back(), '\n');
  const std::string path = ::testing::TempDir() + "export_test.npy";
  EXPECT_THROW(writeNpy(path, std::vector<float>(5), {2, 3}), std::invalid_argument);
  writeNpy(path, std::vector<float>{1.5f, -2.0f}, {2});
  const std::string s = slurp(path);
  const std::size_t header = npyHeader("<f4", {2}).size();
  EXPECT_EQ(header % 64, 0u);
  ASSERT_EQ(s.size(), header + 8u);
  float v[2];
  std::memcpy(v, s.data() + header, 8);
  EXPECT_EQ(v[0], 1.5f);
  EXPECT_EQ(v[1], -2.0f);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mapping
}  // namespace aos
