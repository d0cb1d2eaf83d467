#include "active_object_search/mapping/odometry_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aos {
namespace mapping {

using slam::Pose2;

void OdometryGuardOptions::validate() const {
  auto require = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("OdometryGuardOptions.") + name + " = " +
                                  std::to_string(v) + ": must be finite and >= 0");
  };
  require(max_speed, "max_speed");
  require(max_turn_rate, "max_turn_rate");
  require(translation_margin, "translation_margin");
  require(rotation_margin, "rotation_margin");
}

OdometryGuard::OdometryGuard(const OdometryGuardOptions& options) : options_(options) {
  options_.validate();
}

bool OdometryGuard::plausible(const Pose2& step, double dt) const {
  return std::hypot(step.x, step.y) <= options_.max_speed * dt + options_.translation_margin &&
         std::fabs(step.theta) <= options_.max_turn_rate * dt + options_.rotation_margin;
}

Pose2 OdometryGuard::scan(double stamp, const Pose2& raw, bool* jumped) {
  if (jumped) *jumped = false;
  const double inf = std::numeric_limits<double>::infinity();
  if (segments_.empty() || stamp < last_stamp_ - kTimeBack) {
    const Pose2 c = segments_.empty() ? Pose2{} : segments_.back().c;
    segments_.assign(1, Segment{-inf, -inf, c});
    last_stamp_ = stamp;
    last_raw_ = raw;
    vx_ = vy_ = w_ = 0.0;
    return slam::compose(c, raw);
  }
  const double dt = stamp - last_stamp_;
  if (!(dt > 0.0)) {  // out of order: the C in force at its stamp, nothing learnt
    const std::optional<Pose2> o = at(stamp, raw);
    return o ? *o : slam::compose(segments_.back().c, raw);
  }
  const Pose2 step = slam::relative(last_raw_, raw);
  if (!enabled() || plausible(step, dt)) {
    if (enabled() && dt >= kSamplePeriod / 2) {
      // learnt from steps long enough to tell a velocity (a 1 ms step within the margin
      // would give 50 m/s), and never beyond the limits
      vx_ = step.x / dt;
      vy_ = step.y / dt;
      w_ = std::clamp(step.theta / dt, -options_.max_turn_rate, options_.max_turn_rate);
      const double v = std::hypot(vx_, vy_);
      if (v > options_.max_speed) {
        vx_ *= options_.max_speed / v;
        vy_ *= options_.max_speed / v;
      }
    }
  } else {
    // C' (+) raw = C (+) last_raw (+) predicted
    const Pose2 predicted{vx_ * dt, vy_ * dt, slam::wrapAngle(w_ * dt)};
    const Pose2 corrected_last = slam::compose(segments_.back().c, last_raw_);
    const Pose2 c = slam::compose(slam::compose(corrected_last, predicted), slam::inverse(raw));
    segments_.push_back(Segment{last_stamp_, stamp, c});
    while (segments_.size() > kHistory + 1) segments_.pop_front();
    ++jumps_;
    if (jumped) *jumped = true;
  }
  last_stamp_ = stamp;
  last_raw_ = raw;
  return slam::compose(segments_.back().c, raw);
}

std::optional<Pose2> OdometryGuard::at(double stamp, const Pose2& raw) const {
  if (segments_.empty()) return raw;  // before the first scan
  if (stamp >= last_stamp_) {
    if (enabled() && !plausible(slam::relative(last_raw_, raw), stamp - last_stamp_))
      return std::nullopt;
    return slam::compose(segments_.back().c, raw);
  }
  for (auto it = segments_.rbegin(); it != segments_.rend(); ++it) {
    if (stamp >= it->from) return slam::compose(it->c, raw);
    if (stamp > it->window_start) return std::nullopt;
  }
  return slam::compose(segments_.front().c, raw);  // older than the history kept
}

Pose2 OdometryGuard::correction() const {
  return segments_.empty() ? Pose2{} : segments_.back().c;
}

}  // namespace mapping
}  // namespace aos
