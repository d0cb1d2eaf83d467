// Odometry motion model of GMapping (Grisetti et al. 2007), four noise parameters.
#pragma once

#include <random>

#include "active_object_search/slam/pose2.h"

namespace aos {
namespace slam {

struct MotionModelOptions {
  double srr = 0.1;  ///< translation noise per metre of translation
  double srt = 0.2;  ///< rotation noise [rad] per metre of translation
  double str = 0.1;  ///< translation noise [m] per radian of rotation
  double stt = 0.2;  ///< rotation noise per radian of rotation
};

/// Standard deviations (x, y along/across the old heading; theta) of the odometry step
/// `delta` (expressed in the frame of the previous odometry pose):
///   sigma_x     = srr |dx| + str |dtheta| + 0.3 srr |dy|
///   sigma_y     = srr |dy| + str |dtheta| + 0.3 srr |dx|
///   sigma_theta = stt |dtheta| + srt sqrt(dx^2 + dy^2)
Pose2 motionNoiseStd(const MotionModelOptions& options, const Pose2& delta);

/// Draws the particle's new pose: the odometry step from odom_old to odom_new, perturbed by
/// zero-mean Gaussian noise of motionNoiseStd(), composed onto `pose`.
Pose2 sampleMotion(const MotionModelOptions& options, const Pose2& pose, const Pose2& odom_old,
                   const Pose2& odom_new, std::mt19937_64& rng);

}  // namespace slam
}  // namespace aos
