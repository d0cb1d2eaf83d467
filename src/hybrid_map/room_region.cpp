#include "active_object_search/hybrid_map/room_region.h"

#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace aos {
namespace hybrid_map {

using slam::Pose2;

std::vector<std::uint8_t> seenMask(const RoomSnapshot& room) {
  const slam::TernaryMap& nav = room.navigation;
  const std::size_t n = static_cast<std::size_t>(nav.width) * static_cast<std::size_t>(nav.height);
  if (nav.width < 0 || nav.height < 0 || nav.data.size() != n)
    throw std::invalid_argument("room " + std::to_string(room.room_id) + ": navigation map " +
                                std::to_string(nav.width) + " x " + std::to_string(nav.height) +
                                " has " + std::to_string(nav.data.size()) + " cells");
  if (!room.lidar_seen.empty() && room.lidar_seen.size() != n)
    throw std::invalid_argument("room " + std::to_string(room.room_id) + ": lidar_seen has " +
                                std::to_string(room.lidar_seen.size()) + " cells, expected " +
                                std::to_string(n));
  if (!room.camera_seen.empty() && room.camera_seen.size() != n)
    throw std::invalid_argument("room " + std::to_string(room.room_id) + ": camera_seen has " +
                                std::to_string(room.camera_seen.size()) + " cells, expected " +
                                std::to_string(n));
  std::vector<std::uint8_t> seen(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool lidar = room.lidar_seen.empty() ? nav.data[i] != -1 : room.lidar_seen[i] != 0;
    const bool camera = !room.camera_seen.empty() && room.camera_seen[i] != 0;
    seen[i] = (lidar || camera) ? 1 : 0;
  }
  return seen;
}

RoomRegion computeRoomRegion(const RoomSnapshot& room, const ObjectProbabilityOptions& options) {
  const slam::TernaryMap& nav = room.navigation;
  const std::vector<std::uint8_t> seen = seenMask(room);
  RoomRegion region;
  region.width = nav.width;
  region.height = nav.height;
  const int w = nav.width, h = nav.height;
  const std::size_t n = seen.size();
  region.in_room.assign(n, 0);
  if (n == 0) return region;
  if (!(nav.resolution > 0.0) || !std::isfinite(nav.resolution) ||
      !std::isfinite(nav.origin_x) || !std::isfinite(nav.origin_y))
    throw std::invalid_argument("room " + std::to_string(room.room_id) +
                                ": navigation resolution must be finite and > 0, origin finite");
  const double res = nav.resolution;
  auto centre = [&](int ix, int iy) {
    return std::pair<double, double>{nav.origin_x + (ix + 0.5) * res,
                                     nav.origin_y + (iy + 0.5) * res};
  };
  // false for a non-finite or absurdly distant position (cell untouched)
  auto cellOf = [&](double x, double y, int* ix, int* iy) {
    return cellCoordinate(x, nav.origin_x, res, ix) && cellCoordinate(y, nav.origin_y, res, iy);
  };
  auto finitePose = [](const Pose2& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
  };

  // Virtual walls across the doorways (two cells thick, so 4-connected fills stop).
  std::vector<std::uint8_t> blocked(n, 0);
  const double hw = options.doorway_block_half_width;
  for (const SnapshotDoorway& d : room.doorways) {
    const double reach = hw + 2.0 * res;
    int x0, y0, x1, y1;
    if (!finitePose(d.pose) || !cellOf(d.pose.x - reach, d.pose.y - reach, &x0, &y0) ||
        !cellOf(d.pose.x + reach, d.pose.y + reach, &x1, &y1))
      continue;
    for (int iy = std::max(0, y0); iy <= std::min(h - 1, y1); ++iy)
      for (int ix = std::max(0, x0); ix <= std::min(w - 1, x1); ++ix) {
        const auto c = centre(ix, iy);
        const Pose2 r = slam::relative(d.pose, Pose2{c.first, c.second, 0.0});
        if (std::fabs(r.x) <= res && std::fabs(r.y) <= hw) {
          std::uint8_t& b = blocked[static_cast<std::size_t>(iy) * w + ix];
          b = (r.x <= 0.0 && b != 2) ? 1 : 2;  // 1: room side of the line, 2: beyond it
        }
      }
  }
  auto passable = [&](std::size_t i) { return seen[i] && nav.data[i] != 100 && !blocked[i]; };

  // Seeds inside the room.
  std::vector<Pose2> seeds;
  for (const SnapshotDoorway& d : room.doorways)
    if (finitePose(d.pose))
      seeds.push_back(slam::compose(d.pose, Pose2{-options.doorway_seed_offset, 0.0, 0.0}));
  bool robot_inside = finitePose(room.robot_pose);
  for (const SnapshotDoorway& d : room.doorways) {
    if (!finitePose(d.pose)) continue;
    const Pose2 r = slam::relative(d.pose, room.robot_pose);
    if (r.x > 0.0 && std::hypot(r.x, r.y) < 1.5) robot_inside = false;
  }
  if (robot_inside) seeds.push_back(room.robot_pose);

  std::deque<std::size_t> queue;
  const int search = static_cast<int>(std::ceil(0.5 / res));
  for (const Pose2& s : seeds) {
    int sx, sy;
    if (!cellOf(s.x, s.y, &sx, &sy)) continue;
    // The nearest passable cell within 0.5 m (square rings).
    bool found = false;
    for (int ring = 0; ring <= search && !found; ++ring)
      for (int dy = -ring; dy <= ring && !found; ++dy)
        for (int dx = -ring; dx <= ring && !found; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
          const int x = sx + dx, y = sy + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          if (!passable(i)) continue;
          found = true;
          if (!region.in_room[i]) {
            region.in_room[i] = 1;
            queue.push_back(i);
          }
        }
  }
  region.seeded = !queue.empty();
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
      const std::size_t j = static_cast<std::size_t>(ny[k]) * w + nx[k];
      if (region.in_room[j] || !passable(j)) continue;
      region.in_room[j] = 1;
      queue.push_back(j);
    }
  }

  // The room side of each virtual wall belongs to the room (its far side never does).
  for (std::size_t i = 0; i < n; ++i)
    if (region.in_room[i]) queue.push_back(i);
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
      const std::size_t j = static_cast<std::size_t>(ny[k]) * w + nx[k];
      if (region.in_room[j] || blocked[j] != 1 || !seen[j] || nav.data[j] == 100) continue;
      region.in_room[j] = 1;
      queue.push_back(j);
    }
  }

  // Occupied cells next to the room, reached through occupied cells (8-connected).
  const int max_steps = static_cast<int>(std::floor(options.room_occupied_margin / res + 1e-9));
  std::vector<int> steps(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (region.in_room[i]) {
      steps[i] = 0;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    if (steps[i] >= max_steps) continue;
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if ((dx == 0 && dy == 0) || xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const std::size_t j = static_cast<std::size_t>(yy) * w + xx;
        if (steps[j] >= 0 || nav.data[j] != 100) continue;
        steps[j] = steps[i] + 1;
        region.in_room[j] = 1;
        queue.push_back(j);
      }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!region.in_room[i]) continue;
    ++region.num_cells;
    if (nav.data[i] == 0) ++region.num_free;
    if (nav.data[i] == 100) ++region.num_occupied;
  }
  return region;
}

}  // namespace hybrid_map
}  // namespace aos
