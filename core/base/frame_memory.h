#pragma once
// Containers for the large per-frame buffers (splats, orders, tile lists, images).
//
// They use TBB's scalable allocator, which keeps freed large blocks for reuse: glibc returns
// every block above its mmap threshold to the kernel, so each new frame would fault in tens
// of megabytes of fresh pages again, which on a virtual machine costs more than stamping.
#include <tbb/scalable_allocator.h>

#include <vector>

namespace impasto {

template <typename T>
using FrameVector = std::vector<T, tbb::scalable_allocator<T>>;

}  // namespace impasto
