// The input of the hybrid-map layer from one room (thesis 5.5, 6.5.2 "copy the interesting
// data from the mapping structure"): a copy of the best particle's semantic room map, taken
// by the RoomMapper owner under its lock, so that services can be answered from it while
// mapping goes on. Plain data only (no ROS, no OctoMap types): the owner converts.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace hybrid_map {

/// Number of room types (data/places205_indoor.txt) and used object classes
/// (data/coco_classes.txt rows flagged 1).
constexpr int kNumRoomTypes = 60;
constexpr int kNumObjects = 61;

/// The cell coordinate floor((v - origin) / resolution) of a position on one grid axis;
/// false (and *cell untouched) for a non-finite position or one more than 1e8 cells away,
/// so NaN or absurd poses never reach an int conversion.
inline bool cellCoordinate(double v, double origin, double resolution, int* cell) {
  const double c = std::floor((v - origin) / resolution);
  if (!std::isfinite(c) || std::fabs(c) > 1e8) return false;
  *cell = static_cast<int>(c);
  return true;
}

/// Geometry of a 3D voxel grid (the OctoMap / Object-Map resolution, thesis 5.5.2).
/// Voxel (x, y, z) has flat index x + size_x * (y + size_y * z) (the layout of
/// srv/ObjectProbabilityMap.srv) and spans [origin + i * resolution, origin + (i+1) *
/// resolution) on each axis.
struct VoxelGridGeometry {
  double resolution = 0.0;                          ///< [m] edge of a cubic voxel
  double origin_x = 0.0, origin_y = 0.0, origin_z = 0.0;  ///< [m] corner of voxel (0,0,0)
  std::uint32_t size_x = 0, size_y = 0, size_z = 0;  ///< voxels per axis

  std::size_t numVoxels() const {
    return static_cast<std::size_t>(size_x) * size_y * size_z;
  }
  std::size_t numColumns() const { return static_cast<std::size_t>(size_x) * size_y; }
  std::uint32_t index(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return x + size_x * (y + size_y * z);
  }
};

/// One known voxel of the 3D occupancy map (OctoMap leaf at the grid resolution).
struct OccupancyVoxel {
  std::uint32_t index = 0;  ///< VoxelGridGeometry::index
  float p_occ = 0.5f;       ///< P(occ_c | I, x), thesis 5.5.1
  bool ground = false;      ///< observed only by ground points (cleared, never an obstacle)
  std::uint16_t updates = 0;  ///< not counted (always 0): the search keeps its own counts (listing 6.23)
};

/// One voxel of the Object-Map of one class whose value differs from the prior.
struct ObjectVoxel {
  std::uint32_t index = 0;  ///< VoxelGridGeometry::index
  float p = 0.0f;           ///< P(O_c^o | I, x, occ_c), Eq. 5.3
};

/// A doorway of the room as the room's doorway map holds it (thesis 5.5.4): facing out of
/// the room, in the room's map frame.
struct SnapshotDoorway {
  int id = -1;         ///< doorway id in the TopologicalMap
  slam::Pose2 pose;    ///< [m, rad] room map frame, x axis pointing out of the room
};

/// A copy of one room's best particle maps. Every 2D layer shares the navigation grid's
/// geometry (`navigation`: width x height cells, row-major, row 0 at origin_y). Empty vectors
/// are allowed for a room without data (an unvisited room has no snapshot at all).
struct RoomSnapshot {
  int room_id = -1;
  /// Incremented by the owner whenever any map of the room changes: lets a caller cache
  /// results per (room, revision, object).
  std::uint64_t revision = 0;

  /// Navigation map (SLAM grid plus 3D down-projection, 5.5.1): 0 free, 100 occupied,
  /// -1 unknown.
  slam::TernaryMap navigation;
  /// 1 where the LIDAR ever observed the cell (hit or pass-through), else 0; size
  /// width * height, or empty = "every known navigation cell".
  std::vector<std::uint8_t> lidar_seen;
  /// 1 where the Room-Type-Map was updated at least once (C_seen of Eq. 5.10), else 0.
  std::vector<std::uint8_t> camera_seen;
  /// Room-Type-Map P(R_c | I, x): kNumRoomTypes floats per cell, cell-major
  /// (room_types[cell * 60 + r]); only read where camera_seen is 1. Empty if no cell seen.
  std::vector<float> room_types;

  /// The 3D grid of the OctoMap and the Object-Maps (same geometry for both).
  VoxelGridGeometry voxels;
  /// Known voxels of the 3D map (unknown voxels are absent). Any order; an index outside
  /// the grid is an error.
  std::vector<OccupancyVoxel> occupancy;
  /// Object-Map of the requested class (thesis 5.5.2): voxels absent here hold the prior.
  int object_id = -1;
  std::vector<ObjectVoxel> object_map;

  /// Doorways of the room (ids as in the TopologicalMap).
  std::vector<SnapshotDoorway> doorways;
  /// Best particle's last pose in the room frame.
  slam::Pose2 robot_pose;
};

}  // namespace hybrid_map
}  // namespace aos
