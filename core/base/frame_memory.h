#pragma once
// Containers for the large per-frame buffers (splats, orders, tile lists, images).
//
// Every frame allocates tens of megabytes of such buffers and frees them again. Returned to
// the kernel, each new frame would fault all those pages in afresh, which on a virtual
// machine costs as much as stamping the frame. Blocks of kFrameBlockMin bytes or more are
// therefore kept when freed, up to kFrameBlockCacheMax bytes in all, and handed out again to
// the next request they fit (at most twice its size); smaller blocks go to TBB's scalable
// allocator. Thread-safe.
#include <cstddef>
#include <new>
#include <vector>

namespace impasto {

constexpr size_t kFrameBlockMin = size_t(1) << 20;        // 1 MiB
constexpr size_t kFrameBlockCacheMax = size_t(1) << 29;   // 512 MiB kept at most

// A block of at least `bytes` bytes, aligned for any scalar or SIMD vector type (16 bytes);
// throws std::bad_alloc.
void* allocate_frame_block(size_t bytes);
// Gives back a block from allocate_frame_block, with the same `bytes`.
void release_frame_block(void* block, size_t bytes) noexcept;

template <typename T>
struct FrameAllocator {
  using value_type = T;
  FrameAllocator() = default;
  template <typename U>
  FrameAllocator(const FrameAllocator<U>&) {}
  T* allocate(size_t n) { return static_cast<T*>(allocate_frame_block(n * sizeof(T))); }
  void deallocate(T* p, size_t n) noexcept { release_frame_block(p, n * sizeof(T)); }
  template <typename U>
  bool operator==(const FrameAllocator<U>&) const { return true; }
  template <typename U>
  bool operator!=(const FrameAllocator<U>&) const { return false; }
};

template <typename T>
using FrameVector = std::vector<T, FrameAllocator<T>>;

}  // namespace impasto
