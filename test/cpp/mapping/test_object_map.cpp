// Object maps, Eq. 5.3-5.6, against hand-computed cases.
#include <gtest/gtest.h>

#include <limits>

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

TEST(ObjectMap, DetectionRangeWeight) {
  // a small class' range (the spoon's until 2026-12-16): 1 up to 0.6 m, 0 from 1.4 m
  EXPECT_DOUBLE_EQ(detectionRangeWeight(0.0, 0.6, 1.4), 1.0);
  EXPECT_DOUBLE_EQ(detectionRangeWeight(0.6, 0.6, 1.4), 1.0);
  EXPECT_NEAR(detectionRangeWeight(0.8, 0.6, 1.4), 0.75, 1e-12);  // (1.4 - 0.8) / 0.8
  EXPECT_NEAR(detectionRangeWeight(1.0, 0.6, 1.4), 0.5, 1e-12);
  EXPECT_NEAR(detectionRangeWeight(1.3, 0.6, 1.4), 0.125, 1e-12);
  EXPECT_DOUBLE_EQ(detectionRangeWeight(1.4, 0.6, 1.4), 0.0);
  EXPECT_DOUBLE_EQ(detectionRangeWeight(3.0, 0.6, 1.4), 0.0);
  // near == far: a step at near (the shipped default, the camera's 3.5 m)
  EXPECT_DOUBLE_EQ(detectionRangeWeight(3.5, 3.5, 3.5), 1.0);
  EXPECT_DOUBLE_EQ(detectionRangeWeight(3.51, 3.5, 3.5), 0.0);
  // the options' default, +infinity: every distance counts fully
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(detectionRangeWeight(1e6, inf, inf), 1.0);
}

constexpr int kSpoon = 25;  // object id of spoon (data/coco_classes.txt)

ObjectMapperOptions spoonRange() {
  ObjectMapperOptions o = opts();
  o.detection_near[kSpoon] = 0.6;
  o.detection_far[kSpoon] = 1.4;
  return o;
}

ObjectSamples one(const Point3& p, const std::vector<float>& probabilities, float range) {
  ObjectSamples s;
  s.positions = {p};
  s.probabilities = probabilities;
  s.ranges = {range};
  return s;
}

TEST(ObjectMapper, MissBeyondFarLeavesThePrior) {
  ObjectMapper m(spoonRange());
  const VoxelKey k{12, 3, 7};
  EXPECT_EQ(m.updateMaps(one({1.25, 0.35, 0.75}, probs(-1, 0.0f), 2.0f)), 1u);
  // w = 0: ISM = prior + 0 * (0.005 - 0.01) = 0.01, Eq. 5.3 leaves the prior
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.01, 1e-9);
  // a class without a range (default +infinity) takes the full miss: 0.005
  EXPECT_NEAR(m.map(0).value(k), 0.005, 1e-7);
}

TEST(ObjectMapper, MissBetweenNearAndFarIsAttenuated) {
  ObjectMapper m(spoonRange());
  const VoxelKey k{12, 3, 7};
  // a sure spoon detection first, 2 m away (beyond far): positive evidence is untouched,
  // ISM = 0.7 * 0.8 + 0.005 * 0.2 = 0.561, from the prior the posterior is 0.561
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(kSpoon, 0.8f), 2.0f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.561, 1e-6);
  // then a miss at 1.0 m: w = (1.4 - 1.0) / 0.8 = 0.5, ISM = 0.01 + 0.5 (0.005 - 0.01) =
  // 0.0075; Eq. 5.3: 0.0075 * 0.561 / 0.01 = 0.42075, 0.9925 * 0.439 / 0.99 = 0.4401086,
  // 0.42075 / (0.42075 + 0.4401086) = 0.4887562
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(-1, 0.0f), 1.0f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.4887562, 1e-6);
}

TEST(ObjectMapper, MissInsideNearIsTheThesisMiss) {
  ObjectMapper m(spoonRange());
  const VoxelKey k{12, 3, 7};
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(kSpoon, 0.8f), 0.5f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.561, 1e-6);
  // w = 1: ISM V_miss = 0.005, the unattenuated 0.561 -> 0.3886564 of OneCellHitThenMissed
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(-1, 0.0f), 0.5f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.3886564, 1e-6);
}

TEST(ObjectMapper, DetectionBeyondFarStillCounts) {
  ObjectMapper m(spoonRange());
  const VoxelKey k{12, 3, 7};
  // p = 0.5 at 3 m: ISM 0.7 * 0.5 + 0.005 * 0.5 = 0.3525 > prior, not attenuated; from the
  // prior the posterior is the ISM
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(kSpoon, 0.5f), 3.0f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.3525, 1e-6);
  // a second one: 0.3525 * 0.3525 / 0.01 = 12.425625, 0.6475 * 0.6475 / 0.99 = 0.4234912,
  // 12.425625 / (12.425625 + 0.4234912) = 0.9670412
  m.updateMaps(one({1.25, 0.35, 0.75}, probs(kSpoon, 0.5f), 3.0f));
  EXPECT_NEAR(m.map(kSpoon).value(k), 0.9670412, 1e-6);
}

TEST(ObjectMapper, CellTakesTheLargestAttenuatedTerm) {
  ObjectMapper m(spoonRange());
  // two misses in one voxel, 0.5 m (ISM 0.005) and 1.3 m (w = 0.125: 0.01 - 0.125 * 0.005 =
  // 0.009375): the maximum, 0.009375, counts; from the prior that is the posterior
  ObjectSamples s;
  s.positions = {{1.21, 0.31, 0.71}, {1.29, 0.39, 0.79}};
  s.probabilities = probs(-1, 0.0f);
  const std::vector<float> zero = probs(-1, 0.0f);
  s.probabilities.insert(s.probabilities.end(), zero.begin(), zero.end());
  s.ranges = {0.5f, 1.3f};
  EXPECT_EQ(m.updateMaps(s), 1u);
  EXPECT_NEAR(m.map(kSpoon).value({12, 3, 7}), 0.009375, 1e-7);
}

TEST(ObjectMapper, BadRangesThrow) {
  ObjectMapper m(spoonRange());
  ObjectSamples s = one({0, 0, 0}, probs(-1, 0.0f), 1.0f);
  s.ranges = {1.0f, 2.0f};  // two ranges for one sample
  EXPECT_THROW(m.updateMaps(s), std::invalid_argument);
  s.ranges = {-1.0f};
  EXPECT_THROW(m.updateMaps(s), std::invalid_argument);
  s.ranges = {std::numeric_limits<float>::quiet_NaN()};
  EXPECT_THROW(m.updateMaps(s), std::invalid_argument);
  ObjectMapperOptions o = spoonRange();
  o.detection_far[kSpoon] = 0.5;  // below near
  EXPECT_THROW(ObjectMapper{o}, std::invalid_argument);
  o = spoonRange();
  o.detection_near[kSpoon] = -0.1;
  EXPECT_THROW(ObjectMapper{o}, std::invalid_argument);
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
