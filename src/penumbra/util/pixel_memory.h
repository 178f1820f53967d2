#pragma once
// Memory for per-pixel buffers (images, the G-buffer, the denoiser's planes and scratch).
//
// A frame's buffers are large and written once from scratch; with 4 KiB pages every first
// touch of a page is a page fault, and in a virtual machine a fault costs microseconds: a
// 256x256 ratio frame touches ~24 MB, ~6000 faults, which took longer than the frame's
// arithmetic (docs/bench.md, "Cold frames"). Blocks from LargeBlockBytes up therefore live
// in memory marked for transparent huge pages (Linux madvise(MADV_HUGEPAGE); a no-op where
// the kernel has them off), so that a fault brings in 2 MiB: packed one after the other into
// 64 MiB regions (neighbouring buffers share huge pages), the largest (over 32 MiB) mapped on
// their own, 2 MiB-aligned. Smaller blocks come from operator new as usual.

#include <cstddef>
#include <new>
#include <vector>

namespace penumbra {

inline constexpr size_t LargeBlockBytes = size_t(256) << 10;
inline constexpr size_t HugePageBytes = size_t(2) << 20;

// Raw blocks: bytes >= LargeBlockBytes are huge-page candidates, 4 KiB-aligned (throws
// std::bad_alloc). Thread-safe.
void* AllocatePixelMemory(size_t bytes);
void FreePixelMemory(void* block, size_t bytes) noexcept;

template <class T>
struct PixelAllocator {
  using value_type = T;
  PixelAllocator() = default;
  template <class U>
  PixelAllocator(const PixelAllocator<U>&) noexcept {}
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(AllocatePixelMemory(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { FreePixelMemory(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const PixelAllocator<U>&) const noexcept {
    return true;
  }
};

// A std::vector whose large buffers live on huge pages.
template <class T>
using PixelVector = std::vector<T, PixelAllocator<T>>;

}  // namespace penumbra
