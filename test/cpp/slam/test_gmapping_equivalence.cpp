// The filter against OpenSLAM GMapping on the first 600 scans of the Intel log (issue 19).
//
// With one particle and every motion-noise parameter at zero both filters are deterministic,
// so their matched poses can be compared scan by scan: the first processed scan where they
// differ points at a difference in the matcher, the map update or the update trigger.
// kGMapping below are GMapping's poses (ros-perception/openslam_gmapping at 5105476, set up as
// slam_gmapping 1.4.2 does: generateMap off, its defaults, particles 1, srr = srt = str = stt
// = 0, maxRange 81, maxUrange 80, map frame at the first scan), printed by a reference driver
// kept outside the repository. GMapping's grid rounds (cells centred on multiples of delta),
// this one floors (cell corners on multiples of delta), so the filter starts at
// (delta/2, delta/2) to lay its cells where GMapping's lie; the poses then agree to 1e-6 over
// the 29 processed scans here (and over all 911 of the whole log). The matcher before
// issue 19 (matchAnyHit 0, freeCellTest 1) parts from GMapping at the second processed scan,
// 169, and each of its two rules alone does too (freeCellTest 1: scan 169; matchAnyHit 0:
// scan 270), so each test below fails if the difference it covers comes back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "active_object_search/slam/carmen_log.h"
#include "active_object_search/slam/rbpf_slam.h"
#include "active_object_search/slam/slam_options.h"

using namespace aos::slam;

namespace {

struct RefPose {
  int scan;
  double x, y, theta;  // GMapping's map frame; theta not wrapped
};

const RefPose kGMapping[] = {
    {0, 0.000000000, 0.000000000, 0.000000000},
    {169, 0.599597261, -0.032034272, -0.354665000},
    {178, 0.686285938, -0.086362076, -0.938803000},
    {187, 0.693571921, -0.088767129, -1.445861000},
    {196, 0.674120820, -0.067363051, -1.924794000},
    {205, 0.654907558, -0.032792558, -2.460599500},
    {215, 0.671933976, 0.028705081, -3.001406500},
    {224, 0.639658017, 0.064897643, -3.519192310},
    {233, 0.696022860, 0.118002924, -4.014894810},
    {242, 0.702604364, 0.139468089, -4.545659810},
    {251, 0.755075819, 0.158471168, -5.052195810},
    {260, 0.650099642, 0.113924641, -5.599355810},
    {270, 0.726749025, 0.092430841, -6.127557810},
    {300, 1.727471380, 0.001147141, -6.391606810},
    {317, 2.702587220, -0.099669790, -6.470871810},
    {335, 3.730465340, -0.284173107, -6.438471810},
    {353, 4.703496920, -0.352115189, -6.327643810},
    {371, 5.727239420, -0.279623879, -6.267955810},
    {389, 6.765405570, -0.245145369, -6.291492810},
    {408, 7.779366450, -0.244746215, -6.268886810},
    {438, 8.696871400, -0.274976901, -6.620634810},
    {457, 8.999697170, -0.602000816, -7.059569810},
    {475, 9.710050660, -1.281259170, -7.024149810},
    {493, 10.472194500, -1.964484640, -6.985604810},
    {511, 11.249400500, -2.615465490, -6.971851810},
    {532, 11.351626900, -2.759404380, -7.413493810},
    {557, 11.720327000, -3.648635420, -7.444112310},
    {575, 12.145658000, -4.585469000, -7.499004310},
    {593, 12.485608800, -5.565296610, -7.552642310},
};

std::string headLog() { return std::string(AOS_SLAM_TEST_DATA_DIR) + "/slam_intel_head.clf.gz"; }

// The best (only) particle's processed scans after the log's head, with the given switches.
std::vector<std::pair<std::int64_t, Pose2>> runHead(
    const std::vector<std::pair<std::string, double>>& params) {
  SlamOptions o;
  o.particles = 1;
  for (const char* n : {"srr", "srt", "str", "stt"}) setSlamOption(&o, n, 0.0);
  setSlamOption(&o, "maxRange", 81.0);
  setSlamOption(&o, "maxUrange", 80.0);
  for (const auto& p : params) setSlamOption(&o, p.first, p.second);
  const double half = 0.5 * o.delta;
  RbpfSlam slam(o, Pose2{half, half, 0.0});
  const std::vector<CarmenScan> scans = readCarmenLog(headLog());
  EXPECT_EQ(scans.size(), 600u);
  for (std::size_t i = 0; i < scans.size(); ++i)
    slam.addScan(scans[i].scan, scans[i].odometry, scans[i].stamp, static_cast<std::int64_t>(i));
  std::vector<std::pair<std::int64_t, Pose2>> out;
  for (const TrajectoryNode* n : slam.trajectory(slam.bestParticleIndex()))
    out.emplace_back(n->scan_index, Pose2{n->pose.x - half, n->pose.y - half, n->pose.theta});
  return out;
}

// The scan index of the first processed scan whose pose is more than tol off GMapping's
// (or where the two processed different scans); -1 when all agree.
int firstDifference(const std::vector<std::pair<std::int64_t, Pose2>>& path, double tol) {
  const std::size_t n = sizeof(kGMapping) / sizeof(kGMapping[0]);
  for (std::size_t k = 0; k < n; ++k) {
    if (k >= path.size() || path[k].first != kGMapping[k].scan) return kGMapping[k].scan;
    const Pose2& p = path[k].second;
    const double dth = std::remainder(p.theta - kGMapping[k].theta, 2.0 * M_PI);
    if (std::fabs(p.x - kGMapping[k].x) > tol || std::fabs(p.y - kGMapping[k].y) > tol ||
        std::fabs(dth) > tol)
      return kGMapping[k].scan;
  }
  return path.size() == n ? -1 : static_cast<int>(path[n].first);
}

}  // namespace

TEST(GMappingEquivalence, OneParticleWithoutNoiseMatchesGMappingScanByScan) {
  const auto path = runHead({});
  ASSERT_EQ(path.size(), sizeof(kGMapping) / sizeof(kGMapping[0]));
  EXPECT_EQ(firstDifference(path, 1e-6), -1);
  // Not a trivial run: it turns on the spot twice and ends 13.7 m from the start.
  EXPECT_GT(std::hypot(path.back().second.x, path.back().second.y), 13.0);
}

TEST(GMappingEquivalence, TheFreeCellTestPartsFromGMappingAtScan169) {
  // GMapping's free-cell test never acts (the back cell's index lies 100 m off).
  EXPECT_EQ(firstDifference(runHead({{"freeCellTest", 1.0}}), 1e-6), 169);
}

TEST(GMappingEquivalence, TheOccupancyRulePartsFromGMappingAtScan270) {
  // GMapping's particle maps hold endpoints only: every cell ever hit matches.
  EXPECT_EQ(firstDifference(runHead({{"matchAnyHit", 0.0}}), 1e-6), 270);
}

TEST(GMappingEquivalence, TheMatcherBeforeIssue19PartsAtScan169) {
  EXPECT_EQ(firstDifference(runHead({{"matchAnyHit", 0.0}, {"freeCellTest", 1.0}}), 1e-6), 169);
}

TEST(GMappingEquivalence, WithoutTheHalfCellOffsetItPartsAtScan169) {
  // The half-cell start offset is what lays the two grids alike: without it the same filter
  // takes other matching steps from scan 169 on.
  SlamOptions o;
  o.particles = 1;
  for (const char* n : {"srr", "srt", "str", "stt"}) setSlamOption(&o, n, 0.0);
  setSlamOption(&o, "maxRange", 81.0);
  setSlamOption(&o, "maxUrange", 80.0);
  RbpfSlam slam(o);
  const std::vector<CarmenScan> scans = readCarmenLog(headLog());
  for (std::size_t i = 0; i < scans.size(); ++i)
    slam.addScan(scans[i].scan, scans[i].odometry, scans[i].stamp, static_cast<std::int64_t>(i));
  std::vector<std::pair<std::int64_t, Pose2>> path;
  for (const TrajectoryNode* n : slam.trajectory(0)) path.emplace_back(n->scan_index, n->pose);
  EXPECT_EQ(firstDifference(path, 1e-6), 169);
}
