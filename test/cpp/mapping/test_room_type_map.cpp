// Room-type map, Eq. 5.7-5.9 and the cap of 7.2.2, against hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "active_object_search/mapping/room_type_map.h"

namespace aos {
namespace mapping {
namespace {

TEST(RoomTypeMap, TwoTypeMatrixEq59AndUpdates) {
  RoomTypeSensorModel m;
  m.names = {"kitchen", "living_room"};
  m.p = {0.7, 0.3, 0.3, 0.7};
  // Eq. 5.9: 0.9 * 0.7 + 0.1 * 0.3 = 0.66, 0.9 * 0.3 + 0.1 * 0.7 = 0.34
  const std::vector<double> ism = roomTypeInverseSensorModel({0.9, 0.1}, m);
  ASSERT_EQ(ism.size(), 2u);
  EXPECT_NEAR(ism[0], 0.66, 1e-12);
  EXPECT_NEAR(ism[1], 0.34, 1e-12);
  float p[2] = {0.5f, 0.5f};
  roomTypeUpdate(p, ism.data(), 2, 0.5);  // Eq. 5.7 from the prior: the ism itself
  EXPECT_NEAR(p[0], 0.66, 1e-6);
  roomTypeUpdate(p, ism.data(), 2, 0.5);  // 0.66^2 / (0.66^2 + 0.34^2) = 0.790276
  EXPECT_NEAR(p[0], 0.7902758, 1e-6);
  EXPECT_NEAR(p[0] + p[1], 1.0, 1e-6);
  applySaturationCap(p, 2, 0.8);  // below the cap: unchanged
  EXPECT_NEAR(p[0], 0.7902758, 1e-6);
  roomTypeUpdate(p, ism.data(), 2, 0.5);  // 0.66^3 / (0.66^3 + 0.34^3) = 0.879731
  EXPECT_NEAR(p[0], 0.8797307, 1e-6);
  applySaturationCap(p, 2, 0.8);
  EXPECT_NEAR(p[0], 0.8, 1e-6);
  EXPECT_NEAR(p[1], 0.2, 1e-6);
}

TEST(RoomTypeMap, CapKeepsTheOthersProportions) {
  float p[3] = {0.06f, 0.9f, 0.04f};
  applySaturationCap(p, 3, 0.8);
  EXPECT_NEAR(p[1], 0.8, 1e-6);
  EXPECT_NEAR(p[0], 0.12, 1e-6);  // 0.06 / 0.1 * 0.2
  EXPECT_NEAR(p[2], 0.08, 1e-6);
}

TEST(RoomTypeMap, ViewConeCells) {
  // camera at the origin looking along +x, 80 deg cone, 1 m, 0.5 m cells: centres
  // (0.75, +-0.25) are 0.79 m away at +-18.4 deg; (0.25, +-0.25) lie at 45 deg (outside),
  // (0.75, +-0.75) 1.06 m away (outside)
  auto cells = viewConeCells(0.0, 0.0, 0.0, 80.0 * M_PI / 180.0, 1.0, 0.5);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0], std::make_pair(1, -1));
  EXPECT_EQ(cells[1], std::make_pair(1, 0));
  // looking along -y: the cone turns with the heading
  cells = viewConeCells(0.0, 0.0, -M_PI / 2, 80.0 * M_PI / 180.0, 1.0, 0.5);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0], std::make_pair(-1, -2));
  EXPECT_EQ(cells[1], std::make_pair(0, -2));
}

std::shared_ptr<const RoomTypeSensorModel> shipped() {
  return std::make_shared<RoomTypeSensorModel>(
      loadRoomTypeSensorModel(std::string(AOS_SOURCE_DIR) + "/data/kb/room_type_sensor_model.csv"));
}

TEST(RoomTypeMap, ShippedMatrixLoads) {
  const auto m = shipped();
  ASSERT_EQ(m->size(), kRoomTypes);
  EXPECT_EQ(m->names.front(), "art_gallery");
  EXPECT_EQ(m->names.back(), "waiting_room");
  for (int r = 0; r < kRoomTypes; ++r) {
    EXPECT_NEAR(m->p[r * kRoomTypes + r], 0.4, 1e-9);  // config/mapping.yaml v_eq
    double sum = 0;
    for (int c = 0; c < kRoomTypes; ++c) sum += m->p[r * kRoomTypes + c];
    EXPECT_NEAR(sum, 1.0, 1e-4);
  }
}

TEST(RoomTypeMap, BadMatrixFileNamesItself) {
  const std::string path = ::testing::TempDir() + "bad_sensor_model.csv";
  {
    std::ofstream f(path);
    f << "image_room_type,a,b\na,0.7,0.3\n";
  }
  try {
    loadRoomTypeSensorModel(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(loadRoomTypeSensorModel(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

TEST(RoomTypeMapper, OneImageGivesTheMatrixRow) {
  const auto m = shipped();
  RoomTypeMapperOptions o;
  o.resolution = 0.5;
  o.view_range = 1.0;
  o.hfov = 80.0 * M_PI / 180.0;
  RoomTypeMapper mapper(o, m);
  std::vector<double> img(kRoomTypes, 0.0);
  const int kitchen = 38;
  ASSERT_EQ(m->names[kitchen], "kitchen");
  img[kitchen] = 1.0;
  EXPECT_EQ(mapper.updateMaps(img, {0.0, 0.0, 0.0}), 2u);
  // from the uniform prior, one update gives Eq. 5.9 = the kitchen row of the matrix
  const std::vector<float> d = mapper.distribution(1, 0);
  for (int c = 0; c < kRoomTypes; ++c) EXPECT_NEAR(d[c], m->p[kitchen * kRoomTypes + c], 1e-6);
  EXPECT_EQ(mapper.seenCount(1, 0), 1);
  EXPECT_EQ(mapper.seenCount(0, 0), 0);
  EXPECT_NEAR(mapper.distribution(0, 0)[kitchen], 1.0 / 60.0, 1e-7);
  // a copy shares the tile until it writes
  RoomTypeMapper copy = mapper;
  EXPECT_TRUE(copy.sharesTileWith(mapper, 1, 0));
  copy.updateMaps(img, {0.0, 0.0, 0.0});
  EXPECT_FALSE(copy.sharesTileWith(mapper, 1, 0));
  EXPECT_EQ(mapper.seenCount(1, 0), 1);
  EXPECT_EQ(copy.seenCount(1, 0), 2);
  // repeated kitchen images saturate at the cap
  for (int i = 0; i < 20; ++i) copy.updateMaps(img, {0.0, 0.0, 0.0});
  EXPECT_NEAR(copy.distribution(1, 0)[kitchen], 0.8, 1e-6);
}

TEST(RoomTypeMapper, NegativeCellsNextToTheOrigin) {
  // every cell of this cone lies in tile (-1, -1), whose packed key is all ones
  RoomTypeMapperOptions o;
  o.view_range = 0.3;
  RoomTypeMapper mapper(o, shipped());
  std::vector<double> img(kRoomTypes, 0.0);
  img[38] = 1.0;
  EXPECT_GT(mapper.updateMaps(img, {-0.5, -0.5, 0.0}), 10u);
  // cell (-8, -10): centre (-0.375, -0.475), 0.127 m ahead at 11 deg; one sure image
  // from the uniform prior gives the sensor model's row: V_eq = 0.4 for the type shown
  EXPECT_EQ(mapper.seenCount(-8, -10), 1);
  EXPECT_NEAR(mapper.distribution(-8, -10)[38], 0.4, 1e-6);
  EXPECT_EQ(mapper.seenCount(-12, -10), 0);  // behind the camera
}

TEST(RoomTypeMapper, VEqMustMatchTheMatrix) {
  RoomTypeMapperOptions o;
  o.v_eq = 0.5;
  try {
    RoomTypeMapper mapper(o, shipped());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_eq"), std::string::npos);
  }
}

}  // namespace
}  // namespace mapping
}  // namespace aos
