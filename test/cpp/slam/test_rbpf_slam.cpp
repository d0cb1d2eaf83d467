#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "active_object_search/slam/rbpf_slam.h"
#include "active_object_search/slam/resampling.h"
#include "active_object_search/slam/slam_options.h"
#include "synthetic_room.h"

using namespace aos::slam;
using aos::slam::testing::Room;
using aos::slam::testing::castScan;

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_NEAR(effectiveSampleSize({0.25, 0.25, 0.25, 0.25}), 4.0, 1e-12);
  EXPECT_NEAR(effectiveSampleSize({1.0, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(effectiveSampleSize({0.5, 0.25, 0.25}), 1.0 / 0.375, 1e-12);
}

TEST(Resampling, LogWeightsAreSmoothedByOgainTimesN) {
  // N = 2, ogain = 3: gain 1/6; a log-weight gap of 6 ln 2 halves the weight.
  const auto w = normalizeLogWeights({0.0, -6.0 * std::log(2.0)}, 3.0);
  EXPECT_NEAR(w[0], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(w[1], 1.0 / 3.0, 1e-12);
}

TEST(Resampling, SystematicDrawsFloorOrCeilOfNw) {
  std::mt19937_64 rng(3);
  const std::vector<double> w = {0.5, 0.3, 0.15, 0.05};
  for (int trial = 0; trial < 50; ++trial) {
    const auto idx = systematicResample(w, rng);
    ASSERT_EQ(idx.size(), 4u);
    int count[4] = {0, 0, 0, 0};
    for (auto i : idx) ++count[i];
    EXPECT_EQ(count[0], 2);  // N w = 2 exactly
    EXPECT_TRUE(count[1] == 1 || count[1] == 2);
    EXPECT_LE(count[2], 1);
    EXPECT_LE(count[3], 1);
  }
  EXPECT_THROW(systematicResample({0.0, 0.0}, rng), std::invalid_argument);
}

namespace {
SlamOptions smallOptions(int particles) {
  SlamOptions o;
  o.particles = particles;
  o.linear_update = 0.2;
  o.angular_update = 0.2;
  o.seed = 11;
  return o;
}
}  // namespace

TEST(RbpfSlam, OnlyProcessesAfterEnoughMotion) {
  Room room{-4, -3, 4, 3};
  RbpfSlam slam(smallOptions(3));
  EXPECT_TRUE(slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 0.0));  // first scan
  EXPECT_FALSE(slam.addScan(castScan(room, {0.1, 0, 0}), {0.1, 0, 0}, 0.1));
  EXPECT_TRUE(slam.addScan(castScan(room, {0.2, 0, 0}), {0.2, 0, 0}, 0.2));  // 0.2 m in all
  EXPECT_FALSE(slam.addScan(castScan(room, {0.2, 0, 0}), {0.2, 0, 0}, 0.3));
  EXPECT_EQ(slam.processedScans(), 2u);
  // The first scan is mapped once and shared by every particle.
  RbpfSlam fresh(smallOptions(3));
  fresh.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 0.0);
  EXPECT_TRUE(fresh.grid(0).sharesTileWith(fresh.grid(2), 0, 0));
  EXPECT_EQ(fresh.trajectory(1).size(), 1u);
  EXPECT_EQ(fresh.trajectory(1)[0], fresh.trajectory(0)[0]);  // one shared node
}

TEST(RbpfSlam, TemporalUpdateProcessesWithoutMotion) {
  Room room{-4, -3, 4, 3};
  SlamOptions o = smallOptions(2);
  o.temporal_update = 1.0;
  RbpfSlam slam(o);
  slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 10.0);
  EXPECT_FALSE(slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 10.5));
  EXPECT_TRUE(slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 11.2));
}

TEST(RbpfSlam, CorrectsBiasedOdometryInASyntheticRoom) {
  Room room{-5, -4, 5, 4};
  room.pillar = true;
  room.px0 = 1.0; room.py0 = -0.5; room.px1 = 1.8; room.py1 = 0.6;
  // Drive along x; odometry over-reads the distance by 10 % and drifts in heading.
  Pose2 truth{-3.0, -1.5, 0.0}, odom = truth;
  RbpfSlam slam(smallOptions(10), truth);  // the map frame is the room frame
  std::vector<Pose2> truths, odoms;
  for (int i = 0; i <= 50; ++i) {
    slam.addScan(castScan(room, truth), odom, 0.1 * i, i);
    truths.push_back(truth);
    odoms.push_back(odom);
    truth = compose(truth, {0.08, 0.0, 0.01});
    odom = compose(odom, {0.088, 0.0, 0.012});
  }
  // Between processed scans the particles only follow the (noisy) motion model, so compare
  // the best particle's last processed pose with the truth at that scan.
  const auto path = slam.trajectory(slam.bestParticleIndex());
  ASSERT_GE(path.size(), 10u);
  const TrajectoryNode* last = path.back();
  ASSERT_GE(last->scan_index, 45);
  const Pose2& t_last = truths[static_cast<std::size_t>(last->scan_index)];
  const Pose2& o_last = odoms[static_cast<std::size_t>(last->scan_index)];
  const double odom_err = std::hypot(o_last.x - t_last.x, o_last.y - t_last.y);
  const double slam_err = std::hypot(last->pose.x - t_last.x, last->pose.y - t_last.y);
  EXPECT_GT(odom_err, 0.35);
  EXPECT_LT(slam_err, 0.06);
  EXPECT_NEAR(wrapAngle(last->pose.theta - t_last.theta), 0.0, 0.02);
  EXPECT_GT(std::fabs(wrapAngle(o_last.theta - t_last.theta)), 0.08);
  // mapToOdom maps the odometry pose onto the particle pose.
  const Pose2 est = slam.particle(slam.bestParticleIndex()).pose;
  const Pose2 mo = compose(slam.mapToOdom(slam.bestParticleIndex()), slam.lastOdometry());
  EXPECT_NEAR(mo.x, est.x, 1e-9);
  EXPECT_NEAR(mo.y, est.y, 1e-9);
  EXPECT_NEAR(mo.theta, est.theta, 1e-9);
}

TEST(RbpfSlam, ResamplingBookkeepingDuplicateAndSetPoses) {
  Room room{-4, -3, 4, 3};
  SlamOptions o = smallOptions(6);
  o.resample_threshold = 1.01;  // always resample: Neff <= N
  o.motion = {0.3, 0.3, 0.3, 0.3};
  RbpfSlam slam(o);
  slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 0.0);
  EXPECT_FALSE(slam.resampledLastUpdate());
  slam.addScan(castScan(room, {0.25, 0, 0}), {0.25, 0, 0}, 0.1);
  ASSERT_TRUE(slam.resampledLastUpdate());
  // After this update every particle has a node of its own (made after resampling), so
  // the next update's indices can be checked against the ancestry they claim.
  std::vector<const TrajectoryNode*> old_nodes;
  for (const Particle& p : slam.particles()) old_nodes.push_back(p.node.get());
  ASSERT_EQ(std::set<const TrajectoryNode*>(old_nodes.begin(), old_nodes.end()).size(), 6u);
  slam.addScan(castScan(room, {0.5, 0, 0}), {0.5, 0, 0}, 0.2);
  ASSERT_TRUE(slam.resampledLastUpdate());
  const auto idx = slam.lastResampleIndices();
  ASSERT_EQ(idx.size(), 6u);
  for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_LE(idx[i - 1], idx[i]);
  EXPECT_NEAR(slam.neff(), 6.0, 1e-9);  // weights reset after resampling
  // New particle i descends from old particle idx[i]: its new node's parent is that
  // particle's node, and particles drawn from one parent share it.
  for (std::size_t i = 0; i < idx.size(); ++i) {
    ASSERT_LT(idx[i], old_nodes.size());
    EXPECT_EQ(slam.particle(i).node->parent.get(), old_nodes[idx[i]]) << i;
    EXPECT_EQ(slam.trajectory(i).size(), 3u);
  }

  slam.duplicateParticle(4);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(slam.lastResampleIndices()[i], 4u);
    EXPECT_EQ(slam.particle(i).pose.x, slam.particle(4).pose.x);
    EXPECT_TRUE(slam.grid(i).sharesTileWith(slam.grid(4), 0, 0));
  }
  slam.setAllPoses({1.0, -2.0, 0.5});
  for (const Particle& p : slam.particles()) {
    EXPECT_EQ(p.pose.x, 1.0);
    EXPECT_EQ(p.pose.y, -2.0);
    EXPECT_EQ(p.pose.theta, 0.5);
  }
}

TEST(RbpfSlam, RejectsNonFiniteInput) {
  Room room{-4, -3, 4, 3};
  RbpfSlam slam(smallOptions(2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(slam.addScan(castScan(room, {0, 0, 0}), {nan, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_THROW(slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, nan), std::invalid_argument);
  EXPECT_THROW(slam.addScan(castScan(room, {0, 0, 0}), {2e6, 0, 0}, 0.0), std::invalid_argument);
  EXPECT_FALSE(slam.initialized());  // nothing was taken in
  EXPECT_TRUE(slam.addScan(castScan(room, {0, 0, 0}), {0, 0, 0}, 0.0));
  EXPECT_THROW(slam.setAllPoses({0, nan, 0}), std::invalid_argument);
}

TEST(SlamOptions, SlamGmappingNamesAndErrors) {
  SlamOptions o;
  EXPECT_EQ(getSlamOption(o, "particles"), 30.0);
  EXPECT_EQ(getSlamOption(o, "srt"), 0.2);
  EXPECT_EQ(getSlamOption(o, "resampleThreshold"), 0.5);
  setSlamOption(&o, "lstep", 0.02);
  setSlamOption(&o, "kernelSize", 2);
  EXPECT_EQ(o.matcher.lstep, 0.02);
  EXPECT_EQ(o.matcher.kernel_size, 2);
  EXPECT_THROW(setSlamOption(&o, "kernelSize", 1.5), std::invalid_argument);
  EXPECT_THROW(setSlamOption(&o, "particles", 1e10), std::invalid_argument);  // > INT_MAX
  EXPECT_THROW(setSlamOption(&o, "lskip", -3e9), std::invalid_argument);
  EXPECT_EQ(o.particles, 30);
  EXPECT_THROW(setSlamOption(&o, "no_such", 1.0), std::invalid_argument);
  // The two matcher switches (this package's names) take 0 or 1 only.
  setSlamOption(&o, "freeCellTest", 0);
  setSlamOption(&o, "matchAnyHit", 1);
  EXPECT_FALSE(o.matcher.free_cell_test);
  EXPECT_TRUE(o.matcher.match_any_hit);
  EXPECT_EQ(getSlamOption(o, "freeCellTest"), 0.0);
  EXPECT_EQ(getSlamOption(o, "matchAnyHit"), 1.0);
  EXPECT_THROW(setSlamOption(&o, "matchAnyHit", 2), std::invalid_argument);
  EXPECT_THROW(setSlamOption(&o, "freeCellTest", 0.5), std::invalid_argument);
  SlamOptions bad;
  bad.particles = 0;
  EXPECT_THROW(RbpfSlam{bad}, std::invalid_argument);
}
