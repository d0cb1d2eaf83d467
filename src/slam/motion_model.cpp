#include "active_object_search/slam/motion_model.h"

#include <cmath>

namespace aos {
namespace slam {

Pose2 motionNoiseStd(const MotionModelOptions& o, const Pose2& d) {
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), at = std::fabs(d.theta);
  const double sxy = 0.3 * o.srr;
  return {o.srr * ax + o.str * at + sxy * ay, o.srr * ay + o.str * at + sxy * ax,
          o.stt * at + o.srt * std::sqrt(d.x * d.x + d.y * d.y)};
}

Pose2 sampleMotion(const MotionModelOptions& options, const Pose2& pose, const Pose2& odom_old,
                   const Pose2& odom_new, std::mt19937_64& rng) {
  const Pose2 delta = relative(odom_old, odom_new);
  const Pose2 sd = motionNoiseStd(options, delta);
  std::normal_distribution<double> unit(0.0, 1.0);
  Pose2 noisy = delta;
  noisy.x += sd.x * unit(rng);
  noisy.y += sd.y * unit(rng);
  noisy.theta = wrapAngle(noisy.theta + sd.theta * unit(rng));
  return compose(pose, noisy);
}

}  // namespace slam
}  // namespace aos
