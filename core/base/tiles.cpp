#include "base/tiles.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <stdexcept>

namespace impasto {

TileGrid::TileGrid(const PixelRect& window, int tile_size) : window_(window), tile_size_(tile_size) {
  if (tile_size < 1) throw std::invalid_argument("tile size must be at least 1 pixel");
  columns_ = window.empty() ? 0 : (window.width + tile_size - 1) / tile_size;
  rows_ = window.empty() ? 0 : (window.height + tile_size - 1) / tile_size;
}

PixelRect TileGrid::tile(int index) const {
  const int column = index % columns_, row = index / columns_;
  PixelRect r;
  r.x0 = window_.x0 + column * tile_size_;
  r.y0 = window_.y0 + row * tile_size_;
  r.width = std::min(tile_size_, window_.x1() - r.x0);
  r.height = std::min(tile_size_, window_.y1() - r.y0);
  return r;
}

void TileGrid::tiles_overlapping(int x0, int y0, int x1, int y1, int& column_first,
                                 int& column_last, int& row_first, int& row_last) const {
  x0 = std::max(x0, window_.x0) - window_.x0;
  y0 = std::max(y0, window_.y0) - window_.y0;
  x1 = std::min(x1, window_.x1()) - window_.x0;
  y1 = std::min(y1, window_.y1()) - window_.y0;
  if (x1 <= x0 || y1 <= y0) {
    column_first = row_first = 0;
    column_last = row_last = -1;
    return;
  }
  column_first = x0 / tile_size_;
  column_last = (x1 - 1) / tile_size_;
  row_first = y0 / tile_size_;
  row_last = (y1 - 1) / tile_size_;
}

void parallel_for_tiles(int first, int count, const std::function<void(int)>& body) {
  tbb::parallel_for(tbb::blocked_range<int>(first, first + count, 1),
                    [&](const tbb::blocked_range<int>& range) {
                      for (int i = range.begin(); i != range.end(); ++i) body(i);
                    });
}

bool render_tiles_reporting_progress(int count, const std::function<void(int)>& render_tile,
                                     const std::function<bool(int, int)>& progress,
                                     double progress_interval_s) {
  if (!progress) {
    parallel_for_tiles(0, count, render_tile);
    return true;
  }
  // A first report before any tile starts, so a cancel that is already pending stops all.
  if (!progress(0, count)) return false;
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  // The tiles run on a helper thread that hands them to TBB; this thread only waits, reports
  // progress and forwards cancellation.
  std::exception_ptr tile_error;
  std::future<void> tiles = std::async(std::launch::async, [&] {
    try {
      parallel_for_tiles(0, count, [&](int index) {
        if (cancelled.load(std::memory_order_relaxed)) return;
        render_tile(index);
        done.fetch_add(1, std::memory_order_relaxed);
      });
    } catch (...) {
      tile_error = std::current_exception();
    }
  });
  const auto interval = std::chrono::duration<double>(std::max(progress_interval_s, 1e-3));
  std::exception_ptr progress_error;
  int reported = 0;
  // Reports only when more tiles are done than last time.
  const auto report = [&] {
    const int now = done.load();
    if (now == reported || cancelled) return;
    reported = now;
    try {
      if (!progress(now, count)) cancelled = true;
    } catch (...) {
      progress_error = std::current_exception();
      cancelled = true;
    }
  };
  while (tiles.wait_for(interval) != std::future_status::ready) report();
  tiles.get();
  if (tile_error) std::rethrow_exception(tile_error);
  report();
  if (progress_error) std::rethrow_exception(progress_error);
  return !cancelled;
}

}  // namespace impasto
