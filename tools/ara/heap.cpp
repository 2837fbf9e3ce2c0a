// SPDX-License-Identifier: MIT
#include "heap.h"

#include <malloc.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace ara {

void prepare_heap(const std::string& file) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  constexpr std::size_t kLeast = std::size_t{64} << 20;
  // At most 1 GiB: below the trim threshold (INT_MAX bytes, the most mallopt
  // takes), so the block freed below stays in the heap with its advice.
  constexpr std::size_t kMost = std::size_t{1} << 30;
  struct stat st {};
  std::size_t input = 0;
  if (file != "-" && ::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
    input = static_cast<std::size_t>(st.st_size);
  }
  const std::size_t reserve = std::clamp(input > kMost / 64 ? kMost : 64 * input, kLeast, kMost);
  // One heap, grown in large steps and not trimmed: blocks freed (a vector's
  // old storage) are reused, not faulted in again, and the advice below covers
  // every block, since none is mapped apart (no mmap).
  // Threads (the kernels' second core) take their blocks from it too, rather
  // than from heaps of their own that keep what they free.
  if (mallopt(M_ARENA_MAX, 1) == 0 || mallopt(M_MMAP_MAX, 0) == 0 ||
      mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 0 ||
      mallopt(M_TOP_PAD, static_cast<int>(kLeast)) == 0) {
    return;
  }
  void* block = std::malloc(reserve);
  if (block == nullptr) return;
  const auto start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t first = (start + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (start + reserve) & ~(kHuge - 1);
  if (last > first) {
    // Advice only: where it is refused, pages stay small.
    (void)::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  }
  std::free(block);  // back to the heap's top, advised, for the run's blocks
}

}  // namespace ara
