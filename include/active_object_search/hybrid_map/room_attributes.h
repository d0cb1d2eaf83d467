// High-level room attributes (thesis 5.5.7, Eq. 5.17-5.28) for the high-level planner.
// Every cell count here is in columns of the Object-Probability-Map's horizontal grid
// (resolution_3d, 0.1 m), the unit N_v of Eq. 5.12 counts (docs/hybrid_map.md).
#pragma once

#include <utility>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_snapshot.h"
#include "active_object_search/hybrid_map/topological_map.h"

namespace aos {
namespace hybrid_map {

/// `count` cells (possibly fractional, e.g. N_undis) of object probability `p` each.
struct WeightedProbability {
  double p = 0.0;
  double count = 1.0;
};

/// Eq. 5.17 / 5.21: 1 - prod_c (1 - p_c)^count_c over explored, unexplored and
/// undiscovered cells.
double totalObjectProbability(const std::vector<WeightedProbability>& cells);

/// Eq. 5.18: 0 if explored, else max(N_room - |C_r,ex|, N_min).
double numUnexploredCells(bool explored, double num_explored, const RoomAttributeOptions& o);

/// Eq. 5.19: sum_R P(R_avg) KB*_{R,o}.
double unexploredCellProbability(const RoomTypeDistribution& p_avg, const RoomObjectMatrix& kb_star,
                                 int object);

/// N_adj(R) of Eq. 5.20: n_adj_corridor for the corridor type, n_adj_other otherwise.
double adjacentRooms(int room_type, const RoomAttributeOptions& o);

/// Eq. 5.20: 0 if explored, else max(sum_R P(R_avg) N_adj(R) - N_r,dis, 0) N_room.
double numUndiscoveredCells(bool explored, const RoomTypeDistribution& p_avg,
                            int num_discovered_adjacent, const RoomAttributeOptions& o);

/// P(Obj_undis) of 5.5.7: Eq. 5.19 with a uniform room-type distribution.
double undiscoveredCellProbability(const RoomObjectMatrix& kb_star, int object);

/// (beyond the thesis) The share of a room's columns that can hold an object, the weight of
/// each column of Eq. 5.18 and 5.20 in Eq. 5.21 (docs/hybrid_map.md, "Unexplored columns"):
/// num_candidate / num_explored when candidate_share_measured and num_explored >= n_min
/// (and > 0), else candidate_share.
double candidateShare(double num_explored, double num_candidate, const RoomAttributeOptions& o);

/// Eq. 5.22: |C_occ2d| T_c if explored, else max(T_room, |C_occ2d| T_c + T_min).
double fullSearchTime(bool explored, double num_occupied_2d, const RoomAttributeOptions& o);

/// Eq. 5.23-5.28 by time discretisation.
struct SearchTimeDistribution {
  std::vector<double> step_end;          ///< T_i [s]: min(i * time_step, T_r)
  std::vector<double> step_probability;  ///< P_i of Eq. 5.27
  double object_probability = 0.0;       ///< P_r = sum_i P_i (Eq. 5.25)
  double expected = 0.0;                 ///< E_r of Eq. 5.28
};

/// Eq. 5.27-5.28: cells sorted by decreasing probability fill the time steps
/// [T_{i-1}, T_i) of length time_step up to T_r in proportion to the step's length;
/// P_i = prod_{j<i} (1 - q_j) q_i with q_i = 1 - prod_{c in C_i} (1 - p_c) (the thesis'
/// "P_j" inside the product read as the step's own finding probability q_j, the only
/// reading for which sum_i P_i = P_r as Eq. 5.25 requires); E_r = sum_i P_i T_i +
/// (1 - P_r) T_r.
SearchTimeDistribution expectedSearchTime(std::vector<WeightedProbability> cells,
                                          double full_search_time, double time_step);

/// The attributes of one room for one object.
struct RoomAttributes {
  int room_id = -1;
  bool visited = false;
  bool explored = false;
  double object_probability = 0.0;    ///< P_r(o), Eq. 5.21
  double search_time = 0.0;           ///< T_r, Eq. 5.22
  double expected_search_time = 0.0;  ///< E_r(o), Eq. 5.28
  std::vector<int> doorways;          ///< doorway ids, the order of Room::doorways
  std::vector<double> to_doorway_times;  ///< [s] centre of free cells -> doorway
  /// [s] traverse_times[i][j]: doorway i -> doorway j (indexes into `doorways`); symmetric,
  /// 0 on the diagonal.
  std::vector<std::vector<double>> traverse_times;
  std::vector<double> room_type_probabilities;  ///< Eq. 5.10 (empty: no camera cell)
  int dominant_room_type = -1;
  // What the numbers came from (diagnostics, tests).
  double num_explored = 0.0, num_unexplored = 0.0, num_undiscovered = 0.0;
  /// candidateShare of the unexplored part (num_unexplored weighs num_unexplored x this in
  /// Eq. 5.21); the undiscovered part weighs num_undiscovered x candidate_share.
  double candidate_share = 1.0;
  double num_occupied_2d = 0.0;
  int unreachable_paths = 0;  ///< paths not found on the grid (straight line used instead)
};

/// A doorway of the room, in the room's frame (from the TopologicalMap).
struct RoomDoorway {
  int id = -1;
  slam::Pose2 pose;
};

/// The movement times of a visited room (5.5.7 "Times for movement"; object-independent,
/// so computed once per version of the room's maps): from the centre of mass of the room's
/// free cells to each doorway and between doorway pairs, path lengths over the navigation
/// map (inflated by robot_radius) divided by average_velocity; a pair the grid does not
/// connect uses the straight line (counted in unreachable_paths).
struct RoomMovement {
  std::vector<int> doorways;                      ///< doorway ids, in the given order
  std::vector<double> to_doorway_times;           ///< [s]
  std::vector<std::vector<double>> traverse_times;  ///< [s] symmetric, 0 on the diagonal
  int unreachable_paths = 0;
};
RoomMovement computeMovementTimes(const RoomSnapshot& room, const RoomRegion& region,
                                  const std::vector<RoomDoorway>& doorways,
                                  const RoomAttributeOptions& options);

/// Attributes of a visited room from its Object-Probability-Map and its movement times
/// (computeMovementTimes on the same snapshot, region and doorways).
RoomAttributes computeRoomAttributes(const ObjectProbabilityMap& opm, const RoomMovement& movement,
                                     int room_id, bool explored, int num_adjacent_rooms,
                                     const RoomObjectMatrix& kb_star, int object,
                                     const RoomAttributeOptions& options);

/// Attributes of a visited room from its snapshot and its Object-Probability-Map.
/// Movement times: path lengths over the navigation map (inflated by robot_radius) from
/// the centre of mass of the room's free cells to each doorway and between doorway pairs,
/// divided by average_velocity; a pair the grid does not connect uses the straight line
/// (counted in unreachable_paths).
RoomAttributes computeRoomAttributes(const RoomSnapshot& room, const RoomRegion& region,
                                     const ObjectProbabilityMap& opm, bool explored,
                                     int num_adjacent_rooms,
                                     const std::vector<RoomDoorway>& doorways,
                                     const RoomObjectMatrix& kb_star, int object,
                                     const RoomAttributeOptions& options);

/// Optimistic attributes of an unvisited room (5.5.7, "to encourage the robot to peek"):
/// Eq. 5.18-5.28 for a room with no explored cell whose room type is the one that best
/// fits the object (argmax_R KB*_{R,o}); movement times unvisited_to_doorway_time.
RoomAttributes unvisitedRoomAttributes(int room_id, int num_adjacent_rooms,
                                       const std::vector<int>& doorways,
                                       const RoomObjectMatrix& kb_star, int object,
                                       const RoomAttributeOptions& options);

}  // namespace hybrid_map
}  // namespace aos
