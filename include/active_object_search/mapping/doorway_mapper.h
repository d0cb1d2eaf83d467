// Doorway map of one particle (thesis 5.5.4, 6.5.2, listing 6.10): detections in the map
// frame are associated with a known doorway by distance and orientation, or start a new
// one; a doorway's pose is the running average of its last N detections, the angle by the
// circular mean.
#pragma once

#include <utility>
#include <vector>

#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace mapping {

/// The angle of the mean of the unit vectors of `angles` (6.5.2); 0 for an empty set.
double circularMean(const std::vector<double>& angles);

struct Doorway {
  int id = -1;
  slam::Pose2 pose;                  ///< running average, map frame
  std::vector<slam::Pose2> pose_array;  ///< the last N detections (ring buffer)
  std::size_t oldest = 0;            ///< index of the oldest entry in pose_array
  int counterpart_id = -1;           ///< the same doorway's id in the other room, -1 until passed
  int this_room = -1;
  int other_room = -1;               ///< -1 until passed
  int detections = 0;
};

/// Share of an image's depth samples (map frame, x/y) on this room's side of its doorways
/// (beyond the thesis, docs/mapping.md "Images that show another room"). A sample is
/// beyond a doorway when it lies past the doorway's line (x > 0 in the doorway frame, which
/// faces out of the room) and the line of sight from the camera reaches it through the
/// opening: where it crosses the line, |y| <= half_width; a camera already past the line
/// inside the opening sees every sample past the line through it. 1 without samples.
double shareInsideRoom(const std::vector<std::pair<double, double>>& samples, double camera_x,
                       double camera_y, const std::vector<Doorway>& doorways,
                       double half_width);

class DoorwayMapper {
 public:
  explicit DoorwayMapper(const DoorwayMapperOptions& options = {}, int this_room = 0)
      : options_(options), this_room_(this_room) {}

  /// One detected doorway pose in the map frame; returns the id of the doorway it updated or
  /// created.
  int processDoorway(const slam::Pose2& detection);
  const std::vector<Doorway>& doorways() const { return doorways_; }
  std::vector<Doorway>& mutableDoorways() { return doorways_; }
  /// Replaces the doorways (restore); new doorways get ids from `next_id` on.
  void restore(std::vector<Doorway> doorways, int next_id) {
    doorways_ = std::move(doorways);
    next_id_ = next_id;
  }
  int nextId() const { return next_id_; }
  /// Association cost of a detection to a doorway: distance + weight * |angle difference|.
  double associationCost(const Doorway& d, const slam::Pose2& detection) const;

 private:
  DoorwayMapperOptions options_;
  int this_room_;
  int next_id_ = 0;
  std::vector<Doorway> doorways_;
};

}  // namespace mapping
}  // namespace aos
