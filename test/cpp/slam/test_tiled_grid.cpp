#include <gtest/gtest.h>

#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/tiled_grid.h"

using namespace aos::slam;

TEST(TiledGrid, WorldToCellFloorsNegativeCoordinates) {
  TiledGrid g(0.05);
  EXPECT_EQ(g.worldToCell(0.01, 0.07).x, 0);
  EXPECT_EQ(g.worldToCell(0.01, 0.07).y, 1);
  EXPECT_EQ(g.worldToCell(-0.01, -0.051).x, -1);
  EXPECT_EQ(g.worldToCell(-0.01, -0.051).y, -2);
  EXPECT_NEAR(g.cellCentreX(-1), -0.025, 1e-12);
}

TEST(TiledGrid, UnknownUntilWrittenAndGrowsInEveryDirection) {
  TiledGrid g(0.1);
  EXPECT_EQ(g.cell(0, 0), nullptr);
  EXPECT_EQ(g.occupancy(0, 0), -1.0);
  g.mutableCell(3, 4).visits = 4;
  g.mutableCell(3, 4).hits = 1;
  g.mutableCell(-500, 700).visits = 1;  // far away, negative x: the grid grows
  EXPECT_DOUBLE_EQ(g.occupancy(3, 4), 0.25);
  EXPECT_DOUBLE_EQ(g.occupancy(-500, 700), 0.0);
  EXPECT_EQ(g.tileCount(), 2u);
  CellIndex lo, hi;
  ASSERT_TRUE(g.bounds(&lo, &hi));
  EXPECT_LE(lo.x, -500);
  EXPECT_GE(hi.y, 700);
  EXPECT_EQ(lo.x % TiledGrid::kTileSize, 0);
}

TEST(TiledGrid, CopiesShareTilesUntilWritten) {
  TiledGrid a(0.05);
  a.mutableCell(1, 1).visits = 2;
  a.mutableCell(100, 1).visits = 3;  // another tile
  TiledGrid b = a;
  EXPECT_TRUE(a.sharesTileWith(b, 1, 1));
  EXPECT_TRUE(a.sharesTileWith(b, 100, 1));
  EXPECT_EQ(a.sharedTileCount(), 2u);
  b.mutableCell(2, 2).visits = 9;  // copy on write of the first tile only
  EXPECT_FALSE(a.sharesTileWith(b, 1, 1));
  EXPECT_TRUE(a.sharesTileWith(b, 100, 1));
  EXPECT_EQ(a.cell(2, 2)->visits, 0);
  EXPECT_EQ(b.cell(2, 2)->visits, 9);
  EXPECT_EQ(b.cell(1, 1)->visits, 2);  // the copied tile kept its content
  // A tile no longer shared is written in place.
  const Cell* before = b.cell(2, 2);
  b.mutableCell(3, 3).visits = 1;
  EXPECT_EQ(b.cell(2, 2), before);
}

TEST(TernaryMap, ThresholdsOccupancy) {
  TiledGrid g(0.5);
  g.mutableCell(0, 0).visits = 4;
  g.mutableCell(0, 0).hits = 1;  // 0.25: not above occ_thresh -> free
  g.mutableCell(1, 0).visits = 3;
  g.mutableCell(1, 0).hits = 1;  // 0.33 -> occupied
  const TernaryMap m = toTernaryMap(g, 0.25);
  ASSERT_EQ(m.width, TiledGrid::kTileSize);
  EXPECT_DOUBLE_EQ(m.origin_x, 0.0);
  EXPECT_EQ(m.data[0], 0);
  EXPECT_EQ(m.data[1], 100);
  EXPECT_EQ(m.data[2], -1);
}
