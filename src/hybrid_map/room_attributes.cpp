#include "active_object_search/hybrid_map/room_attributes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "active_object_search/hybrid_map/grid_paths.h"

namespace aos {
namespace hybrid_map {
namespace {

double logNone(double p) { return std::log1p(-std::min(p, 1.0 - 1e-15)); }

}  // namespace

// Eq. 5.17 / 5.21.
double totalObjectProbability(const std::vector<WeightedProbability>& cells) {
  double log_none = 0.0;
  for (const WeightedProbability& c : cells) log_none += c.count * logNone(c.p);
  return -std::expm1(log_none);
}

// Eq. 5.18.
double numUnexploredCells(bool explored, double num_explored, const RoomAttributeOptions& o) {
  if (explored) return 0.0;
  return std::max(static_cast<double>(o.n_room) - num_explored, static_cast<double>(o.n_min));
}

// Eq. 5.19.
double unexploredCellProbability(const RoomTypeDistribution& p_avg, const RoomObjectMatrix& kb_star,
                                 int object) {
  return roomTypeObjectProbability(p_avg.data(), kb_star, object);
}

double adjacentRooms(int room_type, const RoomAttributeOptions& o) {
  return room_type == o.corridor_room_type ? o.n_adj_corridor : o.n_adj_other;
}

// Eq. 5.20.
double numUndiscoveredCells(bool explored, const RoomTypeDistribution& p_avg,
                            int num_discovered_adjacent, const RoomAttributeOptions& o) {
  if (explored) return 0.0;
  double expected_adjacent = 0.0;
  for (int r = 0; r < kNumRoomTypes; ++r)
    expected_adjacent += p_avg[static_cast<std::size_t>(r)] * adjacentRooms(r, o);
  return std::max(expected_adjacent - num_discovered_adjacent, 0.0) * o.n_room;
}

double undiscoveredCellProbability(const RoomObjectMatrix& kb_star, int object) {
  RoomTypeDistribution uniform;
  uniform.fill(1.0 / kNumRoomTypes);
  return unexploredCellProbability(uniform, kb_star, object);
}

// Beyond the thesis: Eq. 5.18 and 5.20 count every column of a room, floor included, while
// the explored part's free floor holds probability 0 (5.5.5), so an unexplored column
// weighs as this share of one.
double candidateShare(double num_explored, double num_candidate, const RoomAttributeOptions& o) {
  if (o.candidate_share_measured && num_explored > 0.0 &&
      num_explored >= static_cast<double>(o.n_min))
    return std::clamp(num_candidate / num_explored, 0.0, 1.0);
  return o.candidate_share;
}

// Eq. 5.22.
double fullSearchTime(bool explored, double num_occupied_2d, const RoomAttributeOptions& o) {
  if (explored) return num_occupied_2d * o.t_c;
  return std::max(o.t_room, num_occupied_2d * o.t_c + o.t_min);
}

// Eq. 5.27-5.28.
SearchTimeDistribution expectedSearchTime(std::vector<WeightedProbability> cells,
                                          double full_search_time, double time_step) {
  if (!(time_step > 0.0)) throw std::invalid_argument("expectedSearchTime: time_step <= 0");
  if (!(full_search_time >= 0.0))
    throw std::invalid_argument("expectedSearchTime: negative full search time");
  std::stable_sort(cells.begin(), cells.end(),
                   [](const WeightedProbability& a, const WeightedProbability& b) {
                     return a.p > b.p;
                   });
  double total = 0.0;
  for (const WeightedProbability& c : cells) total += std::max(c.count, 0.0);
  SearchTimeDistribution out;
  const int steps = full_search_time > 0.0
                        ? std::max(1, static_cast<int>(std::ceil(full_search_time / time_step - 1e-9)))
                        : 1;
  std::size_t next = 0;
  double left_in_cell = cells.empty() ? 0.0 : std::max(cells[0].count, 0.0);
  double survive = 1.0, expected = 0.0, previous_end = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double end = std::min((i + 1) * time_step, full_search_time);
    double capacity = (i == steps - 1) ? std::numeric_limits<double>::infinity()
                      : full_search_time > 0.0 ? total * (end - previous_end) / full_search_time
                                               : total;
    double log_none = 0.0;
    while (next < cells.size() && capacity > 0.0) {
      const double take = std::min(capacity, left_in_cell);
      log_none += take * logNone(cells[next].p);
      capacity -= take;
      left_in_cell -= take;
      if (left_in_cell <= 1e-12) {
        ++next;
        left_in_cell = next < cells.size() ? std::max(cells[next].count, 0.0) : 0.0;
      }
    }
    const double q = -std::expm1(log_none);
    const double p_i = survive * q;
    survive *= 1.0 - q;
    out.step_end.push_back(end);
    out.step_probability.push_back(p_i);
    expected += p_i * end;
    previous_end = end;
  }
  out.object_probability = 1.0 - survive;
  out.expected = expected + survive * full_search_time;
  return out;
}

RoomMovement computeMovementTimes(const RoomSnapshot& room, const RoomRegion& region,
                                  const std::vector<RoomDoorway>& doorways,
                                  const RoomAttributeOptions& options) {
  RoomMovement m;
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
    m.doorways.push_back(d.id);
    door_cells.push_back(nearestPassable(grid, d.pose.x, d.pose.y, 0.5));
  }
  const std::size_t k = doorways.size();
  m.to_doorway_times.assign(k, 0.0);
  m.traverse_times.assign(k, std::vector<double>(k, 0.0));
  for (std::size_t i = 0; i < k; ++i) {
    // Dijkstra from doorway i, stopped once the centre and the later doorways are settled
    std::vector<long> targets{centre};
    for (std::size_t j = i + 1; j < k; ++j) targets.push_back(door_cells[j]);
    const std::vector<double> dist =
        door_cells[i] >= 0 ? pathLengths(grid, door_cells[i], targets) : std::vector<double>();
    auto length = [&](long cell, double x, double y) {
      if (cell >= 0 && !dist.empty() && std::isfinite(dist[static_cast<std::size_t>(cell)]))
        return dist[static_cast<std::size_t>(cell)];
      ++m.unreachable_paths;
      const double straight = std::hypot(x - doorways[i].pose.x, y - doorways[i].pose.y);
      return std::isfinite(straight) ? straight : 0.0;
    };
    m.to_doorway_times[i] = length(centre, cx, cy) / options.average_velocity;
    for (std::size_t j = i + 1; j < k; ++j) {
      const double t =
          length(door_cells[j], doorways[j].pose.x, doorways[j].pose.y) / options.average_velocity;
      m.traverse_times[i][j] = m.traverse_times[j][i] = t;
    }
  }
  return m;
}

RoomAttributes computeRoomAttributes(const ObjectProbabilityMap& opm, const RoomMovement& movement,
                                     int room_id, bool explored, int num_adjacent_rooms,
                                     const RoomObjectMatrix& kb_star, int object,
                                     const RoomAttributeOptions& options) {
  RoomAttributes a;
  a.room_id = room_id;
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
  a.object_probability = totalObjectProbability(cells);  // Eq. 5.21
  a.num_occupied_2d = static_cast<double>(opm.num_occupied_columns);
  a.search_time = fullSearchTime(explored, a.num_occupied_2d, options);
  a.expected_search_time = expectedSearchTime(std::move(cells), a.search_time, options.time_step).expected;
  // Movement times over the navigation map.
  a.doorways = movement.doorways;
  a.to_doorway_times = movement.to_doorway_times;
  a.traverse_times = movement.traverse_times;
  a.unreachable_paths = movement.unreachable_paths;
  return a;
}

RoomAttributes computeRoomAttributes(const RoomSnapshot& room, const RoomRegion& region,
                                     const ObjectProbabilityMap& opm, bool explored,
                                     int num_adjacent_rooms,
                                     const std::vector<RoomDoorway>& doorways,
                                     const RoomObjectMatrix& kb_star, int object,
                                     const RoomAttributeOptions& options) {
  return computeRoomAttributes(opm, computeMovementTimes(room, region, doorways, options),
                               room.room_id, explored, num_adjacent_rooms, kb_star, object,
                               options);
}

RoomAttributes unvisitedRoomAttributes(int room_id, int num_adjacent_rooms,
                                       const std::vector<int>& doorways,
                                       const RoomObjectMatrix& kb_star, int object,
                                       const RoomAttributeOptions& options) {
  if (object < 0 || object >= kNumObjects)
    throw std::invalid_argument("unvisitedRoomAttributes: object id " + std::to_string(object));
  RoomAttributes a;
  a.room_id = room_id;
  int best = 0;
  for (int r = 1; r < kNumRoomTypes; ++r)
    if (kb_star.at(r, object) > kb_star.at(best, object)) best = r;
  RoomTypeDistribution p_avg{};
  p_avg[static_cast<std::size_t>(best)] = 1.0;
  std::vector<WeightedProbability> cells;
  a.num_unexplored = numUnexploredCells(false, 0.0, options);
  a.num_undiscovered = numUndiscoveredCells(false, p_avg, num_adjacent_rooms, options);
  a.candidate_share = options.candidate_share;
  cells.push_back({unexploredCellProbability(p_avg, kb_star, object),
                   a.num_unexplored * a.candidate_share});
  if (a.num_undiscovered > 0.0)
    cells.push_back({undiscoveredCellProbability(kb_star, object),
                     a.num_undiscovered * options.candidate_share});
  a.object_probability = totalObjectProbability(cells);  // Eq. 5.21
  a.search_time = fullSearchTime(false, 0.0, options);
  a.expected_search_time = expectedSearchTime(cells, a.search_time, options.time_step).expected;
  a.doorways = doorways;
  a.to_doorway_times.assign(doorways.size(), options.unvisited_to_doorway_time);
  a.traverse_times.assign(doorways.size(),
                          std::vector<double>(doorways.size(), 2.0 * options.unvisited_to_doorway_time));
  for (std::size_t i = 0; i < doorways.size(); ++i) a.traverse_times[i][i] = 0.0;
  return a;
}

}  // namespace hybrid_map
}  // namespace aos
