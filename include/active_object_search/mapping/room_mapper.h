// Mapping within one room (thesis figure 6.5, listing 6.6): an RbpfSlam and, per particle,
// the semantic room map (OctoMapper, ObjectMapper, RoomTypeMapper, DoorwayMapper), each
// built with known pose along that particle's trajectory. When the SLAM resamples, new
// particle i takes the maps of old particle lastResampleIndices()[i] (the thesis' mapper
// replacement); the maps share their data copy-on-write, so that costs a few pointers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "active_object_search/mapping/cloud_preparation.h"
#include "active_object_search/mapping/doorway_mapper.h"
#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/mapping/object_map.h"
#include "active_object_search/mapping/octo_mapper.h"
#include "active_object_search/mapping/room_type_map.h"
#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/rbpf_slam.h"

namespace aos {
namespace mapping {

/// One particle's semantic room map.
struct ParticleMaps {
  OctoMapper octo;
  ObjectMapper objects;
  RoomTypeMapper room_types;
  DoorwayMapper doorways;
};

/// One VisionResult in the robot frame (base_footprint at the camera pose stamp).
struct VisionInput {
  std::vector<Point3> positions;              ///< samples, robot frame
  std::vector<float> probabilities;           ///< positions.size() x kObjectClasses
  std::vector<double> room_type_probabilities;  ///< kRoomTypes
  Rigid3 base_from_camera;                    ///< optical frame (z = viewing axis) in the robot frame
};

struct CloudUpdateStats {
  std::size_t particles = 0;
  std::size_t occupied_cells = 0;  ///< summed over particles
  std::size_t free_cells = 0;
  std::size_t trees_copied = 0;
};

class RoomMapper {
 public:
  RoomMapper(const MappingOptions& options, const slam::SlamOptions& slam_options,
             std::shared_ptr<const RoomTypeSensorModel> room_type_model,
             const slam::Pose2& initial_pose = {}, int room_id = 0);

  /// processLaser of listing 6.5: feeds the scan to the SLAM and, after a resampling, gives
  /// every new particle its ancestor's maps. Returns true when the scan was processed.
  bool addScan(const slam::RangeScan& scan, const slam::Pose2& odometry, double stamp,
               std::int64_t scan_index = -1);

  /// Particle i's pose at `stamp` (6.5.2): its pose at the processed scan nearest in time
  /// plus the odometry from that scan's stamp to `stamp`. false before the first scan.
  bool particlePoseAt(std::size_t i, double stamp, const slam::Pose2& odometry_at_stamp,
                      slam::Pose2* pose) const;

  /// 3D mapping for every particle (the cloud already prepared, robot frame at `stamp`).
  CloudUpdateStats processCloud(const PreparedCloud& cloud, double stamp,
                                const slam::Pose2& odometry_at_stamp);
  /// Object maps and room-type map of every particle. Returns the cells updated (summed).
  /// A particle whose doorways show the image to be of another room (less than
  /// room_type.min_room_share of the samples on this side) skips the room-type update.
  std::size_t processVision(const VisionInput& vision, double stamp,
                            const slam::Pose2& odometry_at_stamp);
  /// Doorway detections (robot frame at `stamp`) into every particle's doorway map.
  void processDoorways(const std::vector<slam::Pose2>& detections, double stamp,
                       const slam::Pose2& odometry_at_stamp);

  /// Replaces every particle (and its maps) by particle i's (map switch, 6.5.2).
  void duplicateParticle(std::size_t i);

  std::size_t particleCount() const { return maps_.size(); }
  std::size_t bestParticleIndex() const { return slam_.bestParticleIndex(); }
  const ParticleMaps& maps(std::size_t i) const { return maps_.at(i); }
  const slam::RbpfSlam& slam() const { return slam_; }
  const MappingOptions& options() const { return options_; }
  /// Particle room-type updates skipped because the image showed another room.
  std::size_t roomTypeViewsSkipped() const { return room_type_views_skipped_; }
  int roomId() const { return room_id_; }

  /// The SLAM grid of particle i, ternary.
  slam::TernaryMap slamMap(std::size_t i) const;
  /// The navigation map of particle i (5.5.1): SLAM grid plus the down-projection.
  slam::TernaryMap navigationMap(std::size_t i) const;

 private:
  MappingOptions options_;
  slam::RbpfSlam slam_;
  int room_id_;
  std::vector<ParticleMaps> maps_;
  std::size_t room_type_views_skipped_ = 0;
  std::map<double, slam::Pose2> odometry_at_processed_;  // stamp -> odometry of processed scans

 public:
  /// Map switch back into this known room (6.5.2): every particle becomes a copy of the
  /// best one (with its maps), moves to `pose` (Eq. 5.16 of the pose in the room left) with
  /// `odometry` as the odometry there, and `scan` is processed at once (matched against
  /// this room's map). Returns addScan's result.
  bool reenter(const slam::Pose2& pose, const slam::RangeScan& scan,
               const slam::Pose2& odometry, double stamp, std::int64_t scan_index = -1);

  /// Restore of a saved room (docs/hybrid_map.md "Save and restore"): every particle gets
  /// `maps` (shared) and the SLAM grid `grid` at `pose`, `odometry` being the odometry at
  /// that pose and `stamp` its time (RbpfSlam::restore); clouds, vision results and
  /// doorways after it are mapped from there. The trajectory before it is not restored.
  void restore(const ParticleMaps& maps, const slam::TiledGrid& grid, const slam::Pose2& pose,
               const slam::Pose2& odometry, double stamp);
};

}  // namespace mapping
}  // namespace aos
