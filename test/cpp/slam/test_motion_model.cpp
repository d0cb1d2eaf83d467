#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "active_object_search/slam/motion_model.h"

using namespace aos::slam;

TEST(Pose2, ComposeAndRelativeAreInverse) {
  const Pose2 a{1.0, 2.0, M_PI / 2};
  const Pose2 b{0.5, 0.0, 0.1};
  const Pose2 c = compose(a, b);  // 0.5 m along a's heading (+y)
  EXPECT_NEAR(c.x, 1.0, 1e-12);
  EXPECT_NEAR(c.y, 2.5, 1e-12);
  EXPECT_NEAR(c.theta, M_PI / 2 + 0.1, 1e-12);
  const Pose2 r = relative(a, c);
  EXPECT_NEAR(r.x, 0.5, 1e-12);
  EXPECT_NEAR(r.y, 0.0, 1e-12);
  EXPECT_NEAR(r.theta, 0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
}

TEST(MotionModel, NoiseStdFollowsTheFourParameters) {
  MotionModelOptions o;
  o.srr = 0.1; o.srt = 0.2; o.str = 0.3; o.stt = 0.4;
  const Pose2 sd = motionNoiseStd(o, {0.3, -0.4, -0.5});
  // x: 0.1*0.3 + 0.3*0.5 + 0.03*0.4 = 0.192; y: 0.1*0.4 + 0.15 + 0.03*0.3 = 0.199
  // theta: 0.4*0.5 + 0.2*0.5 (|d| = 0.5) = 0.3
  EXPECT_NEAR(sd.x, 0.192, 1e-12);
  EXPECT_NEAR(sd.y, 0.199, 1e-12);
  EXPECT_NEAR(sd.theta, 0.3, 1e-12);
}

TEST(MotionModel, ZeroNoiseAppliesTheOdometryStepInTheParticleFrame) {
  MotionModelOptions o{0, 0, 0, 0};
  std::mt19937_64 rng(1);
  // Odometry moved 1 m forward while its heading was 0; the particle heads +y.
  const Pose2 p = sampleMotion(o, {2, 3, M_PI / 2}, {5, 5, 0}, {6, 5, 0}, rng);
  EXPECT_NEAR(p.x, 2.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
}

TEST(MotionModel, SampleSpreadMatchesTheModel) {
  MotionModelOptions o;  // slam_gmapping defaults
  std::mt19937_64 rng(7);
  // Odometry heading -90 deg moves 1 m forward (to -y) and turns 0.2 rad: in its own old
  // frame the step is (1, 0, 0.2).
  const Pose2 odom_old{3.0, -1.0, -M_PI / 2}, odom_new{3.0, -2.0, -M_PI / 2 + 0.2};
  // sigma_x = 0.1 + 0.1*0.2 = 0.12, sigma_y = 0.02 + 0.03 = 0.05, sigma_t = 0.04 + 0.2 = 0.24
  // along / across the step. The particle at (1, 2) heads +y (90 deg), so its new pose is
  // (1 - (0 + n_y), 2 + (1 + n_x), 90 deg + 0.2 + n_t): mean (1, 3, pi/2 + 0.2), spread
  // 0.05 in world x, 0.12 in world y, 0.24 in theta.
  const int n = 40000;
  double sx = 0, sy = 0, st = 0, sxx = 0, syy = 0, stt = 0;
  for (int i = 0; i < n; ++i) {
    const Pose2 p = sampleMotion(o, {1.0, 2.0, M_PI / 2}, odom_old, odom_new, rng);
    sx += p.x; sy += p.y; st += p.theta;
    sxx += p.x * p.x; syy += p.y * p.y; stt += p.theta * p.theta;
  }
  const double mx = sx / n, my = sy / n, mt = st / n;
  EXPECT_NEAR(mx, 1.0, 0.002);
  EXPECT_NEAR(my, 3.0, 0.004);
  EXPECT_NEAR(mt, M_PI / 2 + 0.2, 0.008);
  EXPECT_NEAR(std::sqrt(sxx / n - mx * mx), 0.05, 0.0015);
  EXPECT_NEAR(std::sqrt(syy / n - my * my), 0.12, 0.003);
  EXPECT_NEAR(std::sqrt(stt / n - mt * mt), 0.24, 0.006);
}
