#pragma once
// A frame window cut into square tiles, and a TBB loop over them. Tiles are the unit of
// parallel work, of progress reports and of cancellation.
#include <functional>
#include <vector>

namespace impasto {

// A rectangle of pixels, [x0, x0 + width) x [y0, y0 + height), in full-frame coordinates.
struct PixelRect {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  int x1() const { return x0 + width; }
  int y1() const { return y0 + height; }
  bool empty() const { return width <= 0 || height <= 0; }
};

class TileGrid {
 public:
  // Cuts `window` into tiles of `tile_size` pixels (the last row and column may be smaller).
  // Throws std::invalid_argument if tile_size < 1.
  TileGrid(const PixelRect& window, int tile_size);

  int tile_count() const { return columns_ * rows_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int tile_size() const { return tile_size_; }
  const PixelRect& window() const { return window_; }
  // The pixels of tile `index` (row-major from the bottom-left of the window).
  PixelRect tile(int index) const;
  // Column and row ranges of the tiles that intersect the pixel box [x0, x1) x [y0, y1),
  // clamped to the grid; empty (first > last) when the box misses the window.
  void tiles_overlapping(int x0, int y0, int x1, int y1, int& column_first, int& column_last,
                         int& row_first, int& row_last) const;

 private:
  PixelRect window_;
  int tile_size_;
  int columns_, rows_;
};

// Runs body(tile_index) for every index in [first, first + count) on TBB's thread pool.
void parallel_for_tiles(int first, int count, const std::function<void(int)>& body);

// Renders tiles [0, count) with render_tile(index) on TBB's thread pool while the calling
// thread reports progress(tiles_done, count): once before any tile starts, then at most every
// progress_interval_s seconds (at least 1 ms) when more tiles are done, and once at the end.
// progress returning false cancels: tiles not yet started are skipped, and the function
// returns false. An empty progress renders all tiles without reports and returns true.
// An exception thrown by render_tile or by progress is rethrown here after the tiles stop.
bool render_tiles_reporting_progress(int count, const std::function<void(int)>& render_tile,
                                     const std::function<bool(int, int)>& progress,
                                     double progress_interval_s);

}  // namespace impasto
