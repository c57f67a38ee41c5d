#include "base/tiles.h"

#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <stdexcept>
#include <chrono>
#include <thread>
#include <vector>

namespace impasto {
namespace {

bool overlaps(const PixelRect& r, int x0, int y0, int x1, int y1) {
  return std::max(r.x0, x0) < std::min(r.x1(), x1) && std::max(r.y0, y0) < std::min(r.y1(), y1);
}

TEST(TileGrid, TilesCoverWindowExactlyOnce) {
  for (const PixelRect window : {PixelRect{0, 0, 64, 64}, PixelRect{3, 5, 37, 23},
                                 PixelRect{11, 2, 1, 17}, PixelRect{0, 0, 129, 65}}) {
    for (const int tile_size : {1, 7, 16, 64, 200}) {
      const TileGrid grid(window, tile_size);
      std::vector<int> covered(size_t(window.width) * size_t(window.height), 0);
      for (int t = 0; t < grid.tile_count(); ++t) {
        const PixelRect tile = grid.tile(t);
        ASSERT_FALSE(tile.empty());
        EXPECT_LE(tile.width, tile_size);
        EXPECT_LE(tile.height, tile_size);
        ASSERT_GE(tile.x0, window.x0);
        ASSERT_GE(tile.y0, window.y0);
        ASSERT_LE(tile.x1(), window.x1());
        ASSERT_LE(tile.y1(), window.y1());
        // Row-major from the bottom-left of the window.
        EXPECT_EQ(tile.x0, window.x0 + (t % grid.columns()) * tile_size);
        EXPECT_EQ(tile.y0, window.y0 + (t / grid.columns()) * tile_size);
        for (int y = tile.y0; y < tile.y1(); ++y)
          for (int x = tile.x0; x < tile.x1(); ++x)
            ++covered[size_t(y - window.y0) * size_t(window.width) + size_t(x - window.x0)];
      }
      for (const int c : covered) ASSERT_EQ(c, 1) << "tile size " << tile_size;
      EXPECT_EQ(grid.columns(), (window.width + tile_size - 1) / tile_size);
      EXPECT_EQ(grid.rows(), (window.height + tile_size - 1) / tile_size);
    }
  }
}

TEST(TileGrid, EmptyWindowHasNoTiles) {
  const TileGrid grid(PixelRect{4, 4, 0, 10}, 8);
  EXPECT_EQ(grid.tile_count(), 0);
}

TEST(TileGrid, InvalidTileSizeThrows) {
  EXPECT_THROW(TileGrid(PixelRect{0, 0, 10, 10}, 0), std::invalid_argument);
  EXPECT_THROW(TileGrid(PixelRect{0, 0, 10, 10}, -3), std::invalid_argument);
}

TEST(TileGrid, TilesOverlappingIsExact) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> corner(-30, 90), size(-3, 40);
  for (const int tile_size : {1, 5, 16}) {
    const TileGrid grid(PixelRect{3, 5, 57, 43}, tile_size);
    for (int trial = 0; trial < 300; ++trial) {
      const int x0 = corner(rng), y0 = corner(rng);
      const int x1 = x0 + size(rng), y1 = y0 + size(rng);
      int c0, c1, r0, r1;
      grid.tiles_overlapping(x0, y0, x1, y1, c0, c1, r0, r1);
      for (int t = 0; t < grid.tile_count(); ++t) {
        const int column = t % grid.columns(), row = t / grid.columns();
        const bool reported = column >= c0 && column <= c1 && row >= r0 && row <= r1;
        ASSERT_EQ(reported, overlaps(grid.tile(t), x0, y0, x1, y1))
            << "box [" << x0 << "," << x1 << ")x[" << y0 << "," << y1 << ") tile " << t;
      }
      if (c0 <= c1) {
        EXPECT_GE(c0, 0);
        EXPECT_LT(c1, grid.columns());
        EXPECT_GE(r0, 0);
        EXPECT_LT(r1, grid.rows());
      }
    }
  }
}

TEST(ParallelForTiles, VisitsEveryIndexOnce) {
  std::vector<std::atomic<int>> visits(300);
  parallel_for_tiles(40, 200, [&](int i) { visits[size_t(i)].fetch_add(1); });
  for (int i = 0; i < 300; ++i) EXPECT_EQ(visits[size_t(i)].load(), i >= 40 && i < 240 ? 1 : 0);
}

TEST(RenderTilesReportingProgress, ReportsUntilEveryTileIsDone) {
  std::vector<std::atomic<int>> visits(57);
  std::vector<int> reports;
  const bool finished = render_tiles_reporting_progress(
      57,
      [&](int i) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        visits[size_t(i)].fetch_add(1);
      },
      [&](int done, int total) {
        EXPECT_EQ(total, 57);
        reports.push_back(done);
        return true;
      },
      1e-3);
  EXPECT_TRUE(finished);
  for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
  ASSERT_GE(reports.size(), 2u);
  EXPECT_EQ(reports.front(), 0);
  EXPECT_EQ(reports.back(), 57);
  for (size_t i = 1; i < reports.size(); ++i) EXPECT_GT(reports[i], reports[i - 1]);
}

TEST(RenderTilesReportingProgress, CancelSkipsTilesNotStarted) {
  std::atomic<int> rendered{0};
  const auto render_tile = [&](int) { rendered.fetch_add(1); };
  EXPECT_FALSE(render_tiles_reporting_progress(
      100, render_tile, [](int, int) { return false; }, 0.1));
  EXPECT_EQ(rendered.load(), 0);
  // Without progress every tile renders and nothing can cancel.
  EXPECT_TRUE(render_tiles_reporting_progress(100, render_tile, {}, 0.1));
  EXPECT_EQ(rendered.load(), 100);
}

TEST(RenderTilesReportingProgress, ForwardsExceptionsFromTilesAndProgress) {
  const auto progress = [](int, int) { return true; };
  EXPECT_THROW(render_tiles_reporting_progress(
                   20, [](int i) { if (i == 7) throw std::runtime_error("tile 7"); }, progress,
                   1e-3),
               std::runtime_error);
  int calls = 0;
  EXPECT_THROW(render_tiles_reporting_progress(
                   20, [](int) {},
                   [&](int, int) {
                     if (++calls == 2) throw std::domain_error("progress");
                     return true;
                   },
                   1e-3),
               std::domain_error);
}

}  // namespace
}  // namespace impasto
