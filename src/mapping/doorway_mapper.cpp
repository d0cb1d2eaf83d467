#include "active_object_search/mapping/doorway_mapper.h"

#include <cmath>
#include <limits>

namespace aos {
namespace mapping {

double circularMean(const std::vector<double>& angles) {  // 6.5.2
  double s = 0.0, c = 0.0;
  for (double a : angles) {
    s += std::sin(a);
    c += std::cos(a);
  }
  return angles.empty() ? 0.0 : std::atan2(s, c);
}

double shareInsideRoom(const std::vector<std::pair<double, double>>& samples, double camera_x,
                       double camera_y, const std::vector<Doorway>& doorways,
                       double half_width) {
  if (samples.empty() || doorways.empty()) return 1.0;
  std::vector<slam::Pose2> cameras;  // the camera in each doorway's frame
  cameras.reserve(doorways.size());
  for (const Doorway& d : doorways)
    cameras.push_back(slam::relative(d.pose, slam::Pose2{camera_x, camera_y, 0.0}));
  std::size_t beyond = 0;
  for (const auto& s : samples) {
    for (std::size_t k = 0; k < doorways.size(); ++k) {
      const slam::Pose2 p = slam::relative(doorways[k].pose, slam::Pose2{s.first, s.second, 0.0});
      if (!(p.x > 0.0)) continue;
      const slam::Pose2& c = cameras[k];
      const double y = c.x < 0.0 ? c.y + (p.y - c.y) * (-c.x) / (p.x - c.x) : c.y;
      if (std::fabs(y) <= half_width) {
        ++beyond;
        break;
      }
    }
  }
  return 1.0 - static_cast<double>(beyond) / static_cast<double>(samples.size());
}

double DoorwayMapper::associationCost(const Doorway& d, const slam::Pose2& p) const {
  return std::hypot(p.x - d.pose.x, p.y - d.pose.y) +
         options_.orientation_weight * std::fabs(slam::wrapAngle(p.theta - d.pose.theta));
}

int DoorwayMapper::processDoorway(const slam::Pose2& p) {  // 5.5.4
  Doorway* best = nullptr;
  double best_cost = std::numeric_limits<double>::infinity();
  for (Doorway& d : doorways_) {
    if (std::hypot(p.x - d.pose.x, p.y - d.pose.y) > options_.association_distance) continue;
    const double cost = associationCost(d, p);
    if (cost < best_cost) {
      best_cost = cost;
      best = &d;
    }
  }
  if (best == nullptr) {  // a new doorway: every slot of the average holds this detection
    Doorway d;
    d.id = next_id_++;
    d.pose = p;
    d.pose_array.assign(static_cast<std::size_t>(options_.average_window), p);
    d.this_room = this_room_;
    d.detections = 1;
    doorways_.push_back(d);
    return d.id;
  }
  // replace the oldest pose, then the running average (circular mean for the angle)
  best->pose_array[best->oldest] = p;
  best->oldest = (best->oldest + 1) % best->pose_array.size();
  double sx = 0.0, sy = 0.0;
  std::vector<double> angles;
  angles.reserve(best->pose_array.size());
  for (const slam::Pose2& q : best->pose_array) {
    sx += q.x;
    sy += q.y;
    angles.push_back(q.theta);
  }
  const double n = static_cast<double>(best->pose_array.size());
  best->pose = {sx / n, sy / n, circularMean(angles)};
  ++best->detections;
  return best->id;
}

}  // namespace mapping
}  // namespace aos
