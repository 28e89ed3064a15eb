#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "omninav/mapping/grid_ray.h"
#include "omninav/mapping/tiled_grid.h"

namespace omninav::mapping {
namespace {

std::vector<CellIndex> Cells(const Eigen::Vector2d& o, double angle, double range) {
  std::vector<CellIndex> cells;
  for (GridRayIterator it(o, {std::cos(angle), std::sin(angle)}, range, 0.05); !it.done();
       it.Next()) {
    cells.push_back(it.cell());
  }
  return cells;
}

TEST(GridRayIteratorTest, AxisAlignedRayEntersEachCellAtItsBoundary) {
  GridRayIterator it({0.01, 0.02}, {1.0, 0.0}, 0.2, 0.05);
  std::vector<double> enters;
  std::vector<int> xs;
  for (; !it.done(); it.Next()) {
    EXPECT_EQ(it.cell().y, 0);
    xs.push_back(it.cell().x);
    enters.push_back(it.t_enter());
  }
  ASSERT_EQ(xs, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_NEAR(enters[1], 0.04, 1e-12);
  EXPECT_NEAR(enters[4], 0.19, 1e-12);
}

TEST(GridRayIteratorTest, DiagonalRayVisitsEveryCrossedCellInOrder) {
  // From (0.01, 0.03) at 30 degrees for 0.2 m, ending at (0.183, 0.13). Boundary
  // crossings: y = 0.05 at t = 0.04, x = 0.05 at 0.0462, x = 0.10 at 0.1039, y = 0.10 at
  // 0.14, x = 0.15 at 0.1617.
  const auto cells = Cells({0.01, 0.03}, M_PI / 6, 0.2);
  const std::vector<CellIndex> expected = {{0, 0}, {0, 1}, {1, 1}, {2, 1}, {2, 2}, {3, 2}};
  ASSERT_EQ(cells.size(), expected.size());
  for (size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i], expected[i]) << i;
}

// Started at a distance, the traversal is the walk from the origin less the cells it leaves
// before that distance: the same cells, entered and left at the same distances (to rounding),
// in every direction (the axes, the diagonals, negative cells) and from a boundary (not a
// corner: a ray through corners may pass either cell beside them).
TEST(GridRayIteratorTest, AStartedTraversalIsTheWalkBeyondItsStart) {
  const Eigen::Vector2d origins[] = {{0.01, 0.03}, {-1.234, 2.5}, {0.05, 0.0213}, {-0.024, -0.07}};
  int compared = 0;
  for (const Eigen::Vector2d& o : origins) {
    for (int a = 0; a < 360; a += 5) {
      const Eigen::Vector2d dir(std::cos(a * M_PI / 180.0), std::sin(a * M_PI / 180.0));
      for (double start : {0.0, 0.03, 0.05, 1.0, 2.857, 4.4, 6.0}) {
        std::vector<std::array<double, 4>> walked, started;
        // (A cell left within rounding of the start, or entered within rounding of the end,
        // may be in one list and not the other.)
        for (GridRayIterator it(o, dir, 4.5, 0.05); !it.done(); it.Next()) {
          if (it.t_exit() <= start + 1e-9 || it.t_enter() >= 4.5 - 1e-9) continue;
          walked.push_back({double(it.cell().x), double(it.cell().y), it.t_enter(), it.t_exit()});
        }
        for (GridRayIterator it(o, dir, 4.5, 0.05, start); !it.done(); it.Next()) {
          if (it.t_exit() <= start + 1e-9 || it.t_enter() >= 4.5 - 1e-9) continue;
          started.push_back({double(it.cell().x), double(it.cell().y), it.t_enter(), it.t_exit()});
        }
        ASSERT_EQ(walked.size(), started.size()) << a << " deg from " << start;
        for (size_t i = 0; i < walked.size(); ++i) {
          EXPECT_EQ(walked[i][0], started[i][0]);
          EXPECT_EQ(walked[i][1], started[i][1]);
          EXPECT_NEAR(walked[i][2], started[i][2], 1e-9);
          EXPECT_NEAR(walked[i][3], started[i][3], 1e-9);
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 100000);
}

TEST(GridRayIteratorTest, NegativeDirectionAndNegativeCells) {
  const auto cells = Cells({0.01, 0.01}, M_PI, 0.12);  // ends at x = -0.11, in cell -3
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0], (CellIndex{0, 0}));
  EXPECT_EQ(cells[1], (CellIndex{-1, 0}));
  EXPECT_EQ(cells[2], (CellIndex{-2, 0}));
  EXPECT_EQ(cells[3], (CellIndex{-3, 0}));
}

TEST(TiledGridTest, SparseStorageWithNegativeIndices) {
  TiledGrid<int> grid;
  EXPECT_EQ(grid.Get({5, 5}), 0);
  EXPECT_EQ(grid.tile_count(), 0u);
  grid.Mutable({-1, -1}) = 7;
  grid.Mutable({31, 31}) = 8;  // same 32x32 tile as (0, 0), another than (-1, -1)
  grid.Mutable({0, 0}) = 9;
  EXPECT_EQ(grid.Get({-1, -1}), 7);
  EXPECT_EQ(grid.Get({31, 31}), 8);
  EXPECT_EQ(grid.Get({0, 0}), 9);
  EXPECT_EQ(grid.tile_count(), 2u);
  const CellBox b = grid.Bounds();
  EXPECT_EQ(b.min.x, -32);
  EXPECT_EQ(b.max.x, 31);
  grid.Mutable({1000, -1000}) = 1;  // far away: one more tile, not a dense block
  EXPECT_EQ(grid.tile_count(), 3u);
  grid.EraseTilesOutside({{-40, -40}, {40, 40}});
  EXPECT_EQ(grid.tile_count(), 2u);
  EXPECT_EQ(grid.Get({1000, -1000}), 0);
  EXPECT_EQ(grid.Get({-1, -1}), 7);
}

// The dense tile index grows as the map does, in every direction, and every cell written
// reads back through it; after a window forgets, the index covers the kept tiles only.
TEST(TiledGridTest, EveryCellReadsBackAsTheIndexGrowsAndShrinks) {
  TiledGrid<int> grid;
  std::vector<CellIndex> written;
  for (int i = 0; i < 400; ++i) {  // a spiral walk out to about 300 cells from the origin
    const double a = 0.3 * i, r = 0.75 * i;
    const CellIndex c{static_cast<int>(r * std::cos(a)), static_cast<int>(r * std::sin(a))};
    grid.Mutable(c) = c.x * 1000 + c.y + 1;
    written.push_back(c);
  }
  for (const CellIndex& c : written) EXPECT_EQ(grid.Get(c), c.x * 1000 + c.y + 1);
  // The bounds are the written cells' block rounded out to whole tiles.
  CellBox cells{written[0], written[0]};
  for (const CellIndex& c : written) {
    cells.min.x = std::min(cells.min.x, c.x), cells.max.x = std::max(cells.max.x, c.x);
    cells.min.y = std::min(cells.min.y, c.y), cells.max.y = std::max(cells.max.y, c.y);
  }
  const auto floor32 = [](int v) { return (v >> 5) * 32; };  // down to a tile corner
  const CellBox b = grid.Bounds();
  EXPECT_EQ(b.min, (CellIndex{floor32(cells.min.x), floor32(cells.min.y)}));
  EXPECT_EQ(b.max, (CellIndex{floor32(cells.max.x) + 31, floor32(cells.max.y) + 31}));
  EXPECT_EQ(grid.Get({5000, 5000}), 0);
  EXPECT_EQ(grid.Get({-5000, 17}), 0);
  const size_t tiles_before = grid.tile_count();
  const size_t bytes_before = grid.MemoryBytes();
  grid.EraseTilesOutside({{-40, -40}, {40, 40}});
  EXPECT_LT(grid.tile_count(), tiles_before);
  EXPECT_LT(grid.MemoryBytes(), bytes_before / 4);
  for (const CellIndex& c : written) {
    const bool kept = c.x >= -64 && c.x < 64 && c.y >= -64 && c.y < 64;  // whole tiles
    if (!kept) {
      EXPECT_EQ(grid.Get(c), 0);
    } else if (std::abs(c.x) <= 40 && std::abs(c.y) <= 40) {
      EXPECT_EQ(grid.Get(c), c.x * 1000 + c.y + 1);
    }
  }
  EXPECT_EQ(grid.Bounds().min, (CellIndex{-64, -64}));
  EXPECT_EQ(grid.Bounds().max, (CellIndex{63, 63}));
  grid.Mutable({-900, 900}) = 5;  // outside the shrunk index: it grows again
  EXPECT_EQ(grid.Get({-900, 900}), 5);
  EXPECT_EQ(grid.Bounds().min, (CellIndex{-928, -64}));
  EXPECT_EQ(grid.Bounds().max, (CellIndex{63, 927}));
  EXPECT_EQ(grid.Get({0, 0}), 1);
}

TEST(WindowTest, RobotCentredWindowMovesByWholeCells) {
  const CellBox a = WindowAround({1.0, 2.0}, 200, 0.05);
  EXPECT_EQ(a.width(), 200);
  EXPECT_EQ(a.min.x, 20 - 100);
  EXPECT_EQ(a.min.y, 40 - 100);
  const CellBox b = WindowAround({1.049, 2.0}, 200, 0.05);  // still in cell 20
  EXPECT_EQ(b.min.x, a.min.x);
  const CellBox c = WindowAround({1.051, 2.0}, 200, 0.05);  // one cell on
  EXPECT_EQ(c.min.x, a.min.x + 1);
}

}  // namespace
}  // namespace omninav::mapping
