#include "active_object_search/slam/rbpf_slam.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace aos {
namespace slam {

namespace {
bool finitePose(const Pose2& p) {
  // Beyond a million metres the cell indices of a 5 cm grid leave the int range.
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta) &&
         std::fabs(p.x) < 1e6 && std::fabs(p.y) < 1e6;
}

void validate(const SlamOptions& o) {
  if (o.particles < 1) throw std::invalid_argument("RbpfSlam: particles must be >= 1");
  if (!(o.delta > 0.0)) throw std::invalid_argument("RbpfSlam: delta must be > 0");
  if (!(o.ogain > 0.0)) throw std::invalid_argument("RbpfSlam: ogain must be > 0");
  if (!(o.resample_threshold >= 0.0))
    throw std::invalid_argument("RbpfSlam: resampleThreshold must be >= 0");
  if (!(o.linear_update >= 0.0) || !(o.angular_update >= 0.0))
    throw std::invalid_argument("RbpfSlam: linearUpdate and angularUpdate must be >= 0");
  const MotionModelOptions& m = o.motion;
  if (m.srr < 0 || m.srt < 0 || m.str < 0 || m.stt < 0)
    throw std::invalid_argument("RbpfSlam: srr, srt, str, stt must be >= 0");
}
}  // namespace

RbpfSlam::RbpfSlam(const SlamOptions& options, const Pose2& initial_pose)
    : options_(options), matcher_(options.matcher), rng_(options.seed) {
  validate(options_);
  if (!finitePose(initial_pose))
    throw std::invalid_argument("RbpfSlam: initial pose must be finite");
  particles_.resize(static_cast<std::size_t>(options_.particles));
  for (Particle& p : particles_) {
    p.pose = initial_pose;
    p.grid = TiledGrid(options_.delta);
  }
  resample_indices_.resize(particles_.size());
  std::iota(resample_indices_.begin(), resample_indices_.end(), 0);
}

RbpfSlam::~RbpfSlam() = default;


bool RbpfSlam::addScan(const RangeScan& scan, const Pose2& odometry, double stamp,
                       std::int64_t scan_index) {
  if (!finitePose(odometry) || !std::isfinite(stamp))
    throw std::invalid_argument("RbpfSlam::addScan: odometry pose and stamp must be finite "
                                "(and |x|, |y| < 1e6 m)");
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment))
    throw std::invalid_argument("RbpfSlam::addScan: scan angles must be finite");
  if (!initialized_) {
    initialized_ = true;
    odometry_ = odometry;
    last_update_stamp_ = stamp;
    processScan(scan, stamp, scan_index);
    return true;
  }
  for (Particle& p : particles_)
    p.pose = sampleMotion(options_.motion, p.pose, odometry_, odometry, rng_);
  const Pose2 move = relative(odometry_, odometry);
  linear_distance_ += std::hypot(move.x, move.y);
  angular_distance_ += std::fabs(move.theta);
  odometry_ = odometry;
  const bool due = linear_distance_ >= options_.linear_update ||
                   angular_distance_ >= options_.angular_update ||
                   (options_.temporal_update >= 0.0 &&
                    stamp - last_update_stamp_ > options_.temporal_update);
  if (!due) return false;
  linear_distance_ = 0.0;
  angular_distance_ = 0.0;
  last_update_stamp_ = stamp;
  processScan(scan, stamp, scan_index);
  return true;
}

void RbpfSlam::processScan(const RangeScan& scan, double stamp, std::int64_t scan_index) {
  auto prepared = std::make_shared<const PreparedScan>(matcher_.prepare(scan, options_.delta));
  const bool first = processed_ == 0;
  resampled_ = false;
  std::iota(resample_indices_.begin(), resample_indices_.end(), 0);
  if (!first) {
    // Improved proposal: move each odometry sample to the mode of the scan likelihood
    // (hill climbing on its own map), weight it by the likelihood there.
    for (Particle& p : particles_) {
      const MatchResult m = matcher_.optimize(p.grid, p.pose, *prepared);
      if (m.score > options_.minimum_score) p.pose = m.pose;
      const MatchScore s = matcher_.evaluate(p.grid, p.pose, *prepared);
      p.weight += s.log_likelihood;
      p.weight_sum += s.log_likelihood;
    }
    const std::vector<double> w = weights();
    if (effectiveSampleSize(w) < options_.resample_threshold * static_cast<double>(w.size())) {
      resample_indices_ = systematicResample(w, rng_);
      std::vector<Particle> next;
      next.reserve(particles_.size());
      for (std::size_t idx : resample_indices_) next.push_back(particles_[idx]);
      // Drop the old generation before mapping so a particle drawn once owns its tiles.
      particles_.swap(next);
      next.clear();
      for (Particle& p : particles_) p.weight = 0.0;
      resampled_ = true;
      ++resamplings_;
    }
  }
  if (first) {
    // Every particle starts from one shared node.
    auto node = std::make_shared<TrajectoryNode>();
    node->pose = particles_[0].pose;
    node->stamp = stamp;
    node->scan_index = scan_index;
    node->scan = prepared;
    for (Particle& p : particles_) p.node = node;
  }
  for (Particle& p : particles_) {
    if (first) break;
    auto node = std::make_shared<TrajectoryNode>();
    node->pose = p.pose;
    node->stamp = stamp;
    node->scan_index = scan_index;
    node->scan = prepared;
    node->parent = p.node;
    p.node = std::move(node);
  }
  if (first) {
    // All particles start at the same pose: map once, share every tile.
    matcher_.registerScan(&particles_[0].grid, particles_[0].pose, *prepared);
    for (std::size_t i = 1; i < particles_.size(); ++i) particles_[i].grid = particles_[0].grid;
  } else {
    for (Particle& p : particles_) matcher_.registerScan(&p.grid, p.pose, *prepared);
  }
  ++processed_;
}

std::size_t RbpfSlam::bestParticleIndex() const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].weight_sum > particles_[best].weight_sum) best = i;
  return best;
}

std::vector<double> RbpfSlam::weights() const {
  std::vector<double> lw(particles_.size());
  for (std::size_t i = 0; i < lw.size(); ++i) lw[i] = particles_[i].weight;
  return normalizeLogWeights(lw, options_.ogain);
}

void RbpfSlam::duplicateParticle(std::size_t i) {
  const Particle source = particles_.at(i);
  for (Particle& p : particles_) {
    p = source;
    p.weight = 0.0;
  }
  resample_indices_.assign(particles_.size(), i);
  resampled_ = true;
}

void RbpfSlam::setAllPoses(const Pose2& pose) {
  if (!finitePose(pose)) throw std::invalid_argument("RbpfSlam::setAllPoses: pose must be finite");
  for (Particle& p : particles_) p.pose = pose;
}

Pose2 RbpfSlam::mapToOdom(std::size_t i) const {
  return compose(particles_.at(i).pose, inverse(odometry_));
}

std::vector<const TrajectoryNode*> RbpfSlam::trajectory(std::size_t i) const {
  std::vector<const TrajectoryNode*> out;
  for (const TrajectoryNode* n = particles_.at(i).node.get(); n != nullptr; n = n->parent.get())
    out.push_back(n);
  std::reverse(out.begin(), out.end());
  return out;
}

TiledGrid RbpfSlam::renderTrajectoryMap(std::size_t i) const {
  TiledGrid grid(options_.delta);
  for (const TrajectoryNode* n : trajectory(i))
    if (n->scan) matcher_.registerScan(&grid, n->pose, *n->scan);
  return grid;
}

void RbpfSlam::relocate(const Pose2& pose, const Pose2& odometry) {
  if (!finitePose(pose) || !finitePose(odometry))
    throw std::invalid_argument("RbpfSlam::relocate: pose and odometry must be finite");
  for (Particle& p : particles_) p.pose = pose;
  odometry_ = odometry;
  linear_distance_ = std::max(options_.linear_update, linear_distance_);
}

void RbpfSlam::restore(const TiledGrid& grid, const Pose2& pose, const Pose2& odometry,
                       double stamp) {
  if (!finitePose(pose) || !finitePose(odometry) || !std::isfinite(stamp))
    throw std::invalid_argument("RbpfSlam::restore: pose, odometry and stamp must be finite");
  if (std::fabs(grid.resolution() - options_.delta) > 1e-12)
    throw std::invalid_argument("RbpfSlam::restore: grid resolution " +
                                std::to_string(grid.resolution()) + " differs from delta " +
                                std::to_string(options_.delta));
  auto node = std::make_shared<TrajectoryNode>();
  node->pose = pose;
  node->stamp = stamp;
  for (Particle& p : particles_) {
    p.pose = pose;
    p.weight = 0.0;
    p.weight_sum = 0.0;
    p.grid = grid;
    p.node = node;
  }
  std::iota(resample_indices_.begin(), resample_indices_.end(), 0);
  resampled_ = false;
  initialized_ = true;
  odometry_ = odometry;
  linear_distance_ = angular_distance_ = 0.0;
  last_update_stamp_ = stamp;
  processed_ = std::max<std::size_t>(processed_, 1);  // the next processed scan is matched
}

}  // namespace slam
}  // namespace aos
