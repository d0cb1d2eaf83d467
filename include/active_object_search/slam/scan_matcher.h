// GMapping-style scan matcher: beam endpoint likelihood against a particle's own grid,
// hill-climbing pose optimisation, and occupancy grid mapping with known pose.
#pragma once

#include <vector>

#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/tiled_grid.h"

namespace aos {
namespace slam {

/// A laser scan in the laser's own frame. ranges[i] lies at angle_min + i * angle_increment.
/// A range that is NaN, infinite or <= 0 is no reading and is ignored; a finite range above
/// ScanMatcherOptions::max_range is ignored too (GMapping's maxRange). Ranges above
/// max_urange are shortened to it and only clear space.
struct RangeScan {
  std::vector<double> ranges;
  double angle_min = 0.0;
  double angle_increment = 0.0;
};

struct ScanMatcherOptions {
  double sigma = 0.05;        ///< endpoint match score exp(-d^2 / sigma) [m^2]
  int kernel_size = 1;        ///< search window of (2k+1)^2 cells around each endpoint
  double lstep = 0.05;        ///< initial linear step of the hill climbing [m]
  double astep = 0.05;        ///< initial angular step of the hill climbing [rad]
  int iterations = 5;         ///< step halvings of the hill climbing
  double lsigma = 0.075;      ///< beam log-likelihood -d^2 / lsigma [m^2]
  int lskip = 0;              ///< use every (lskip+1)-th beam for matching
  double max_range = 80.0;    ///< readings above are no reading [m] (maxRange)
  double max_urange = 80.0;   ///< usable range: longer readings only clear space (maxUrange)
  double fullness_threshold = 0.1;  ///< a cell with occupancy above this is an obstacle
  /// Which cells the score and likelihood may match an endpoint to. true (GMapping's
  /// behaviour, the default: slam_gmapping builds its particle maps with generateMap off, so
  /// they hold the beam endpoints only and every cell ever hit has occupancy 1): any cell
  /// with a hit. false (this package before issue 19): cells with occupancy hits / visits
  /// above fullness_threshold, visits counted along the beams as registerScan does.
  bool match_any_hit = true;
  /// The free-cell test: an obstacle cell counts only when the cell free_cell_ratio cells
  /// back along the beam is free or unknown. GMapping writes this test but it never acts
  /// (it turns the back offset into a map index with world2map, which adds the map centre's
  /// index, so the tested cell lies about half a map away, unknown, always "free"), so the
  /// default is off, as GMapping behaves; true: the test as this package did before issue 19.
  bool free_cell_test = false;
  double free_cell_ratio = 1.41421356237;  ///< free test this many cells before the endpoint
  double null_likelihood = -0.5;           ///< log-likelihood (x 1/lsigma) of a beam without match
  Pose2 laser_pose;           ///< laser mount in the robot (base) frame
};

/// Beam endpoints of a scan in the robot frame, prepared once per scan.
struct PreparedScan {
  struct Beam {
    double hit_x, hit_y;    ///< endpoint in the robot frame
    double free_x, free_y;  ///< point free_cell_ratio cells before the endpoint
    bool hit;               ///< false: shortened to max_urange, clears space only
    bool match;             ///< used by score/likelihood (within max_urange, lskip)
  };
  std::vector<Beam> beams;
  std::size_t matchable = 0;  ///< beams with match == true
};

struct MatchScore {
  double score = 0.0;           ///< sum over matched beams of exp(-d^2 / sigma)
  double log_likelihood = 0.0;  ///< sum over beams of -d^2 / lsigma (null_likelihood / lsigma if none)
  int matched = 0;              ///< beams that found an obstacle cell
};

struct MatchResult {
  Pose2 pose;
  double score = 0.0;
};

class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherOptions& options);

  const ScanMatcherOptions& options() const { return options_; }

  /// Converts the scan to robot-frame endpoints (grid resolution sets the free-point offset).
  PreparedScan prepare(const RangeScan& scan, double resolution) const;

  /// Scan-to-map fit of the robot pose: for each beam, the nearest obstacle cell mean in the
  /// kernel window (with free_cell_test: whose cell before it along the beam is free).
  MatchScore evaluate(const TiledGrid& grid, const Pose2& pose, const PreparedScan& scan) const;

  /// Hill climbing from `initial` over +-x, +-y, +-theta, halving the steps `iterations`
  /// times once no move improves the score.
  MatchResult optimize(const TiledGrid& grid, const Pose2& initial, const PreparedScan& scan) const;

  /// Occupancy grid mapping with known pose: the cells a beam crosses get a visit, its end
  /// cell a hit (with the endpoint added to the cell's mean).
  void registerScan(TiledGrid* grid, const Pose2& pose, const PreparedScan& scan) const;

 private:
  double scoreOnly(const TiledGrid& grid, const Pose2& pose, const PreparedScan& scan) const;
  template <bool kLikelihood>
  MatchScore evaluateImpl(const TiledGrid& grid, const Pose2& pose, const PreparedScan& scan) const;

  ScanMatcherOptions options_;
};

}  // namespace slam
}  // namespace aos
