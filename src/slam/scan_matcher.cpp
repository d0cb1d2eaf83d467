#include "active_object_search/slam/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aos {
namespace slam {

ScanMatcher::ScanMatcher(const ScanMatcherOptions& options) : options_(options) {
  if (!(options.sigma > 0.0) || !(options.lsigma > 0.0))
    throw std::invalid_argument("ScanMatcher: sigma and lsigma must be > 0");
  if (options.kernel_size < 0 || options.iterations < 0 || options.lskip < 0)
    throw std::invalid_argument("ScanMatcher: kernelSize, iterations and lskip must be >= 0");
  if (!(options.lstep > 0.0) || !(options.astep > 0.0))
    throw std::invalid_argument("ScanMatcher: lstep and astep must be > 0");
  if (!(options.max_urange > 0.0) || !(options.max_range > 0.0))
    throw std::invalid_argument("ScanMatcher: maxRange and maxUrange must be > 0");
}

PreparedScan ScanMatcher::prepare(const RangeScan& scan, double resolution) const {
  PreparedScan out;
  out.beams.reserve(scan.ranges.size());
  const Pose2& lp = options_.laser_pose;
  const double free_back = options_.free_cell_ratio * resolution;
  int skip = 0;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    // The skip counter runs over every beam, as in GMapping.
    const bool skipped = skip != 0;
    skip = skip >= options_.lskip ? 0 : skip + 1;
    double r = scan.ranges[i];
    if (!std::isfinite(r) || r <= 0.0 || r > options_.max_range) continue;
    PreparedScan::Beam b{};
    b.hit = r < options_.max_urange;
    b.match = b.hit && !skipped;
    if (!b.hit) r = options_.max_urange;
    const double a = lp.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const double c = std::cos(a), s = std::sin(a);
    b.hit_x = lp.x + r * c;
    b.hit_y = lp.y + r * s;
    b.free_x = lp.x + (r - free_back) * c;
    b.free_y = lp.y + (r - free_back) * s;
    if (b.match) ++out.matchable;
    out.beams.push_back(b);
  }
  return out;
}

template <bool kLikelihood>
MatchScore ScanMatcher::evaluateImpl(const TiledGrid& grid, const Pose2& pose,
                                     const PreparedScan& scan) const {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double inv_sigma = 1.0 / options_.sigma;
  const double inv_lsigma = 1.0 / options_.lsigma;
  const double no_hit = options_.null_likelihood * inv_lsigma;
  const double thr = options_.fullness_threshold;
  const int k = options_.kernel_size;
  const double res = grid.resolution();
  const bool any_hit = options_.match_any_hit;
  const bool free_test = options_.free_cell_test;
  // An obstacle cell for matching (hits > 0 implies visits > 0).
  auto obstacle = [&](const Cell* c) {
    return c != nullptr && c->hits > 0 && (any_hit || c->hits > thr * c->visits);
  };
  MatchScore out;
  for (const PreparedScan::Beam& b : scan.beams) {
    if (!b.match) continue;
    const double hx = pose.x + c * b.hit_x - s * b.hit_y;
    const double hy = pose.y + s * b.hit_x + c * b.hit_y;
    const double fx = pose.x + c * b.free_x - s * b.free_y;
    const double fy = pose.y + s * b.free_x + c * b.free_y;
    const CellIndex ih = grid.worldToCell(hx, hy);
    const CellIndex ifree = grid.worldToCell(fx, fy);
    const int dfx = ifree.x - ih.x, dfy = ifree.y - ih.y;
    double best = std::numeric_limits<double>::infinity();
    for (int yy = -k; yy <= k; ++yy) {
      for (int xx = -k; xx <= k; ++xx) {
        const int cx = ih.x + xx, cy = ih.y + yy;
        const Cell* cell = grid.cell(cx, cy);
        // occupancy > thr, written without a division
        if (!obstacle(cell)) continue;
        if (free_test) {
          const Cell* fcell = grid.cell(cx + dfx, cy + dfy);
          // free or unknown: occupancy < thr (hits-only maps: never hit)
          if (fcell != nullptr && fcell->hits > 0 &&
              (any_hit || !(fcell->hits < thr * fcell->visits)))
            continue;
        }
        const double mx = (cx + 0.5) * res + cell->sum_dx / cell->hits;
        const double my = (cy + 0.5) * res + cell->sum_dy / cell->hits;
        const double d2 = (hx - mx) * (hx - mx) + (hy - my) * (hy - my);
        best = std::min(best, d2);
      }
    }
    if (best < std::numeric_limits<double>::infinity()) {
      out.score += std::exp(-best * inv_sigma);
      ++out.matched;
      if (kLikelihood) out.log_likelihood += -best * inv_lsigma;
    } else if (kLikelihood) {
      out.log_likelihood += no_hit;
    }
  }
  return out;
}

MatchScore ScanMatcher::evaluate(const TiledGrid& grid, const Pose2& pose,
                                 const PreparedScan& scan) const {
  return evaluateImpl<true>(grid, pose, scan);
}

double ScanMatcher::scoreOnly(const TiledGrid& grid, const Pose2& pose,
                              const PreparedScan& scan) const {
  return evaluateImpl<false>(grid, pose, scan).score;
}

MatchResult ScanMatcher::optimize(const TiledGrid& grid, const Pose2& initial,
                                  const PreparedScan& scan) const {
  Pose2 current = initial;
  double current_score = scoreOnly(grid, current, scan);
  double ldelta = options_.lstep, adelta = options_.astep;
  double best_score = -1.0;
  int refinement = 0;
  do {
    if (best_score >= current_score) {
      ++refinement;
      ldelta *= 0.5;
      adelta *= 0.5;
    }
    best_score = current_score;
    Pose2 best_local = current;
    const Pose2 moves[6] = {{ldelta, 0, 0}, {-ldelta, 0, 0}, {0, ldelta, 0},
                            {0, -ldelta, 0}, {0, 0, adelta}, {0, 0, -adelta}};
    for (const Pose2& m : moves) {
      const Pose2 candidate{current.x + m.x, current.y + m.y, wrapAngle(current.theta + m.theta)};
      const double sc = scoreOnly(grid, candidate, scan);
      if (sc > current_score) {
        current_score = sc;
        best_local = candidate;
      }
    }
    current = best_local;
  } while (current_score > best_score || refinement < options_.iterations);
  return {current, best_score};
}

void ScanMatcher::registerScan(TiledGrid* grid, const Pose2& pose, const PreparedScan& scan) const {
  if (scan.beams.empty()) return;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Pose2& lp = options_.laser_pose;
  const double ox = pose.x + c * lp.x - s * lp.y, oy = pose.y + s * lp.x + c * lp.y;
  const CellIndex o = grid->worldToCell(ox, oy);
  const double res = grid->resolution();
  // Grow the grid once for the whole scan.
  int x0 = o.x, y0 = o.y, x1 = o.x, y1 = o.y;
  std::vector<std::pair<double, double>> ends;
  ends.reserve(scan.beams.size());
  for (const PreparedScan::Beam& b : scan.beams) {
    const double hx = pose.x + c * b.hit_x - s * b.hit_y;
    const double hy = pose.y + s * b.hit_x + c * b.hit_y;
    ends.emplace_back(hx, hy);
    const CellIndex e = grid->worldToCell(hx, hy);
    x0 = std::min(x0, e.x); y0 = std::min(y0, e.y);
    x1 = std::max(x1, e.x); y1 = std::max(y1, e.y);
  }
  grid->reserve(x0, y0, x1, y1);
  for (std::size_t bi = 0; bi < scan.beams.size(); ++bi) {
    const auto [hx, hy] = ends[bi];
    const CellIndex e = grid->worldToCell(hx, hy);
    // Bresenham line from the laser cell to the end cell; every cell but the last is crossed.
    int x = o.x, y = o.y;
    const int dx = std::abs(e.x - o.x), dy = -std::abs(e.y - o.y);
    const int sx = o.x < e.x ? 1 : -1, sy = o.y < e.y ? 1 : -1;
    int err = dx + dy;
    while (x != e.x || y != e.y) {
      ++grid->mutableCell(x, y).visits;
      const int e2 = 2 * err;
      if (e2 >= dy) { err += dy; x += sx; }
      if (e2 <= dx) { err += dx; y += sy; }
    }
    if (scan.beams[bi].hit) {
      Cell& cell = grid->mutableCell(e.x, e.y);
      ++cell.hits;
      ++cell.visits;
      cell.sum_dx += static_cast<float>(hx - (e.x + 0.5) * res);
      cell.sum_dy += static_cast<float>(hy - (e.y + 0.5) * res);
    }
  }
}

}  // namespace slam
}  // namespace aos
