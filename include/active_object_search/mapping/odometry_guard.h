// Odometry jumps (beyond the thesis, issue 17; docs/mapping.md "Odometry jumps"). A step
// between two consecutive scans' odometry that the robot cannot drive (a wheel slip, a
// driver that reset its pose, fault_benchmark's odom_jump) is replaced by the step the
// previous velocity gives, so every particle's scan matching starts next to the truth and
// map -> odom absorbs the jump. Without it the motion model carries the whole jump into
// every particle, and what is mapped before the scan matching takes it back lands beside
// the room already mapped (a second doorway 0.5 m from the first in fault_benchmark
// --runs 1 at 4019fc2).
//
//   corrected(t) = C (+) raw(t),   C changed at each jump so that corrected stays continuous.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>

#include "active_object_search/slam/pose2.h"

namespace aos {
namespace mapping {

struct OdometryGuardOptions {
  double max_speed = 0.8;            ///< [m/s] 0: no guard (the thesis' behaviour); Kobuki 0.7 (5.2)
  double max_turn_rate = 3.5;        ///< [rad/s] Kobuki 180 deg/s (thesis 5.2)
  double translation_margin = 0.05;  ///< [m] added to max_speed * dt
  double rotation_margin = 0.05;     ///< [rad] added to max_turn_rate * dt
  /// std::invalid_argument naming the field (finite, >= 0).
  void validate() const;
};

class OdometryGuard {
 public:
  explicit OdometryGuard(const OdometryGuardOptions& options = {});

  /// The corrected odometry of the scan at `stamp` (scans in stamp order). A step from the
  /// previous scan beyond max_speed * dt + translation_margin in translation or
  /// max_turn_rate * dt + rotation_margin in rotation is a jump: C changes so that the
  /// corrected step is the previous velocity times dt (learnt from the last plausible step
  /// of at least kSamplePeriod / 2, clamped to the limits), and *jumped is set. A stamp at
  /// or before the previous scan's is not checked (the C in force then); one more than
  /// `kTimeBack` seconds before it (a looped bag, a /clock jump back) starts the history
  /// anew with the current C.
  /// MappingPipeline also feeds the tf buffer's odometry every kSamplePeriod between two
  /// scans more than that apart, so a jump inside a gap (scans late or dropped) is told by
  /// its own step and not hidden in the whole gap's bound.
  slam::Pose2 scan(double stamp, const slam::Pose2& raw, bool* jumped = nullptr);

  /// The corrected odometry of another message (cloud, vision result, doorways) at `stamp`;
  /// nullopt when the stamp lies in a jump's window: after the last scan before a jump and
  /// up to the scan that found it, or after the latest scan with a step from it beyond the
  /// bounds (a jump the next scan will take).
  std::optional<slam::Pose2> at(double stamp, const slam::Pose2& raw) const;

  /// C of the latest scan: the published map -> odom is the mapper's (which sees corrected
  /// odometry) composed with it.
  slam::Pose2 correction() const;
  std::size_t jumps() const { return jumps_; }
  /// The stamp of the latest reading; nullopt before the first.
  std::optional<double> lastStamp() const {
    return segments_.empty() ? std::nullopt : std::optional<double>(last_stamp_);
  }
  const OdometryGuardOptions& options() const { return options_; }

  static constexpr double kTimeBack = 1.0;     ///< [s]
  static constexpr std::size_t kHistory = 64;  ///< jumps whose windows are kept
  static constexpr double kSamplePeriod = 0.1;  ///< [s] odometry samples inside a scan gap
  static constexpr double kMaxSampledGap = 10.0;  ///< [s] of a gap sampled (its end; tf2's default cache)

 private:
  struct Segment {
    double window_start;  ///< stamp of the last scan before the jump
    double from;          ///< stamp of the scan that found it; C holds from here on
    slam::Pose2 c;
  };
  bool plausible(const slam::Pose2& step, double dt) const;
  bool enabled() const { return options_.max_speed > 0.0; }

  OdometryGuardOptions options_;
  std::deque<Segment> segments_;  // empty before the first scan
  double last_stamp_ = 0.0;
  slam::Pose2 last_raw_;
  double vx_ = 0.0, vy_ = 0.0, w_ = 0.0;  // the last plausible velocity (its own frame)
  std::size_t jumps_ = 0;
};

}  // namespace mapping
}  // namespace aos
