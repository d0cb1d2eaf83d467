// The TopologicalMap answer as it was computed before the per-room caches (commit b9369b7:
// computeObjectProbabilityMap in one piece, computeRoomAttributes with full Dijkstra runs,
// answerTopologicalMap without a cache), kept verbatim as the reference the fast path is
// compared with, value for value (test_answer_fast_path.cpp); since then only the candidate
// share of the room attributes (a count, and its use in Eq. 5.21) was added. Header-only, tests only.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "active_object_search/hybrid_map/grid_paths.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_region.h"
#include "active_object_search/hybrid_map/topological_map_answer.h"

namespace aos {
namespace hybrid_map {
namespace reference {

using slam::Pose2;

inline std::vector<double> pathLengths(const PathGrid& g, long source) {
  const std::size_t n = g.passable.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  if (source < 0 || static_cast<std::size_t>(source) >= n) return dist;
  const double straight = g.resolution, diagonal = g.resolution * std::sqrt(2.0);
  using Item = std::pair<double, long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[static_cast<std::size_t>(source)] = 0.0;
  queue.emplace(0.0, source);
  const int w = g.width, h = g.height;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const long j = static_cast<long>(yy) * w + xx;
        if (!g.passable[static_cast<std::size_t>(j)]) continue;
        const double nd = d + ((dx != 0 && dy != 0) ? diagonal : straight);
        if (nd < dist[static_cast<std::size_t>(j)]) {
          dist[static_cast<std::size_t>(j)] = nd;
          queue.emplace(nd, j);
        }
      }
  }
  return dist;
}

inline ObjectProbabilityMap computeObjectProbabilityMap(const RoomSnapshot& room,
                                                 const RoomRegion& region,
                                                 const RoomObjectMatrix& kb_star, int object,
                                                 const ObjectProbabilityOptions& options) {
  const std::string who = "Object-Probability-Map of room " + std::to_string(room.room_id);
  if (object < 0 || object >= kNumObjects)
    throw std::invalid_argument(who + ": object id " + std::to_string(object) +
                                " outside [0, " + std::to_string(kNumObjects) + ")");
  if (!room.object_map.empty() && room.object_id != object)
    throw std::invalid_argument(who + ": the snapshot holds the Object-Map of object " +
                                std::to_string(room.object_id) + ", not " +
                                std::to_string(object));
  const slam::TernaryMap& nav = room.navigation;
  const std::size_t ncells = nav.data.size();
  if (region.in_room.size() != ncells)
    throw std::invalid_argument(who + ": region does not match the navigation map");
  bool any_camera = false;
  for (std::uint8_t c : room.camera_seen) any_camera = any_camera || c;
  if (any_camera && room.room_types.size() != ncells * kNumRoomTypes)
    throw std::invalid_argument(who + ": room_types has " +
                                std::to_string(room.room_types.size()) + " values, expected " +
                                std::to_string(ncells * kNumRoomTypes));
  const VoxelGridGeometry& geo = room.voxels;
  if (geo.numVoxels() > 0 && !(geo.resolution > 0.0 && std::isfinite(geo.resolution)))
    throw std::invalid_argument(who + ": voxel resolution must be finite and > 0");
  if (!std::isfinite(geo.origin_x) || !std::isfinite(geo.origin_y) ||
      !std::isfinite(geo.origin_z))
    throw std::invalid_argument(who + ": voxel grid origin is not finite");
  if (geo.numVoxels() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument(who + ": voxel grid too large for 32-bit indexes");

  ObjectProbabilityMap out;
  out.room_id = room.room_id;
  out.object_id = object;
  out.geometry = geo;
  const std::size_t nv = geo.numVoxels(), ncol = geo.numColumns();
  out.data.assign(nv, 0.0f);
  out.update_counts.assign(nv, 0);
  out.data_2d.assign(ncol, 0.0f);
  out.explored_columns.assign(ncol, 0);

  // Eq. 5.10 over the room's camera-seen cells.
  std::vector<std::uint8_t> camera_in_room(ncells, 0);
  if (any_camera)
    for (std::size_t i = 0; i < ncells; ++i)
      camera_in_room[i] = room.camera_seen[i] && region.in_room[i];
  out.average_room_type = averageRoomType(room.room_types, camera_in_room, &out.camera_cells);
  if (nv == 0) return out;

  // Dense 3D layers.
  std::vector<float> p_occ(nv, -1.0f);  // -1: unknown
  std::vector<std::uint8_t> ground(nv, 0);
  for (const OccupancyVoxel& v : room.occupancy) {
    if (v.index >= nv)
      throw std::invalid_argument(who + ": occupancy voxel index " + std::to_string(v.index) +
                                  " outside the grid of " + std::to_string(nv));
    if (!(v.p_occ >= 0.0f && v.p_occ <= 1.0f))
      throw std::invalid_argument(who + ": occupancy voxel " + std::to_string(v.index) +
                                  " has P(occ) " + std::to_string(v.p_occ));
    p_occ[v.index] = v.p_occ;
    ground[v.index] = v.ground ? 1 : 0;
    out.update_counts[v.index] = v.updates;
  }
  std::vector<float> p_obj(nv, static_cast<float>(options.object_prior));
  for (const ObjectVoxel& v : room.object_map) {
    if (v.index >= nv)
      throw std::invalid_argument(who + ": object voxel index " + std::to_string(v.index) +
                                  " outside the grid of " + std::to_string(nv));
    if (!(v.p >= 0.0f && v.p <= 1.0f))
      throw std::invalid_argument(who + ": object voxel " + std::to_string(v.index) +
                                  " has probability " + std::to_string(v.p));
    p_obj[v.index] = v.p;
  }

  // 2D layers sampled at the column centres.
  const int sx = static_cast<int>(geo.size_x), sy = static_cast<int>(geo.size_y);
  std::vector<std::int64_t> nav_cell(ncol, -1);
  std::vector<std::uint8_t> cam_col(ncol, 0), want(ncol, 0);
  std::vector<float> rt_col(any_camera ? ncol * kNumRoomTypes : 0, 0.0f);
  for (int y = 0; y < sy; ++y)
    for (int x = 0; x < sx; ++x) {
      const std::size_t col = static_cast<std::size_t>(y) * sx + x;
      if (ncells == 0 || !(nav.resolution > 0.0)) continue;
      const double cx = geo.origin_x + (x + 0.5) * geo.resolution;
      const double cy = geo.origin_y + (y + 0.5) * geo.resolution;
      int ix = -1, iy = -1;
      if (!cellCoordinate(cx, nav.origin_x, nav.resolution, &ix) ||
          !cellCoordinate(cy, nav.origin_y, nav.resolution, &iy))
        continue;
      if (ix < 0 || iy < 0 || ix >= nav.width || iy >= nav.height) continue;
      const std::size_t c = static_cast<std::size_t>(iy) * nav.width + ix;
      if (!region.in_room[c]) continue;
      nav_cell[col] = static_cast<std::int64_t>(c);
      out.explored_columns[col] = 1;
      ++out.num_explored_columns;
      if (nav.data[c] == 100) ++out.num_occupied_columns;
      if (any_camera && room.camera_seen[c]) {
        cam_col[col] = 1;
        std::copy_n(&room.room_types[c * kNumRoomTypes], kNumRoomTypes,
                    &rt_col[col * kNumRoomTypes]);
      } else {
        want[col] = 1;
      }
    }
  // Eq. 5.11 for the explored columns the camera never saw.
  const std::vector<double> estimated =
      estimateRoomTypes(sx, sy, rt_col, cam_col, out.average_room_type,
                        options.gaussian_sigma / geo.resolution, want);

  // Eq. 5.13 per explored column.
  std::vector<double> a_col(ncol, 0.0);
  std::vector<double> p_room(kNumRoomTypes);
  for (std::size_t col = 0; col < ncol; ++col) {
    if (!out.explored_columns[col]) continue;
    const double* pr;
    if (cam_col[col]) {
      for (int r = 0; r < kNumRoomTypes; ++r) p_room[static_cast<std::size_t>(r)] =
          rt_col[col * kNumRoomTypes + static_cast<std::size_t>(r)];
      pr = p_room.data();
    } else {
      pr = &estimated[col * kNumRoomTypes];
    }
    a_col[col] = roomTypeObjectProbability(pr, kb_star, object);
  }
  // Candidate voxels (post-processing of 5.5.5), layer by layer for memory locality: the
  // 3D map's band below robot_height (above it points only clear, nothing is ever
  // occupied), never over a free navigation cell ("if there would be an object, the
  // robot would not be able to drive there"), not known free, not ground.
  std::vector<int> candidates(ncol, 0);
  for (std::uint32_t z = 0; z < geo.size_z; ++z) {
    const double zc = geo.origin_z + (z + 0.5) * geo.resolution;
    if (zc >= options.robot_height) break;
    for (std::size_t col = 0; col < ncol; ++col) {
      if (!out.explored_columns[col]) continue;
      const std::size_t i = col + ncol * z;
      const bool known = p_occ[i] >= 0.0f;
      const bool is_free = known && p_occ[i] < options.occupancy_threshold;
      const bool drivable = nav.data[static_cast<std::size_t>(nav_cell[col])] == 0;
      if ((known && ground[i]) || is_free || drivable) continue;
      out.data[i] = -1.0f;  // mark as candidate
      ++candidates[col];
    }
  }
  // a_c spread over the candidates, fused with the Object-Map (Eq. 5.14), floored.
  std::vector<double> a_v(ncol, 0.0), log_none(ncol, 0.0);
  for (std::size_t col = 0; col < ncol; ++col)
    if (candidates[col] > 0) a_v[col] = 1.0 - std::pow(1.0 - a_col[col], 1.0 / candidates[col]);
  for (std::uint32_t z = 0; z < geo.size_z; ++z)
    for (std::size_t col = 0; col < ncol; ++col) {
      const std::size_t i = col + ncol * z;
      if (out.data[i] != -1.0f) continue;
      const double occ = p_occ[i] >= 0.0f ? p_occ[i] : options.unknown_occupancy;
      const double b = unconditionalObjectProbability(p_obj[i], occ);  // Eq. 5.6
      const double p = std::max(fuseObjectProbability(a_v[col], b),    // Eq. 5.14
                                options.min_probability_factor * a_v[col]);
      out.data[i] = static_cast<float>(p);
      log_none[col] += std::log1p(-std::min(p, 1.0 - 1e-12));
    }
  for (std::size_t col = 0; col < ncol; ++col)
    if (candidates[col] > 0) out.data_2d[col] = static_cast<float>(-std::expm1(log_none[col]));
  for (std::size_t col = 0; col < ncol; ++col) out.num_candidate_columns += candidates[col] > 0;
  return out;
}

inline RoomAttributes computeRoomAttributes(const RoomSnapshot& room, const RoomRegion& region,
                                     const ObjectProbabilityMap& opm, bool explored,
                                     int num_adjacent_rooms,
                                     const std::vector<RoomDoorway>& doorways,
                                     const RoomObjectMatrix& kb_star, int object,
                                     const RoomAttributeOptions& options) {
  RoomAttributes a;
  a.room_id = room.room_id;
  a.visited = true;
  a.explored = explored;
  const RoomTypeDistribution& p_avg = opm.average_room_type;
  if (opm.camera_cells > 0) {
    a.room_type_probabilities.assign(p_avg.begin(), p_avg.end());
    a.dominant_room_type =
        static_cast<int>(std::max_element(p_avg.begin(), p_avg.end()) - p_avg.begin());
  }
  std::vector<WeightedProbability> cells;
  cells.reserve(opm.num_explored_columns + 2);
  for (std::size_t c = 0; c < opm.explored_columns.size(); ++c)
    if (opm.explored_columns[c]) cells.push_back({opm.data_2d[c], 1.0});
  a.num_explored = static_cast<double>(opm.num_explored_columns);
  a.num_unexplored = numUnexploredCells(explored, a.num_explored, options);
  a.num_undiscovered = numUndiscoveredCells(explored, p_avg, num_adjacent_rooms, options);
  a.candidate_share = candidateShare(a.num_explored,
                                     static_cast<double>(opm.num_candidate_columns), options);
  if (a.num_unexplored > 0.0 && a.candidate_share > 0.0)
    cells.push_back({unexploredCellProbability(p_avg, kb_star, object),
                     a.num_unexplored * a.candidate_share});
  if (a.num_undiscovered > 0.0)
    cells.push_back({undiscoveredCellProbability(kb_star, object),
                     a.num_undiscovered * options.candidate_share});
  a.object_probability = totalObjectProbability(cells);
  a.num_occupied_2d = static_cast<double>(opm.num_occupied_columns);
  a.search_time = fullSearchTime(explored, a.num_occupied_2d, options);
  a.expected_search_time = expectedSearchTime(cells, a.search_time, options.time_step).expected;

  // Movement times over the navigation map.
  const slam::TernaryMap& nav = room.navigation;
  double sx = 0.0, sy = 0.0;
  std::size_t nfree = 0;
  for (int y = 0; y < nav.height; ++y)
    for (int x = 0; x < nav.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * nav.width + x;
      if (!region.in_room[i] || nav.data[i] != 0) continue;
      sx += nav.origin_x + (x + 0.5) * nav.resolution;
      sy += nav.origin_y + (y + 0.5) * nav.resolution;
      ++nfree;
    }
  const double cx = nfree ? sx / nfree : room.robot_pose.x;
  const double cy = nfree ? sy / nfree : room.robot_pose.y;
  const PathGrid grid = inflatedFreeSpace(nav, options.robot_radius);
  const long centre = nearestPassable(grid, cx, cy, 2.0);
  std::vector<long> door_cells;
  for (const RoomDoorway& d : doorways) {
    a.doorways.push_back(d.id);
    door_cells.push_back(nearestPassable(grid, d.pose.x, d.pose.y, 0.5));
  }
  const std::size_t k = doorways.size();
  a.to_doorway_times.assign(k, 0.0);
  a.traverse_times.assign(k, std::vector<double>(k, 0.0));
  for (std::size_t i = 0; i < k; ++i) {
    const std::vector<double> dist =
        door_cells[i] >= 0 ? reference::pathLengths(grid, door_cells[i]) : std::vector<double>();
    auto length = [&](long cell, double x, double y) {
      if (cell >= 0 && !dist.empty() && std::isfinite(dist[static_cast<std::size_t>(cell)]))
        return dist[static_cast<std::size_t>(cell)];
      ++a.unreachable_paths;
      const double straight = std::hypot(x - doorways[i].pose.x, y - doorways[i].pose.y);
      return std::isfinite(straight) ? straight : 0.0;
    };
    a.to_doorway_times[i] = length(centre, cx, cy) / options.average_velocity;
    for (std::size_t j = i + 1; j < k; ++j) {
      const double t =
          length(door_cells[j], doorways[j].pose.x, doorways[j].pose.y) / options.average_velocity;
      a.traverse_times[i][j] = a.traverse_times[j][i] = t;
    }
  }
  return a;
}

inline TopologicalMapAnswer answerTopologicalMap(const TopologicalMap& map,
                                          const std::vector<const RoomSnapshot*>& snapshots,
                                          const RoomObjectMatrix& kb_star, int object,
                                          const ObjectProbabilityOptions& probability_options,
                                          const RoomAttributeOptions& attribute_options) {
  if (object < 0 || object >= kNumObjects)
    throw std::invalid_argument("TopologicalMap: object id " + std::to_string(object) +
                                " outside [0, " + std::to_string(kNumObjects) + ")");
  if (snapshots.size() != static_cast<std::size_t>(map.numRooms()))
    throw std::invalid_argument("TopologicalMap: " + std::to_string(snapshots.size()) +
                                " snapshots for " + std::to_string(map.numRooms()) + " rooms");
  TopologicalMapAnswer answer;
  answer.object_id = object;
  answer.current_room = map.currentRoom();
  for (const Room& room : map.rooms()) {
    const int adjacent = map.numAdjacentRooms(room.id);
    const RoomSnapshot* snap = snapshots[static_cast<std::size_t>(room.id)];
    if (!room.visited) {
      answer.rooms.push_back(unvisitedRoomAttributes(room.id, adjacent, room.doorways, kb_star,
                                                     object, attribute_options));
      continue;
    }
    if (!snap)
      throw std::invalid_argument("TopologicalMap: room " + std::to_string(room.id) +
                                  " was visited but has no snapshot");
    std::vector<RoomDoorway> doorways;
    
    for (int d : room.doorways) {
      const slam::Pose2 p = map.poseIn(d, room.id);
      doorways.push_back({d, p});
    }
    const RoomRegion region = hybrid_map::computeRoomRegion(*snap, probability_options);
    const ObjectProbabilityMap opm =
        reference::computeObjectProbabilityMap(*snap, region, kb_star, object, probability_options);
    RoomAttributes a = reference::computeRoomAttributes(*snap, region, opm, room.explored, adjacent,
                                             doorways, kb_star, object, attribute_options);
    a.room_id = room.id;
    ++answer.rooms_recomputed;
    answer.rooms.push_back(std::move(a));
  }
  const std::size_t nd = static_cast<std::size_t>(map.numDoorways());
  answer.traverse_times.assign(nd, std::vector<double>(nd, -1.0));
  for (std::size_t i = 0; i < nd; ++i) answer.traverse_times[i][i] = 0.0;
  for (const RoomAttributes& a : answer.rooms)
    for (std::size_t i = 0; i < a.doorways.size(); ++i)
      for (std::size_t j = 0; j < a.doorways.size(); ++j) {
        if (i == j) continue;
        double& t = answer.traverse_times[static_cast<std::size_t>(a.doorways[i])]
                                         [static_cast<std::size_t>(a.doorways[j])];
        if (t < 0.0 || a.traverse_times[i][j] < t) t = a.traverse_times[i][j];
      }
  return answer;
}

}  // namespace reference
}  // namespace hybrid_map
}  // namespace aos
