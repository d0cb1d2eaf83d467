// Rao-Blackwellized particle filter SLAM in the manner of GMapping (Grisetti, Stachniss,
// Burgard 2007; thesis 4.3): each particle carries a pose, an importance weight, its own
// occupancy grid and its trajectory. A scan is processed once the robot moved linearUpdate
// or turned angularUpdate (or temporalUpdate passed); then every particle's odometry-sampled
// pose is scan-matched against its own map (the improved proposal's mode), weighted by the
// scan likelihood there, the particles are resampled when Neff drops below
// resampleThreshold * N, and the scan is added to every particle's map.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "active_object_search/slam/motion_model.h"
#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/resampling.h"
#include "active_object_search/slam/scan_matcher.h"
#include "active_object_search/slam/tiled_grid.h"

namespace aos {
namespace slam {

struct SlamOptions {
  int particles = 30;             ///< particles
  double delta = 0.05;            ///< grid resolution [m]
  MotionModelOptions motion;      ///< srr srt str stt
  ScanMatcherOptions matcher;     ///< sigma kernelSize lstep astep iterations lsigma lskip maxRange maxUrange
  double ogain = 3.0;             ///< weight smoothing gain
  double linear_update = 1.0;     ///< process a scan after this much translation [m]
  double angular_update = 0.5;    ///< ... or this much rotation [rad]
  double temporal_update = -1.0;  ///< ... or this much time [s]; < 0 disables
  double resample_threshold = 0.5;  ///< resample when Neff < threshold * particles
  double minimum_score = 0.0;     ///< scan-match score needed to accept the matched pose
  std::uint64_t seed = 0;         ///< random generator seed (motion noise, resampling)
};

/// One processed scan on a particle's path; parents are shared between particles that
/// descend from the same ancestor.
struct TrajectoryNode {
  Pose2 pose;
  double stamp = 0.0;
  std::int64_t scan_index = -1;
  std::shared_ptr<const PreparedScan> scan;
  std::shared_ptr<const TrajectoryNode> parent;
};

struct Particle {
  Pose2 pose;               ///< current pose in the map frame
  double weight = 0.0;      ///< log weight since the last resampling
  double weight_sum = 0.0;  ///< log weight accumulated over the whole run
  TiledGrid grid;
  std::shared_ptr<const TrajectoryNode> node;  ///< last processed scan (nullptr before the first)
};

class RbpfSlam {
 public:
  explicit RbpfSlam(const SlamOptions& options, const Pose2& initial_pose = {});
  ~RbpfSlam();

  const SlamOptions& options() const { return options_; }

  /// Feeds one scan with the odometry pose at its time (odometry frame). Every scan moves the
  /// particles by the odometry (motion model); returns true when this scan was processed
  /// (matched, weighted, possibly resampled, mapped).
  bool addScan(const RangeScan& scan, const Pose2& odometry, double stamp,
               std::int64_t scan_index = -1);

  const std::vector<Particle>& particles() const { return particles_; }
  const Particle& particle(std::size_t i) const { return particles_.at(i); }
  const TiledGrid& grid(std::size_t i) const { return particles_.at(i).grid; }
  /// The particle with the highest accumulated log weight (GMapping's best particle).
  std::size_t bestParticleIndex() const;
  /// Normalised importance weights of the current generation.
  std::vector<double> weights() const;
  /// Neff of the current weights (right after a resampling it is N).
  double neff() const { return effectiveSampleSize(weights()); }

  /// Whether the last processed scan resampled, and for each particle the index of the
  /// particle (before that scan) it descends from; the identity when it did not resample.
  bool resampledLastUpdate() const { return resampled_; }
  const std::vector<std::size_t>& lastResampleIndices() const { return resample_indices_; }

  /// Replaces every particle by a copy of particle i (maps shared), weights reset.
  void duplicateParticle(std::size_t i);
  void duplicateBestParticle() { duplicateParticle(bestParticleIndex()); }
  /// Moves every particle to `pose` (the maps and trajectories stay).
  void setAllPoses(const Pose2& pose);

  /// map -> odom transform implied by particle i: pose_map = T (+) pose_odom.
  Pose2 mapToOdom(std::size_t i) const;
  const Pose2& lastOdometry() const { return odometry_; }
  bool initialized() const { return initialized_; }
  std::size_t processedScans() const { return processed_; }
  std::size_t resamplings() const { return resamplings_; }

  /// Processed scans of particle i's path, oldest first.
  std::vector<const TrajectoryNode*> trajectory(std::size_t i) const;
  /// A fresh grid made by re-registering every scan of particle i's path at its final
  /// ("smoothed") poses, as slam_gmapping does for the map it publishes.
  TiledGrid renderTrajectoryMap(std::size_t i) const;

 private:
  void processScan(const RangeScan& scan, double stamp, std::int64_t scan_index);

  SlamOptions options_;
  ScanMatcher matcher_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  std::vector<std::size_t> resample_indices_;
  bool resampled_ = false;
  bool initialized_ = false;
  Pose2 odometry_;
  double linear_distance_ = 0.0, angular_distance_ = 0.0;
  double last_update_stamp_ = 0.0;
  std::size_t processed_ = 0, resamplings_ = 0;

 public:
  /// Map switch into a known room (6.5.2): moves every particle to `pose` and takes
  /// `odometry` as the odometry there, so the next scan's motion update starts from it
  /// (no motion noise for the time spent in other rooms), and makes that scan due.
  void relocate(const Pose2& pose, const Pose2& odometry);
  /// Restore of a saved map (docs/hybrid_map.md "Save and restore"): every particle gets
  /// `grid` (shared) and `pose`, weights 0, and one trajectory node at `stamp` (no scan);
  /// `odometry` is the odometry at that pose, so the next scan is an ordinary motion update
  /// from it (the odometry frame outlives a respawned node). Throws std::invalid_argument
  /// for a non-finite pose, odometry or stamp, or a grid of another resolution.
  void restore(const TiledGrid& grid, const Pose2& pose, const Pose2& odometry, double stamp);
};

}  // namespace slam
}  // namespace aos
