#include "active_object_search/slam/tiled_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aos {
namespace slam {

TiledGrid::TiledGrid(double resolution)
    : resolution_(resolution), inv_resolution_(1.0 / resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("TiledGrid: resolution must be a positive number of metres");
}

void TiledGrid::reserve(int x0, int y0, int x1, int y1) {
  const int tx0 = x0 >> kTileBits, ty0 = y0 >> kTileBits;
  const int tx1 = x1 >> kTileBits, ty1 = y1 >> kTileBits;
  if (tiles_x_ > 0 && tx0 >= tile_x0_ && ty0 >= tile_y0_ && tx1 < tile_x0_ + tiles_x_ &&
      ty1 < tile_y0_ + tiles_y_)
    return;
  // Grow with a margin of a few tiles so that a robot driving along does not regrow the
  // tile index at every scan.
  constexpr int kMargin = 4;
  int nx0 = tx0 - kMargin, ny0 = ty0 - kMargin, nx1 = tx1 + kMargin, ny1 = ty1 + kMargin;
  if (tiles_x_ > 0) {
    nx0 = std::min(nx0, tile_x0_);
    ny0 = std::min(ny0, tile_y0_);
    nx1 = std::max(nx1, tile_x0_ + tiles_x_ - 1);
    ny1 = std::max(ny1, tile_y0_ + tiles_y_ - 1);
  }
  const int nw = nx1 - nx0 + 1, nh = ny1 - ny0 + 1;
  std::vector<std::shared_ptr<Tile>> grown(static_cast<std::size_t>(nw) * nh);
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx)
      grown[static_cast<std::size_t>(ty + tile_y0_ - ny0) * nw + (tx + tile_x0_ - nx0)] =
          std::move(tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx]);
  tiles_ = std::move(grown);
  tile_x0_ = nx0;
  tile_y0_ = ny0;
  tiles_x_ = nw;
  tiles_y_ = nh;
}

Cell& TiledGrid::mutableCell(int ix, int iy) {
  reserve(ix, iy, ix, iy);
  const int tx = (ix >> kTileBits) - tile_x0_;
  const int ty = (iy >> kTileBits) - tile_y0_;
  std::shared_ptr<Tile>& slot = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
  if (!slot)
    slot = std::make_shared<Tile>();
  else if (slot.use_count() > 1)
    slot = std::make_shared<Tile>(*slot);  // copy on write
  return slot->cells[((iy & kTileMask) << kTileBits) | (ix & kTileMask)];
}

bool TiledGrid::bounds(CellIndex* min_cell, CellIndex* max_cell) const {
  bool any = false;
  int mx0 = 0, my0 = 0, mx1 = 0, my1 = 0;
  for (int ty = 0; ty < tiles_y_; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      if (!tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx]) continue;
      const int cx = (tx + tile_x0_) * kTileSize, cy = (ty + tile_y0_) * kTileSize;
      if (!any) {
        mx0 = cx; my0 = cy; mx1 = cx + kTileSize - 1; my1 = cy + kTileSize - 1;
        any = true;
      } else {
        mx0 = std::min(mx0, cx);
        my0 = std::min(my0, cy);
        mx1 = std::max(mx1, cx + kTileSize - 1);
        my1 = std::max(my1, cy + kTileSize - 1);
      }
    }
  if (any) {
    *min_cell = {mx0, my0};
    *max_cell = {mx1, my1};
  }
  return any;
}

std::size_t TiledGrid::tileCount() const {
  return static_cast<std::size_t>(
      std::count_if(tiles_.begin(), tiles_.end(), [](const auto& t) { return t != nullptr; }));
}

std::size_t TiledGrid::sharedTileCount() const {
  return static_cast<std::size_t>(std::count_if(
      tiles_.begin(), tiles_.end(), [](const auto& t) { return t && t.use_count() > 1; }));
}

const std::shared_ptr<TiledGrid::Tile>* TiledGrid::tileSlot(int ix, int iy) const {
  const int tx = (ix >> kTileBits) - tile_x0_;
  const int ty = (iy >> kTileBits) - tile_y0_;
  if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_) return nullptr;
  return &tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
}

bool TiledGrid::sharesTileWith(const TiledGrid& other, int ix, int iy) const {
  const auto* a = tileSlot(ix, iy);
  const auto* b = other.tileSlot(ix, iy);
  return a && b && *a && *a == *b;
}

}  // namespace slam
}  // namespace aos
