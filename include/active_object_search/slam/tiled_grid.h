// Occupancy grid made of fixed-size square tiles held by std::shared_ptr.
//
// Copying a TiledGrid copies only the tile pointers: the copies share every tile until one
// of them writes to it (copy-on-write), so the particles of the filter, which mostly agree
// about the map, share most of their memory. The grid grows in whole tiles as the robot
// explores; cell indices are global (cell (0, 0) has its corner at the world origin), so
// growing never moves a cell.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace aos {
namespace slam {

/// One grid cell: GMapping's "point accumulator" (hits, visits, mean of the hit points).
struct Cell {
  float sum_dx = 0.0f;   ///< sum of hit x offsets from the cell centre [m]
  float sum_dy = 0.0f;   ///< sum of hit y offsets from the cell centre [m]
  std::int32_t hits = 0;
  std::int32_t visits = 0;  ///< beams that ended in or passed through the cell
};

struct CellIndex {
  int x = 0;
  int y = 0;
};

class TiledGrid {
 public:
  static constexpr int kTileBits = 5;
  static constexpr int kTileSize = 1 << kTileBits;  // 32 x 32 cells a tile
  static constexpr int kTileMask = kTileSize - 1;
  struct Tile {
    Cell cells[kTileSize * kTileSize];
  };

  /// resolution: cell edge [m] (GMapping's `delta`).
  explicit TiledGrid(double resolution = 0.05);

  double resolution() const { return resolution_; }

  CellIndex worldToCell(double x, double y) const {
    return {static_cast<int>(std::floor(x * inv_resolution_)),
            static_cast<int>(std::floor(y * inv_resolution_))};
  }
  double cellCentreX(int ix) const { return (ix + 0.5) * resolution_; }
  double cellCentreY(int iy) const { return (iy + 0.5) * resolution_; }

  /// The cell, or nullptr where nothing was ever written (unknown).
  const Cell* cell(int ix, int iy) const {
    const int tx = (ix >> kTileBits) - tile_x0_;
    const int ty = (iy >> kTileBits) - tile_y0_;
    if (static_cast<unsigned>(tx) >= static_cast<unsigned>(tiles_x_) ||
        static_cast<unsigned>(ty) >= static_cast<unsigned>(tiles_y_))
      return nullptr;
    const Tile* t = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx].get();
    if (t == nullptr) return nullptr;
    return &t->cells[((iy & kTileMask) << kTileBits) | (ix & kTileMask)];
  }

  /// Writable cell; grows the grid, creates the tile, or copies a shared tile first.
  Cell& mutableCell(int ix, int iy);

  /// Makes sure the cell rectangle [x0, x1] x [y0, y1] lies inside the tile bounds.
  void reserve(int x0, int y0, int x1, int y1);

  /// Occupancy probability hits/visits, or -1 for an unknown cell.
  double occupancy(int ix, int iy) const {
    const Cell* c = cell(ix, iy);
    if (c == nullptr || c->visits == 0) return -1.0;
    return static_cast<double>(c->hits) / c->visits;
  }

  /// Cell bounds of the allocated tiles, inclusive; false when the grid is empty.
  bool bounds(CellIndex* min_cell, CellIndex* max_cell) const;

  std::size_t tileCount() const;  ///< allocated tiles
  /// Tiles this grid shares with another grid (reference count above one).
  std::size_t sharedTileCount() const;
  /// True when both grids hold the very same tile object at this cell's tile.
  bool sharesTileWith(const TiledGrid& other, int ix, int iy) const;

 private:
  const std::shared_ptr<Tile>* tileSlot(int ix, int iy) const;

  double resolution_;
  double inv_resolution_;
  int tile_x0_ = 0, tile_y0_ = 0;  // tile coordinates of tiles_[0]
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::shared_ptr<Tile>> tiles_;
};

}  // namespace slam
}  // namespace aos
