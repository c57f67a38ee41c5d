#include "base/frame_memory.h"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <cstring>

namespace impasto {
namespace {

constexpr size_t kMiB = size_t(1) << 20;

TEST(FrameMemory, FreedLargeBlockServesTheNextRequestItFits) {
  void* first = allocate_frame_block(6 * kMiB);
  std::memset(first, 1, 6 * kMiB);
  release_frame_block(first, 6 * kMiB);
  // Up to twice the request: the same block comes back.
  void* smaller = allocate_frame_block(4 * kMiB);
  EXPECT_EQ(smaller, first);
  release_frame_block(smaller, 4 * kMiB);
  // Its full capacity is remembered although it was last released as 4 MiB.
  void* again = allocate_frame_block(6 * kMiB);
  EXPECT_EQ(again, first);
  std::memset(again, 2, 6 * kMiB);  // the whole block is usable (ASan checks the bounds)
  release_frame_block(again, 6 * kMiB);
}

TEST(FrameMemory, MuchSmallerRequestsDoNotTakeLargeBlocks) {
  void* large = allocate_frame_block(40 * kMiB);
  release_frame_block(large, 40 * kMiB);
  void* small = allocate_frame_block(2 * kMiB);
  EXPECT_NE(small, large);
  release_frame_block(small, 2 * kMiB);
}

TEST(FrameMemory, BlocksAreAlignedForVectorTypes) {
  for (const size_t bytes : {size_t(1), size_t(100), 3 * kMiB + 7}) {
    void* block = allocate_frame_block(bytes);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(block) % 16, 0u) << bytes;
    release_frame_block(block, bytes);
  }
}

TEST(FrameMemory, VectorsOfAnySizeFromManyThreads) {
  tbb::parallel_for(0, 64, [](int i) {
    FrameVector<uint32_t> values(size_t(i) * 40000 + 1, uint32_t(i));
    values.resize(values.size() * 2, uint32_t(i));  // grows through the large-block path
    for (const uint32_t v : values) ASSERT_EQ(v, uint32_t(i));
  });
}

}  // namespace
}  // namespace impasto
