// Odometry jumps (issue 17): a step between two scans the robot cannot drive is replaced by
// the previous velocity, so the corrected odometry stays continuous. The figures are worked
// out by hand for J = (0.3 m, 0.1 m, 10 deg) applied on the left of the odometry (what
// fault_injector's odom_jump does): cos 10 deg = 0.98480775, sin 10 deg = 0.17364818.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "active_object_search/mapping/odometry_guard.h"

namespace aos {
namespace mapping {
namespace {

using slam::Pose2;

const Pose2 kJump{0.3, 0.1, 10.0 * M_PI / 180.0};

// a robot driving along x at 0.3 m/s, scans every 0.1 s; from scan 10 (1.0 s) on the
// odometry reads J (+) truth
Pose2 truth(int i) { return {0.03 * i, 0.0, 0.0}; }
Pose2 raw(int i) { return i < 10 ? truth(i) : slam::compose(kJump, truth(i)); }

TEST(OdometryGuard, AJumpAtConstantVelocityIsTakenOutExactly) {
  OdometryGuard g;
  for (int i = 0; i < 10; ++i) {
    bool jumped = true;
    const Pose2 c = g.scan(0.1 * i, raw(i), &jumped);
    EXPECT_FALSE(jumped) << i;
    EXPECT_NEAR(c.x, 0.03 * i, 1e-12);
  }
  // the step 9 -> 10 reads (0.325442, 0.152094): 0.359 m in 0.1 s, above 0.8 * 0.1 + 0.05
  EXPECT_NEAR(raw(10).x, 0.59544233, 1e-8);
  EXPECT_NEAR(raw(10).y, 0.15209445, 1e-8);
  bool jumped = false;
  Pose2 c = g.scan(1.0, raw(10), &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_EQ(g.jumps(), 1u);
  // the previous velocity (0.3 m/s along x) gives the step: the corrected pose is the truth
  EXPECT_NEAR(c.x, 0.30, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
  EXPECT_NEAR(c.theta, 0.0, 1e-12);
  // C = J^-1 = (-c 0.3 - s 0.1, s 0.3 - c 0.1, -10 deg)
  EXPECT_NEAR(g.correction().x, -0.31280714, 1e-8);
  EXPECT_NEAR(g.correction().y, -0.04638632, 1e-8);
  EXPECT_NEAR(g.correction().theta, -kJump.theta, 1e-12);
  for (int i = 11; i <= 15; ++i) {
    c = g.scan(0.1 * i, raw(i), &jumped);
    EXPECT_FALSE(jumped) << i;
  }
  EXPECT_NEAR(c.x, 0.45, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
  EXPECT_EQ(g.jumps(), 1u);
}

TEST(OdometryGuard, MessagesInAJumpsWindowHaveNoOdometry) {
  OdometryGuard g;
  for (int i = 0; i <= 12; ++i) g.scan(0.1 * i, raw(i));
  // between scan 9 (0.9 s) and scan 10 (1.0 s), the one that found the jump: which side
  // of it the message's odometry reading lies on is unknown
  EXPECT_FALSE(g.at(0.95, slam::compose(kJump, Pose2{0.285, 0, 0})));
  // before the window: no correction (C = identity)
  const std::optional<Pose2> before = g.at(0.85, Pose2{0.255, 0, 0});
  ASSERT_TRUE(before);
  EXPECT_NEAR(before->x, 0.255, 1e-12);
  EXPECT_NEAR(before->y, 0.0, 1e-12);
  // from scan 10 on: J^-1 (+) raw, the truth
  const std::optional<Pose2> after = g.at(1.05, slam::compose(kJump, Pose2{0.315, 0, 0}));
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->x, 0.315, 1e-12);
  EXPECT_NEAR(after->y, 0.0, 1e-12);
  EXPECT_NEAR(after->theta, 0.0, 1e-12);
  // after the latest scan (1.2 s), the odometry jumped again: the next scan will take it
  const Pose2 twice = slam::compose(kJump, slam::compose(kJump, Pose2{0.366, 0, 0}));
  EXPECT_FALSE(g.at(1.22, twice));
  // a plausible reading after the latest scan: 0.006 m in 0.02 s
  const std::optional<Pose2> next = g.at(1.22, slam::compose(kJump, Pose2{0.366, 0, 0}));
  ASSERT_TRUE(next);
  EXPECT_NEAR(next->x, 0.366, 1e-12);
}

TEST(OdometryGuard, TurnsAndDrivesTheRobotCanMakePass) {
  OdometryGuard g;  // 0.8 m/s, 3.5 rad/s, margins 0.05 m, 0.05 rad
  bool jumped = false;
  double theta = 0.0;
  // a turn on the spot at 3.1 rad/s (the Kobuki turns at up to pi; the mapping recorder's
  // pure pursuit at up to 2.3): 0.31 <= 0.35 + 0.05
  for (int i = 0; i <= 20; ++i) {
    theta = slam::wrapAngle(0.31 * i);
    g.scan(0.1 * i, Pose2{0, 0, theta}, &jumped);
    EXPECT_FALSE(jumped) << i;
  }
  // 40 deg at once (0.698 rad > 0.40) is a jump, taken as the turn rate before: 0.31
  const Pose2 c = g.scan(2.1, Pose2{0, 0, slam::wrapAngle(theta + 0.698)}, &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_NEAR(c.theta, slam::wrapAngle(theta + 0.31), 1e-9);
  // a turn rate learnt above the limit is clamped to it: 0.39 rad in 0.1 s (3.9 rad/s,
  // inside the margin), then 40 deg in the next 0.1 s: taken as 3.5 rad/s x 0.1 s
  OdometryGuard k;
  k.scan(0.0, Pose2{});
  k.scan(0.1, Pose2{0, 0, 0.39}, &jumped);
  EXPECT_FALSE(jumped);
  const Pose2 kc = k.scan(0.2, Pose2{0, 0, 0.39 + 0.698}, &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_NEAR(kc.theta, 0.39 + 0.35, 1e-9);
  // 0.12 m in 0.1 s (1.2 m/s, within 0.8 * 0.1 + 0.05 = 0.13) after a silence of 2 s: 1.0 m
  OdometryGuard h;
  h.scan(0.0, Pose2{});
  h.scan(0.1, Pose2{0.12, 0, 0}, &jumped);
  EXPECT_FALSE(jumped);
  h.scan(2.1, Pose2{1.12, 0, 0}, &jumped);  // 1.0 m in 2 s: within 1.65 m
  EXPECT_FALSE(jumped);
  h.scan(2.2, Pose2{1.26, 0, 0}, &jumped);  // 0.14 m in 0.1 s: beyond 0.13
  EXPECT_TRUE(jumped);
}

// 120 scans at v [m/s] and w [rad/s], every 0.1 s +- 20 ms with every 7th 1 ms after the
// one before (as the gap sampling can make them): each comes back unchanged, no jump
void driveJittered(OdometryGuard* g, double v, double w, Pose2* pose, double* t) {
  const double jitter[] = {0.02, -0.02, 0.0, 0.015, -0.01, 0.001};
  for (int i = 0; i < 120; ++i) {
    const double dt = i % 7 == 6 ? 0.001 : 0.1 + jitter[i % 6];
    *t += dt;
    *pose = slam::compose(*pose, Pose2{v * dt, 0.0, w * dt});
    bool jumped = true;
    const Pose2 c = g->scan(*t, *pose, &jumped);
    ASSERT_FALSE(jumped) << i;
    EXPECT_NEAR(c.x, pose->x, 1e-12);
    EXPECT_NEAR(c.y, pose->y, 1e-12);
  }
}

TEST(OdometryGuard, DrivingAtTheNavigationLimitsWithJitteredStampsIsNoJump) {
  // 0.4 m/s and 0.5 rad/s (navigation.yaml's max_vel_x, max_vel_theta), scans every
  // 0.1 s +- 20 ms, and readings 1 ms apart as the gap sampling can make them: the raw
  // odometry comes back unchanged, no jump
  OdometryGuard g;
  Pose2 pose;
  double t = 0.0;
  driveJittered(&g, 0.4, 0.5, &pose, &t);
  EXPECT_EQ(g.jumps(), 0u);
}

TEST(OdometryGuard, TheBoundIsEachStepsOwnDtWithoutMargins) {
  // no margins: a step is judged by max_speed and max_turn_rate times its own dt alone, so
  // a guard that took the nominal 0.1 s period would call the longer steps (0.101-0.12 s)
  // jumps, and one that took the previous step's dt the step after each 1 ms reading.
  // 98 % of both limits with the jittered stamps is no jump; one step at 103 % of the
  // speed limit (0.1 s + 20 ms) is one.
  OdometryGuardOptions o;
  o.translation_margin = 0.0;
  o.rotation_margin = 0.0;
  const double v = 0.98 * o.max_speed, w = 0.98 * o.max_turn_rate;
  OdometryGuard g(o);
  Pose2 pose;
  double t = 0.0;
  driveJittered(&g, v, w, &pose, &t);
  EXPECT_EQ(g.jumps(), 0u);
  t += 0.12;
  pose = slam::compose(pose, Pose2{1.03 * o.max_speed * 0.12, 0.0, 0.0});
  bool jumped = false;
  g.scan(t, pose, &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_EQ(g.jumps(), 1u);
}

TEST(OdometryGuard, AVelocityIsNotLearntFromAStepTooShortToTellIt) {
  // standing still, then 0.04 m within 1 ms (inside the 0.05 m margin: no jump, but 40 m/s);
  // the jump after it is taken as standing still, not as 40 m/s or the 0.8 m/s limit
  OdometryGuard g;
  for (int i = 0; i <= 5; ++i) g.scan(0.1 * i, Pose2{});
  bool jumped = true;
  g.scan(0.501, Pose2{0.04, 0, 0}, &jumped);
  EXPECT_FALSE(jumped);
  const Pose2 c = g.scan(0.601, Pose2{0.40, 0, 0}, &jumped);
  EXPECT_TRUE(jumped);
  EXPECT_NEAR(c.x, 0.04, 1e-12);
}

TEST(OdometryGuard, OffPassesTheOdometryThrough) {
  OdometryGuardOptions o;
  o.max_speed = 0.0;
  OdometryGuard g(o);
  for (int i = 0; i <= 15; ++i) {
    bool jumped = true;
    const Pose2 c = g.scan(0.1 * i, raw(i), &jumped);
    EXPECT_FALSE(jumped);
    EXPECT_NEAR(c.x, raw(i).x, 1e-12);
    EXPECT_NEAR(c.y, raw(i).y, 1e-12);
  }
  EXPECT_TRUE(g.at(0.95, raw(10)));
  EXPECT_EQ(g.jumps(), 0u);
}

TEST(OdometryGuard, TimeGoingBackStartsTheHistoryAnewWithTheCorrectionKept) {
  OdometryGuard g;
  for (int i = 0; i <= 12; ++i) g.scan(0.1 * i, raw(i));
  // a looped bag: 1.2 s -> 0.1 s; the odometry goes on from where it was, no jump counted
  bool jumped = true;
  const Pose2 c = g.scan(0.1, raw(13), &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_NEAR(c.x, 0.39, 1e-12);
  EXPECT_NEAR(c.y, 0.0, 1e-12);
  // the old history is forgotten: a message before the new scan takes the kept C
  const std::optional<Pose2> o = g.at(0.05, raw(13));
  ASSERT_TRUE(o);
  EXPECT_NEAR(o->x, 0.39, 1e-12);
  // a scan a little out of order (within 1 s) is not checked and changes nothing
  g.scan(0.2, raw(14));
  const Pose2 late = g.scan(0.15, raw(14), &jumped);
  EXPECT_FALSE(jumped);
  EXPECT_NEAR(late.x, 0.42, 1e-12);
  EXPECT_EQ(g.jumps(), 1u);
}

TEST(OdometryGuard, BadOptionsNameTheField) {
  OdometryGuardOptions o;
  o.max_turn_rate = -1.0;
  try {
    OdometryGuard g(o);
    FAIL() << "a negative turn rate was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_turn_rate"), std::string::npos) << e.what();
  }
  o.max_turn_rate = 1.0;
  o.translation_margin = std::nan("");
  EXPECT_THROW(OdometryGuard{o}, std::invalid_argument);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
