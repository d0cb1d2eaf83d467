// Object maps, Eq. 5.3-5.6, against hand-computed cases.
#include <gtest/gtest.h>

#include "active_object_search/mapping/object_map.h"

namespace aos {
namespace mapping {
namespace {

ObjectMapperOptions opts() {
  ObjectMapperOptions o;
  o.resolution = 0.1;
  o.prior = 0.01;
  o.v_hit = 0.7;
  o.v_miss = 0.005;
  return o;
}

std::vector<float> probs(int cls, float p) {
  std::vector<float> v(kObjectClasses, 0.0f);
  if (cls >= 0) v[cls] = p;
  return v;
}

TEST(ObjectMap, SampleModelIsEq55) {
  // 0.7 * 0.8 + 0.005 * 0.2 = 0.561
  EXPECT_NEAR(objectSampleModel(0.8, 0.7, 0.005), 0.561, 1e-12);
  EXPECT_NEAR(objectSampleModel(0.0, 0.7, 0.005), 0.005, 1e-12);
}

TEST(ObjectMap, UpdateIsEq53WithEq54) {
  // from the prior the posterior is the inverse sensor model itself
  EXPECT_NEAR(objectMapUpdate(0.01, 0.561, 0.01), 0.561, 1e-12);
  // then a miss: 0.005 * 0.561 / 0.01 = 0.2805; 0.995 * 0.439 / 0.99 = 0.441217...
  // 0.2805 / (0.2805 + 0.441217) = 0.388656
  EXPECT_NEAR(objectMapUpdate(0.561, 0.005, 0.01), 0.3886564, 1e-6);
  // ism equal to the prior changes nothing (a cell without samples)
  EXPECT_NEAR(objectMapUpdate(0.3, 0.01, 0.01), 0.3, 1e-12);
  EXPECT_NEAR(objectProbability(0.561, 0.7), 0.3927, 1e-12);  // Eq. 5.6
}

TEST(ObjectMapper, OneCellHitThenMissed) {
  ObjectMapper m(opts());
  ObjectSamples s;
  // two samples in voxel (12, 3, 7): the larger probability counts (max of Eq. 5.5)
  s.positions = {{1.23, 0.31, 0.75}, {1.27, 0.38, 0.71}};
  s.probabilities = probs(5, 0.8f);
  const std::vector<float> low = probs(5, 0.3f);
  s.probabilities.insert(s.probabilities.end(), low.begin(), low.end());
  EXPECT_EQ(m.updateMaps(s), 1u);
  const VoxelKey k{12, 3, 7};
  EXPECT_NEAR(m.map(5).value(k), 0.561, 1e-6);
  // every other class saw V_miss: 0.005 * 0.01 / 0.01 / (0.005 + 0.995) = 0.005
  EXPECT_NEAR(m.map(0).value(k), 0.005, 1e-7);
  EXPECT_TRUE(m.map(0).touched(k));
  // untouched cells keep the prior and are not stored
  EXPECT_NEAR(m.map(5).value({0, 0, 0}), 0.01, 1e-12);
  EXPECT_FALSE(m.map(5).touched({12, 3, 8}));
  EXPECT_EQ(m.touchedCells(), static_cast<std::size_t>(kObjectClasses));
  // an all-zero sample in the same cell: negative evidence
  ObjectSamples miss;
  miss.positions = {{1.25, 0.35, 0.72}};
  miss.probabilities = probs(-1, 0.0f);
  EXPECT_EQ(m.updateMaps(miss), 1u);
  EXPECT_NEAR(m.map(5).value(k), 0.3886564, 1e-6);
}

TEST(ObjectMapper, NegativeVoxelCoordinatesRoundTrip) {
  ObjectMapper m(opts());
  ObjectSamples s;
  s.positions = {{-0.05, -1.21, 0.15}};
  s.probabilities = probs(2, 1.0f);
  m.updateMaps(s);
  int n = 0;
  m.map(2).forEach([&](const VoxelKey& k, double v) {
    ++n;
    EXPECT_EQ(k.x, -1);
    EXPECT_EQ(k.y, -13);
    EXPECT_EQ(k.z, 1);
    EXPECT_NEAR(v, 0.7, 1e-6);
  });
  EXPECT_EQ(n, 1);
}

TEST(ObjectMapper, WrongProbabilityCountThrows) {
  ObjectMapper m(opts());
  ObjectSamples s;
  s.positions = {{0, 0, 0}};
  s.probabilities = std::vector<float>(60, 0.0f);
  EXPECT_THROW(m.updateMaps(s), std::invalid_argument);
}

TEST(ObjectMapper, CopiesShareUntilWritten) {
  ObjectMapper a(opts());
  ObjectSamples s;
  s.positions = {{0.05, 0.05, 0.05}};
  s.probabilities = probs(1, 1.0f);
  a.updateMaps(s);
  ObjectMapper b = a;
  EXPECT_TRUE(b.sharesMapWith(a, 1));
  s.positions = {{0.15, 0.05, 0.05}};  // same 4x4x4 block
  b.updateMaps(s);
  EXPECT_FALSE(b.sharesMapWith(a, 1));
  EXPECT_NEAR(a.map(1).value({1, 0, 0}), 0.01, 1e-12);  // a unchanged
  EXPECT_NEAR(b.map(1).value({1, 0, 0}), 0.7, 1e-6);
  EXPECT_NEAR(b.map(1).value({0, 0, 0}), 0.7, 1e-6);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
