// The Object-Probability-Map of one room for one object (thesis 5.5.5, Eq. 5.10-5.15),
// in the layout of srv/ObjectProbabilityMap.srv.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/room_region.h"
#include "active_object_search/hybrid_map/room_snapshot.h"

namespace aos {
namespace hybrid_map {

using RoomTypeDistribution = std::array<double, kNumRoomTypes>;

/// Eq. 5.10: the mean of P(R_c) over the cells with mask 1 (the room's camera-seen cells).
/// `cells_used` (optional) gets their number; with none the result is uniform.
RoomTypeDistribution averageRoomType(const std::vector<float>& room_types,
                                     const std::vector<std::uint8_t>& mask,
                                     std::size_t* cells_used = nullptr);

/// Eq. 5.11 on a width x height grid: for every cell, the sum over cells c2 of a normalised
/// 2D Gaussian G (sigma in cells, truncated at 3 sigma) times P(R_c2) where c2 was seen by
/// the camera and P_avg elsewhere (also beyond the grid). Returns 60 values per cell,
/// cell-major; only cells with want = 1 are filled (others stay 0).
std::vector<double> estimateRoomTypes(int width, int height, const std::vector<float>& room_types,
                                      const std::vector<std::uint8_t>& camera_seen,
                                      const RoomTypeDistribution& p_avg, double sigma_cells,
                                      const std::vector<std::uint8_t>& want);

/// Eq. 5.13: sum_R P(R_c) KB*_{R,o} (p_room: 60 values).
double roomTypeObjectProbability(const double* p_room, const RoomObjectMatrix& kb_star, int object);

/// Eq. 5.14-5.15: P(O_R) P(O) / (P(O_R) P(O) + (1 - P(O_R))(1 - P(O))); 0.5 when the two
/// are certain and contradict each other (denominator 0).
double fuseObjectProbability(double p_room_type, double p_object_map);

/// Eq. 5.6: P(O_c | I, x) = P(O_c | I, x, occ_c) P(occ_c | I, x).
inline double unconditionalObjectProbability(double p_given_occ, double p_occ) {
  return p_given_occ * p_occ;
}

struct ObjectProbabilityMap {
  int room_id = -1;
  int object_id = -1;
  VoxelGridGeometry geometry;
  std::vector<float> data;                   ///< index geometry.index(x, y, z)
  std::vector<std::uint16_t> update_counts;  ///< same index
  std::vector<float> data_2d;                ///< 1 - prod_z (1 - data), index x + size_x*y
  /// C_r,ex of Eq. 5.17/5.21: columns (x + size_x*y) inside the room and seen by the LIDAR
  /// or the camera.
  std::vector<std::uint8_t> explored_columns;
  std::size_t num_explored_columns = 0;
  /// |C_occ2d| of Eq. 5.22: explored columns over an occupied navigation cell.
  std::size_t num_occupied_columns = 0;
  /// Explored columns with at least one candidate voxel (those that can hold an object;
  /// free floor has none): the room's candidate share of room_attributes.h.
  std::size_t num_candidate_columns = 0;
  RoomTypeDistribution average_room_type{};  ///< Eq. 5.10 over the room's camera cells
  std::size_t camera_cells = 0;              ///< cells that average used (0: uniform)
};

/// The part of a room's Object-Probability-Map that does not depend on the object (thesis
/// 5.5.5): which columns are explored, the room-type distribution of each (the camera's,
/// else Eq. 5.11), Eq. 5.10's average, and each column's candidate voxels. Computed once per
/// version of the room's maps and reused for every object (topological_map_answer.h's
/// AttributeCache keeps it); objectProbabilityMapFromBase adds the object.
struct ObjectProbabilityBase {
  int room_id = -1;
  VoxelGridGeometry geometry;
  std::vector<std::uint8_t> explored_columns;  ///< as ObjectProbabilityMap's
  std::size_t num_explored_columns = 0;
  std::size_t num_occupied_columns = 0;
  std::size_t num_candidate_columns = 0;       ///< as ObjectProbabilityMap's
  RoomTypeDistribution average_room_type{};
  std::size_t camera_cells = 0;
  std::vector<std::uint16_t> update_counts;    ///< as ObjectProbabilityMap's
  std::vector<std::uint32_t> columns;          ///< the explored columns, ascending
  /// P(R_c) of each entry of `columns` (kNumRoomTypes values each): the camera's
  /// distribution where it saw the column's cell, else the Eq. 5.11 estimate.
  std::vector<double> room_types;
  /// Candidate voxels of columns[k]: candidates[candidate_start[k] .. candidate_start[k+1]),
  /// bottom up, with their P(occ) (-1: unknown).
  std::vector<std::uint32_t> candidate_start;
  std::vector<std::uint32_t> candidates;
  std::vector<float> candidate_occupancy;
};

/// The object-independent part of computeObjectProbabilityMap (same checks of the snapshot
/// and region, the Object-Map aside). Throws std::invalid_argument on inconsistent input.
ObjectProbabilityBase computeObjectProbabilityBase(const RoomSnapshot& room,
                                                   const RoomRegion& region,
                                                   const ObjectProbabilityOptions& options);

/// The map of `object` from the room's base and the snapshot's Object-Map (which must be
/// of `object`): Eq. 5.13, the spreading over the candidates, Eq. 5.14-5.15, the floor.
/// Equal, value for value, to computeObjectProbabilityMap on the snapshot the base was
/// computed from.
ObjectProbabilityMap objectProbabilityMapFromBase(const ObjectProbabilityBase& base,
                                                  const RoomSnapshot& room,
                                                  const RoomObjectMatrix& kb_star, int object,
                                                  const ObjectProbabilityOptions& options);

/// Builds the map from a snapshot (whose object_map must be of `object`), its region and
/// KB* (objectProbabilityMapFromBase(computeObjectProbabilityBase(...))). Each column (x, y) samples the 2D layers at its centre. Per column: outside the
/// room or never seen -> 0; the room-type distribution from the camera, else Eq. 5.11;
/// its probability a_c of Eq. 5.13 is spread over the column's candidate voxels (below
/// robot_height, the 3D map's band; not over a free navigation cell; not known free, not
/// ground; a column over free floor has none and stays 0):
/// a_v = 1 - (1 - a_c)^(1/n), so the column keeps a_c; each candidate fuses a_v with the
/// Object-Map by Eq. 5.14 (Eq. 5.6 for the Object-Map side) and is floored at
/// min_probability_factor * a_v. Throws std::invalid_argument on inconsistent input.
ObjectProbabilityMap computeObjectProbabilityMap(const RoomSnapshot& room,
                                                 const RoomRegion& region,
                                                 const RoomObjectMatrix& kb_star, int object,
                                                 const ObjectProbabilityOptions& options);

}  // namespace hybrid_map
}  // namespace aos
