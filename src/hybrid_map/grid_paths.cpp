#include "active_object_search/hybrid_map/grid_paths.h"

#include "active_object_search/hybrid_map/room_snapshot.h"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

namespace aos {
namespace hybrid_map {

PathGrid inflatedFreeSpace(const slam::TernaryMap& nav, double robot_radius) {
  PathGrid g;
  g.width = nav.width;
  g.height = nav.height;
  g.resolution = nav.resolution;
  g.origin_x = nav.origin_x;
  g.origin_y = nav.origin_y;
  const std::size_t n = nav.data.size();
  if (n != static_cast<std::size_t>(nav.width) * static_cast<std::size_t>(nav.height))
    throw std::invalid_argument("inflatedFreeSpace: navigation map size mismatch");
  g.passable.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) g.passable[i] = nav.data[i] == 0 ? 1 : 0;
  if (n == 0 || !(robot_radius > 0.0)) return g;
  const int r = static_cast<int>(std::floor(robot_radius / nav.resolution));
  std::vector<std::pair<int, int>> disk;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if ((dx * dx + dy * dy) * nav.resolution * nav.resolution <= robot_radius * robot_radius)
        disk.emplace_back(dx, dy);
  const int w = nav.width, h = nav.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (nav.data[static_cast<std::size_t>(y) * w + x] != 100) continue;
      for (const auto& d : disk) {
        const int xx = x + d.first, yy = y + d.second;
        if (xx >= 0 && yy >= 0 && xx < w && yy < h)
          g.passable[static_cast<std::size_t>(yy) * w + xx] = 0;
      }
    }
  return g;
}

long nearestPassable(const PathGrid& g, double x, double y, double max_radius) {
  if (g.passable.empty()) return -1;
  int cx = 0, cy = 0;
  if (!cellCoordinate(x, g.origin_x, g.resolution, &cx) ||
      !cellCoordinate(y, g.origin_y, g.resolution, &cy) || !(max_radius >= 0.0) ||
      !std::isfinite(max_radius))
    return -1;
  const int r = static_cast<int>(std::ceil(max_radius / g.resolution));
  long best = -1;
  double best_d2 = max_radius * max_radius;
  for (int yy = std::max(0, cy - r); yy <= std::min(g.height - 1, cy + r); ++yy)
    for (int xx = std::max(0, cx - r); xx <= std::min(g.width - 1, cx + r); ++xx) {
      const long i = static_cast<long>(yy) * g.width + xx;
      if (!g.passable[static_cast<std::size_t>(i)]) continue;
      const double dx = g.origin_x + (xx + 0.5) * g.resolution - x;
      const double dy = g.origin_y + (yy + 0.5) * g.resolution - y;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= best_d2) {
        if (d2 == best_d2 && best >= 0 && i > best) continue;
        best_d2 = d2;
        best = i;
      }
    }
  return best;
}

namespace {

// Dijkstra from `source`; with `targets` (a flag per cell, `left` of them set) it stops
// when the last one is settled.
std::vector<double> dijkstra(const PathGrid& g, long source, std::vector<std::uint8_t>* targets,
                             std::size_t left) {
  const std::size_t n = g.passable.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  if (source < 0 || static_cast<std::size_t>(source) >= n) return dist;
  const double straight = g.resolution, diagonal = g.resolution * std::sqrt(2.0);
  using Item = std::pair<double, long>;
  std::vector<Item> storage;
  storage.reserve(1024);
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue(std::greater<Item>(),
                                                                         std::move(storage));
  dist[static_cast<std::size_t>(source)] = 0.0;
  queue.emplace(0.0, source);
  const int w = g.width, h = g.height;
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    if (targets && (*targets)[static_cast<std::size_t>(i)]) {
      (*targets)[static_cast<std::size_t>(i)] = 0;
      if (--left == 0) break;
    }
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

}  // namespace

std::vector<double> pathLengths(const PathGrid& g, long source) {
  return dijkstra(g, source, nullptr, 0);
}

std::vector<double> pathLengths(const PathGrid& g, long source, const std::vector<long>& targets) {
  std::vector<std::uint8_t> flag(g.passable.size(), 0);
  std::size_t left = 0;
  for (long t : targets)
    if (t >= 0 && static_cast<std::size_t>(t) < flag.size() && !flag[static_cast<std::size_t>(t)]) {
      flag[static_cast<std::size_t>(t)] = 1;
      ++left;
    }
  if (left == 0) {  // nothing asked for: the source alone
    std::vector<double> dist(g.passable.size(), std::numeric_limits<double>::infinity());
    if (source >= 0 && static_cast<std::size_t>(source) < dist.size())
      dist[static_cast<std::size_t>(source)] = 0.0;
    return dist;
  }
  return dijkstra(g, source, &flag, left);
}

}  // namespace hybrid_map
}  // namespace aos
