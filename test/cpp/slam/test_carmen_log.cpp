#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "active_object_search/slam/carmen_log.h"
#include "synthetic_room.h"

using namespace aos::slam;
using aos::slam::testing::Room;
using aos::slam::testing::castScan;

namespace {
constexpr double kDeg = M_PI / 180.0;

double lastBeamDeg(std::size_t n) {
  const FlaserBeamLayout l = flaserBeamLayout(n);
  return (l.angle_min + static_cast<double>(n - 1) * l.angle_increment) / kDeg;
}

/// One FLASER line as CARMEN writes it: ranges in metres with 3 decimals (mm), odometry twice,
/// ipc timestamp, host, logger timestamp.
std::string flaserLine(const RangeScan& s, const Pose2& odom, double stamp) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(3);
  o << "FLASER " << s.ranges.size();
  for (double r : s.ranges) o << " " << r;
  o.precision(6);
  for (int k = 0; k < 2; ++k) o << " " << odom.x << " " << odom.y << " " << odom.theta;
  o << " " << stamp << " testhost " << stamp;
  return o.str();
}
}  // namespace

TEST(CarmenLog, BeamLayoutFollowsTheBeamCount) {
  // SICK at 1 deg: 180 beams -90..89 (Intel), 181 beams -90..+90.
  for (std::size_t n : {180u, 181u}) {
    const FlaserBeamLayout l = flaserBeamLayout(n);
    EXPECT_TRUE(l.known) << n;
    EXPECT_NEAR(l.angle_min / kDeg, -90.0, 1e-9) << n;
    EXPECT_NEAR(l.angle_increment / kDeg, 1.0, 1e-9) << n;
  }
  EXPECT_NEAR(lastBeamDeg(180), 89.0, 1e-9);
  EXPECT_NEAR(lastBeamDeg(181), 90.0, 1e-9);
  // SICK at 0.5 deg over 180 deg: 361 beams -90..+90 (the MIT CSAIL log), not pi/361 apart.
  for (std::size_t n : {360u, 361u}) {
    const FlaserBeamLayout l = flaserBeamLayout(n);
    EXPECT_TRUE(l.known) << n;
    EXPECT_NEAR(l.angle_min / kDeg, -90.0, 1e-9) << n;
    EXPECT_NEAR(l.angle_increment / kDeg, 0.5, 1e-9) << n;
  }
  EXPECT_NEAR(lastBeamDeg(360), 89.5, 1e-9);
  EXPECT_NEAR(lastBeamDeg(361), 90.0, 1e-9);
  // 270 deg at 0.5 deg: 541 beams -135..+135.
  EXPECT_NEAR(flaserBeamLayout(541).angle_min / kDeg, -135.0, 1e-9);
  EXPECT_NEAR(lastBeamDeg(541), 135.0, 1e-9);
  // Hokuyo URG steps of 360/1024 deg, centred: 769 beams +-135 deg, 683 beams +-119.88 deg.
  EXPECT_NEAR(flaserBeamLayout(769).angle_increment / kDeg, 360.0 / 1024.0, 1e-12);
  EXPECT_NEAR(flaserBeamLayout(769).angle_min / kDeg, -135.0, 1e-9);
  EXPECT_NEAR(lastBeamDeg(769), 135.0, 1e-9);
  EXPECT_NEAR(lastBeamDeg(683), 341.0 * 360.0 / 1024.0, 1e-9);
  EXPECT_NEAR(flaserBeamLayout(683).angle_min / kDeg, -341.0 * 360.0 / 1024.0, 1e-9);
  // Anything else: the FLASER convention, 180 deg from -90 to +90, flagged as a guess.
  const FlaserBeamLayout other = flaserBeamLayout(100);
  EXPECT_FALSE(other.known);
  EXPECT_NEAR(other.angle_min / kDeg, -90.0, 1e-9);
  EXPECT_NEAR(lastBeamDeg(100), 90.0, 1e-9);
}

TEST(CarmenLog, A361BeamScanOfARoomHasStraightWalls) {
  // A 361-beam FLASER line of an analytic 20 x 12 m hall, taken from (-6, -2) facing +y:
  // read back, every endpoint must lie on the wall it was cast to. With the old pi/361
  // spacing the last beams were up to 0.5 deg off, so the far walls bent by centimetres.
  const Room hall{-10.0, -6.0, 10.0, 6.0};
  const Pose2 lp{-6.0, -2.0, M_PI / 2};
  RangeScan cast = castScan(hall, lp, 361);  // castScan: 180 deg from -90, (n - 1) gaps
  ASSERT_NEAR(cast.angle_increment / kDeg, 0.5, 1e-12);
  CarmenScan s;
  ASSERT_TRUE(parseFlaserLine(flaserLine(cast, {1.5, -0.25, 0.1}, 12.5), &s));
  ASSERT_EQ(s.scan.ranges.size(), 361u);
  EXPECT_NEAR(s.odometry.x, 1.5, 1e-9);
  EXPECT_NEAR(s.odometry.theta, 0.1, 1e-9);
  EXPECT_NEAR(s.stamp, 12.5, 1e-9);
  double worst = 0.0, worst_pi_over_n = 0.0;
  for (std::size_t i = 0; i < s.scan.ranges.size(); ++i) {
    const double r = s.scan.ranges[i];
    auto wallError = [&](double a) {
      const double x = lp.x + r * std::cos(lp.theta + a), y = lp.y + r * std::sin(lp.theta + a);
      // distance to the nearest of the four walls
      return std::min(std::min(std::fabs(x - hall.x0), std::fabs(x - hall.x1)),
                      std::min(std::fabs(y - hall.y0), std::fabs(y - hall.y1)));
    };
    const double i_d = static_cast<double>(i);
    worst = std::max(worst, wallError(s.scan.angle_min + i_d * s.scan.angle_increment));
    worst_pi_over_n = std::max(worst_pi_over_n, wallError(-M_PI / 2 + i_d * M_PI / 361.0));
  }
  EXPECT_LT(worst, 0.001);           // ranges are written to the millimetre
  EXPECT_GT(worst_pi_over_n, 0.03);  // what the old reading did to the same line
}

TEST(CarmenLog, ReadsAFileInOrderAndNamesAMalformedLine) {
  const Room room{-4.0, -3.0, 4.0, 3.0};
  const std::string path = ::testing::TempDir() + "carmen_log_test.clf";
  {
    std::ofstream f(path);
    f << "# a comment\nPARAM robot_front_laser_max 81.9\n";
    f << flaserLine(castScan(room, {0, 0, 0}, 361), {0, 0, 0}, 2.0) << "\n";
    f << "ODOM 0 0 0 0 0 0 2.05 h 2.05\n";
    f << flaserLine(castScan(room, {0.5, 0, 0}, 361), {0.5, 0, 0}, 1.5) << "\n";  // stamp back
  }
  const auto scans = readCarmenLog(path);
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_NEAR(scans[0].stamp, 2.0, 1e-9);
  EXPECT_NEAR(scans[1].stamp, 1.5, 1e-9);  // file order, not sorted
  EXPECT_NEAR(scans[1].odometry.x, 0.5, 1e-9);
  EXPECT_NEAR(scans[1].scan.angle_increment / kDeg, 0.5, 1e-12);
  {
    std::ofstream f(path, std::ios::app);
    f << "FLASER 3 1.0 2.0\n";
  }
  try {
    readCarmenLog(path);
    FAIL() << "a short FLASER line must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":6"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
