#include "base/frame_memory.h"

#include <tbb/scalable_allocator.h>

#include <sys/mman.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <unordered_map>

namespace impasto {

namespace {

constexpr size_t kHugePage = size_t(2) << 20;

// Large blocks: the free ones by capacity, and the capacity of each one in use (a reused
// block may be larger than the request that got it, and deallocation only knows the request).
struct FrameBlockCache {
  std::mutex mutex;
  std::multimap<size_t, void*> free_by_capacity;
  std::unordered_map<void*, size_t> capacity_in_use;
  size_t free_bytes = 0;
};

FrameBlockCache& cache() {
  static FrameBlockCache* instance = new FrameBlockCache;  // never destroyed: usable at exit
  return *instance;
}

// A new block from the system. Blocks of a huge page or more are aligned to huge pages and
// advised to use them (Linux's transparent huge pages, where enabled for madvise): first
// touching a fresh block then faults in one 2 MiB page at a time instead of 512 small ones.
// On a virtual machine the small faults of a frame's images cost 5 % of a small motion frame,
// the first of a process (later frames reuse the cached blocks).
void* fresh_block(size_t bytes) {
  if (bytes < kHugePage) {
    void* block = std::aligned_alloc(16, (bytes + 15) / 16 * 16);
    if (block == nullptr) throw std::bad_alloc();
    return block;
  }
  void* block = std::aligned_alloc(kHugePage, (bytes + kHugePage - 1) / kHugePage * kHugePage);
  if (block == nullptr) throw std::bad_alloc();
  madvise(block, bytes, MADV_HUGEPAGE);  // advice only: without huge pages the block still works
  return block;
}

}  // namespace

void* allocate_frame_block(size_t bytes) {
  if (bytes < kFrameBlockMin) {
    void* block = scalable_aligned_malloc(bytes == 0 ? 1 : bytes, 16);
    if (block == nullptr) throw std::bad_alloc();
    return block;
  }
  FrameBlockCache& c = cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    const auto fit = c.free_by_capacity.lower_bound(bytes);
    if (fit != c.free_by_capacity.end() && fit->first <= 2 * bytes) {
      void* block = fit->second;
      c.capacity_in_use.emplace(block, fit->first);
      c.free_bytes -= fit->first;
      c.free_by_capacity.erase(fit);
      return block;
    }
  }
  void* block = fresh_block(bytes);
  std::lock_guard<std::mutex> lock(c.mutex);
  c.capacity_in_use.emplace(block, bytes);
  return block;
}

void release_frame_block(void* block, size_t bytes) noexcept {
  if (block == nullptr) return;
  if (bytes < kFrameBlockMin) {
    scalable_aligned_free(block);
    return;
  }
  FrameBlockCache& c = cache();
  std::lock_guard<std::mutex> lock(c.mutex);
  const auto in_use = c.capacity_in_use.find(block);
  const size_t capacity = in_use->second;
  c.capacity_in_use.erase(in_use);
  if (c.free_bytes + capacity > kFrameBlockCacheMax) {
    std::free(block);
    return;
  }
  c.free_by_capacity.emplace(capacity, block);
  c.free_bytes += capacity;
}

}  // namespace impasto
