#include "active_object_search/mapping/room_mapper.h"

#include <cmath>
#include <stdexcept>

#include "active_object_search/mapping/navigation_map.h"

namespace aos {
namespace mapping {
namespace {

slam::SlamOptions withParticles(slam::SlamOptions o, int particles) {
  o.particles = particles;
  return o;
}

}  // namespace

RoomMapper::RoomMapper(const MappingOptions& options, const slam::SlamOptions& slam_options,
                       std::shared_ptr<const RoomTypeSensorModel> room_type_model,
                       const slam::Pose2& initial_pose, int room_id)
    : options_(options),
      slam_(withParticles(slam_options, options.particles), initial_pose),
      room_id_(room_id) {
  validate(options_);
  ParticleMaps first{OctoMapper(options_.octo), ObjectMapper(options_.object),
                     RoomTypeMapper(options_.room_type, std::move(room_type_model)),
                     DoorwayMapper(options_.doorway, room_id)};
  maps_.assign(static_cast<std::size_t>(options_.particles), first);  // all share the empty maps
}

bool RoomMapper::addScan(const slam::RangeScan& scan, const slam::Pose2& odometry, double stamp,
                         std::int64_t scan_index) {
  if (!slam_.addScan(scan, odometry, stamp, scan_index)) return false;
  odometry_at_processed_[stamp] = odometry;
  if (slam_.resampledLastUpdate()) {  // the mapper replacement of 6.5.2
    const std::vector<std::size_t>& idx = slam_.lastResampleIndices();
    std::vector<ParticleMaps> next;
    next.reserve(maps_.size());
    for (std::size_t i : idx) next.push_back(maps_.at(i));
    maps_.swap(next);  // the old generation goes: a map drawn once owns its data again
  }
  return true;
}

bool RoomMapper::particlePoseAt(std::size_t i, double stamp, const slam::Pose2& odom,
                                slam::Pose2* pose) const {
  const slam::TrajectoryNode* node = slam_.particle(i).node.get();
  if (node == nullptr) return false;
  // the processed scan nearest in time: walk back to the first node at or before the stamp
  const slam::TrajectoryNode* later = nullptr;
  while (node->stamp > stamp && node->parent) {
    later = node;
    node = node->parent.get();
  }
  if (later != nullptr && std::fabs(later->stamp - stamp) < std::fabs(node->stamp - stamp))
    node = later;
  const auto it = odometry_at_processed_.find(node->stamp);
  if (it == odometry_at_processed_.end()) return false;
  *pose = slam::compose(node->pose, slam::relative(it->second, odom));
  return true;
}

CloudUpdateStats RoomMapper::processCloud(const PreparedCloud& cloud, double stamp,
                                          const slam::Pose2& odom) {
  CloudUpdateStats s;
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    slam::Pose2 pose;
    if (!particlePoseAt(i, stamp, odom, &pose)) continue;
    const OctoUpdateStats u = maps_[i].octo.processCloud(cloud, fromPose2(pose));
    ++s.particles;
    s.occupied_cells += u.occupied_cells;
    s.free_cells += u.free_cells;
    s.trees_copied += u.copied;
  }
  return s;
}

std::size_t RoomMapper::processVision(const VisionInput& v, double stamp,
                                      const slam::Pose2& odom) {
  if (v.probabilities.size() != v.positions.size() * kObjectClasses)
    throw std::invalid_argument("RoomMapper::processVision: probabilities do not match the samples");
  if (v.room_type_probabilities.size() != kRoomTypes)
    throw std::invalid_argument("RoomMapper::processVision: expected 60 room-type probabilities");
  std::size_t cells = 0;
  ObjectSamples samples;
  samples.probabilities = v.probabilities;
  // camera -> sample distances for the detection range weight, the same for every particle
  const Point3 camera{v.base_from_camera.t[0], v.base_from_camera.t[1], v.base_from_camera.t[2]};
  samples.ranges.reserve(v.positions.size());
  for (const Point3& p : v.positions)
    samples.ranges.push_back(static_cast<float>(
        std::sqrt((p.x - camera.x) * (p.x - camera.x) + (p.y - camera.y) * (p.y - camera.y) +
                  (p.z - camera.z) * (p.z - camera.z))));
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    slam::Pose2 pose;
    if (!particlePoseAt(i, stamp, odom, &pose)) continue;
    const Rigid3 map_from_base = fromPose2(pose);
    samples.positions.clear();
    samples.positions.reserve(v.positions.size());
    for (const Point3& p : v.positions) samples.positions.push_back(map_from_base.apply(p));
    cells += maps_[i].objects.updateMaps(samples);
    // the view cone's apex and heading: the optical axis (z) projected onto the floor
    const Rigid3 map_from_camera = map_from_base * v.base_from_camera;
    const Point3 axis = map_from_camera.rotate({0.0, 0.0, 1.0});
    const slam::Pose2 camera{map_from_camera.t[0], map_from_camera.t[1], std::atan2(axis.y, axis.x)};
    // an image that shows another room (most samples through a doorway) is not this
    // room's type (beyond the thesis, docs/mapping.md)
    const RoomTypeMapperOptions& rt = options_.room_type;
    if (rt.min_room_share > 0.0 && !maps_[i].doorways.doorways().empty()) {
      std::vector<std::pair<double, double>> xy;
      xy.reserve(samples.positions.size());
      for (const Point3& p : samples.positions) xy.emplace_back(p.x, p.y);
      if (shareInsideRoom(xy, camera.x, camera.y, maps_[i].doorways.doorways(),
                          rt.doorway_half_width) < rt.min_room_share) {
        ++room_type_views_skipped_;
        continue;
      }
    }
    cells += maps_[i].room_types.updateMaps(v.room_type_probabilities, camera);
  }
  return cells;
}

void RoomMapper::processDoorways(const std::vector<slam::Pose2>& detections, double stamp,
                                 const slam::Pose2& odom) {
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    slam::Pose2 pose;
    if (!particlePoseAt(i, stamp, odom, &pose)) continue;
    for (const slam::Pose2& d : detections) maps_[i].doorways.processDoorway(slam::compose(pose, d));
  }
}

void RoomMapper::duplicateParticle(std::size_t i) {
  const ParticleMaps keep = maps_.at(i);
  slam_.duplicateParticle(i);
  for (ParticleMaps& m : maps_) m = keep;
}

slam::TernaryMap RoomMapper::slamMap(std::size_t i) const {
  return slam::toTernaryMap(slam_.grid(i), options_.occ_thresh_2d);
}

slam::TernaryMap RoomMapper::navigationMap(std::size_t i) const {
  return projectDown(slamMap(i), maps_.at(i).octo, options_.octo.robot_height);
}

bool RoomMapper::reenter(const slam::Pose2& pose, const slam::RangeScan& scan,
                         const slam::Pose2& odometry, double stamp, std::int64_t scan_index) {
  duplicateParticle(bestParticleIndex());
  slam_.relocate(pose, odometry);
  return addScan(scan, odometry, stamp, scan_index);
}

void RoomMapper::restore(const ParticleMaps& maps, const slam::TiledGrid& grid,
                         const slam::Pose2& pose, const slam::Pose2& odometry, double stamp) {
  slam_.restore(grid, pose, odometry, stamp);
  for (ParticleMaps& m : maps_) m = maps;
  odometry_at_processed_.clear();
  odometry_at_processed_[stamp] = odometry;
}

}  // namespace mapping
}  // namespace aos
