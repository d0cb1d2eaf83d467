#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "active_object_search/slam/scan_matcher.h"
#include "synthetic_room.h"

using namespace aos::slam;
using aos::slam::testing::Room;
using aos::slam::testing::castScan;

namespace {
RangeScan oneBeam(double r) {
  RangeScan s;
  s.ranges = {r};
  s.angle_min = 0.0;
  s.angle_increment = 0.0;
  return s;
}
}  // namespace

TEST(ScanMatcher, RegisterScanMarksCrossedCellsFreeAndTheEndCellHit) {
  ScanMatcher m(ScanMatcherOptions{});
  TiledGrid g(0.05);
  const Pose2 pose{0.025, 0.025, 0.0};
  m.registerScan(&g, pose, m.prepare(oneBeam(1.0), 0.05));  // ends at x = 1.025: cell 20
  for (int x = 0; x < 20; ++x) {
    ASSERT_NE(g.cell(x, 0), nullptr) << x;
    EXPECT_EQ(g.cell(x, 0)->visits, 1) << x;
    EXPECT_EQ(g.cell(x, 0)->hits, 0) << x;
  }
  EXPECT_EQ(g.cell(20, 0)->hits, 1);
  EXPECT_EQ(g.cell(20, 0)->visits, 1);
  EXPECT_NEAR(g.cell(20, 0)->sum_dx, 0.0, 1e-6);  // endpoint at the cell centre
  EXPECT_EQ(g.occupancy(21, 0), -1.0);
  EXPECT_EQ(g.occupancy(10, 1), -1.0);
}

TEST(ScanMatcher, LongNaNAndInfiniteReadings) {
  ScanMatcherOptions o;
  o.max_range = 2.0;
  o.max_urange = 0.5;
  ScanMatcher m(o);
  TiledGrid g(0.05);
  const Pose2 pose{0.025, 0.025, 0.0};
  RangeScan s;
  s.angle_min = 0.0;
  s.angle_increment = M_PI / 2;  // beam 0 along +x, 1 along +y, 2 along -x, 3 along -y
  s.ranges = {1.0, std::numeric_limits<double>::quiet_NaN(),
              std::numeric_limits<double>::infinity(), 3.0};
  const PreparedScan p = m.prepare(s, 0.05);
  ASSERT_EQ(p.beams.size(), 1u);  // NaN, inf and > maxRange dropped
  EXPECT_FALSE(p.beams[0].hit);   // 1.0 > maxUrange: clears space only
  EXPECT_EQ(p.matchable, 0u);
  m.registerScan(&g, pose, p);
  // Shortened to 0.5 m (end cell 10): cells 0..9 free, no hit anywhere.
  for (int x = 0; x < 10; ++x) EXPECT_EQ(g.cell(x, 0)->visits, 1) << x;
  EXPECT_TRUE(g.cell(10, 0) == nullptr || g.cell(10, 0)->visits == 0);
  EXPECT_EQ(g.occupancy(0, 5), -1.0);
  EXPECT_EQ(g.occupancy(-5, 0), -1.0);
}

TEST(ScanMatcher, ScoreAndLikelihoodOfAKnownEndpointDistance) {
  ScanMatcherOptions o;  // sigma 0.05, lsigma 0.075
  ScanMatcher m(o);
  TiledGrid g(0.05);
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  // Same beam from 1 cm further +y: the endpoint lies 0.01 m from the cell mean.
  const MatchScore s = m.evaluate(g, {0.025, 0.035, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(s.matched, 1);
  EXPECT_NEAR(s.score, std::exp(-0.0001 / 0.05), 1e-9);
  EXPECT_NEAR(s.log_likelihood, -0.0001 / 0.075, 1e-9);
  // Into unknown space: no match, the null likelihood -0.5 / lsigma.
  const MatchScore none = m.evaluate(g, {0.025, 3.0, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(none.matched, 0);
  EXPECT_EQ(none.score, 0.0);
  EXPECT_NEAR(none.log_likelihood, -0.5 / 0.075, 1e-9);
}

TEST(ScanMatcher, ObstacleCellCountsOnlyWhenTheCellBeforeItAlongTheBeamIsFree) {
  // The free-cell test and the occupancy rule as this package had them before issue 19
  // (GMapping's defaults now: WithoutTheFreeCellTestAWallSeenFromBehindMatches).
  ScanMatcherOptions o;  // kernelSize 1, sigma 0.05, lsigma 0.075
  o.free_cell_test = true;
  o.match_any_hit = false;
  ScanMatcher m(o);
  TiledGrid g(0.05);
  // Two beams from (0.025, 0.025) along +x: 1.0 m ends at the centre of cell 20 (x 1.025),
  // 1.05 m at the centre of cell 21 (x 1.075). Cell 20: 1 hit / 2 visits, cell 21: 1 / 1,
  // both occupied (> 0.1); cells 0..19 free.
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.05), 0.05));
  ASSERT_EQ(g.cell(20, 0)->visits, 2);
  ASSERT_EQ(g.cell(21, 0)->hits, 1);
  // From the near side (looking +x) a 1.0 m beam ends on cell 20's mean; the point
  // sqrt(2) cells (0.0707 m) back lies in free cell 19: d = 0, score 1.
  const MatchScore near = m.evaluate(g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(near.matched, 1);
  EXPECT_NEAR(near.score, 1.0, 1e-9);
  // From the far side (at x 2.025 looking -x) the same endpoint's back point lies in cell 21,
  // which is occupied, so cell 20 may not match; cell 21 (back cell 22 unknown) does, at
  // d = 0.05 m: score exp(-0.0025 / 0.05), log-likelihood -0.0025 / 0.075.
  const MatchScore far = m.evaluate(g, {2.025, 0.025, M_PI}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(far.matched, 1);
  EXPECT_NEAR(far.score, std::exp(-0.0025 / 0.05), 1e-6);
  EXPECT_NEAR(far.log_likelihood, -0.0025 / 0.075, 1e-6);
  // Two cells behind the wall (endpoint in cell 22): the window 21..23 holds cell 21,
  // whose back cell along a +x beam is occupied cell 20: no match.
  const MatchScore behind = m.evaluate(g, {0.125, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(behind.matched, 0);
}

TEST(ScanMatcher, HillClimbingRecoversAKnownOffset) {
  Room room{-4.0, -3.0, 4.0, 3.0};
  room.pillar = true;
  room.px0 = 1.0; room.py0 = 0.5; room.px1 = 1.6; room.py1 = 1.4;
  ScanMatcher m(ScanMatcherOptions{});
  TiledGrid g(0.05);
  for (const Pose2 p : {Pose2{-2.0, -1.0, 0.3}, Pose2{0.0, 0.0, 0.0}, Pose2{-1.0, 1.5, -0.8}})
    m.registerScan(&g, p, m.prepare(castScan(room, p), 0.05));
  const Pose2 truth{-0.7, -0.4, 0.2};
  const PreparedScan scan = m.prepare(castScan(room, truth), 0.05);
  const Pose2 start{truth.x + 0.12, truth.y - 0.09, truth.theta + 0.06};
  const MatchResult r = m.optimize(g, start, scan);
  EXPECT_NEAR(r.pose.x, truth.x, 0.02);
  EXPECT_NEAR(r.pose.y, truth.y, 0.02);
  EXPECT_NEAR(r.pose.theta, truth.theta, 0.01);
  EXPECT_GT(r.score, m.evaluate(g, start, scan).score);
  EXPECT_GT(r.score, 0.8 * static_cast<double>(scan.matchable));
}

TEST(ScanMatcher, LskipUsesEveryOtherBeam) {
  ScanMatcherOptions o;
  o.lskip = 1;
  ScanMatcher m(o);
  RangeScan s;
  s.angle_min = 0;
  s.angle_increment = 0.01;
  s.ranges.assign(10, 1.0);
  const PreparedScan p = m.prepare(s, 0.05);
  EXPECT_EQ(p.beams.size(), 10u);  // all still map
  EXPECT_EQ(p.matchable, 5u);
}

TEST(ScanMatcher, GMappingMatchesAnyCellEverHit) {
  // slam_gmapping's particle maps hold endpoints only (generateMap off), so a cell hit once
  // is an obstacle however many beams crossed it later. Cell 20: one beam of 1.0 m ends there
  // (1 hit), then 19 beams of 2.0 m cross it: occupancy 1/20 = 0.05, below fullnessThreshold.
  ScanMatcherOptions o;
  o.match_any_hit = false;  // first the occupancy rule
  TiledGrid g(0.05);
  ScanMatcher m(o);
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  for (int i = 0; i < 19; ++i) m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(2.0), 0.05));
  ASSERT_EQ(g.cell(20, 0)->hits, 1);
  ASSERT_EQ(g.cell(20, 0)->visits, 20);
  // A 1.0 m beam from 1 cm further +y: its endpoint lies 0.01 m from cell 20's mean. The
  // window (cells 19..21 x -1..1) holds no other hit cell (cell 40 is far away).
  const Pose2 probe{0.025, 0.035, 0.0};
  const MatchScore by_occupancy = m.evaluate(g, probe, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(by_occupancy.matched, 0);
  EXPECT_NEAR(by_occupancy.log_likelihood, -0.5 / 0.075, 1e-9);
  o.match_any_hit = true;  // GMapping's (the default)
  EXPECT_TRUE(ScanMatcherOptions{}.match_any_hit);
  const ScanMatcher gm(o);
  const MatchScore any_hit = gm.evaluate(g, probe, gm.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(any_hit.matched, 1);
  EXPECT_NEAR(any_hit.score, std::exp(-0.0001 / 0.05), 1e-6);
  EXPECT_NEAR(any_hit.log_likelihood, -0.0001 / 0.075, 1e-6);
}

TEST(ScanMatcher, WithoutTheFreeCellTestAWallSeenFromBehindMatches) {
  // The map of ObstacleCellCountsOnlyWhenTheCellBeforeItAlongTheBeamIsFree: cells 20 and 21
  // occupied. GMapping's free-cell test never acts, so from the far side the endpoint on
  // cell 20's mean matches it (d = 0, score 1) although the cell behind it (21) is occupied.
  ScanMatcherOptions o;  // GMapping's: no free-cell test, any hit cell matches
  EXPECT_FALSE(o.free_cell_test);
  ScanMatcher m(o);
  TiledGrid g(0.05);
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  m.registerScan(&g, {0.025, 0.025, 0.0}, m.prepare(oneBeam(1.05), 0.05));
  const MatchScore far = m.evaluate(g, {2.025, 0.025, M_PI}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(far.matched, 1);
  EXPECT_NEAR(far.score, 1.0, 1e-6);
  EXPECT_NEAR(far.log_likelihood, 0.0, 1e-6);
  // Two cells behind the wall (endpoint in cell 22, 0.05 m beyond cell 21's mean): cell 21
  // now matches, score exp(-0.0025 / 0.05); with the test it did not match at all.
  const MatchScore behind = m.evaluate(g, {0.125, 0.025, 0.0}, m.prepare(oneBeam(1.0), 0.05));
  EXPECT_EQ(behind.matched, 1);
  EXPECT_NEAR(behind.score, std::exp(-0.0025 / 0.05), 1e-6);
}
