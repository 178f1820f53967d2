#include "penumbra/util/pixel_memory.h"

#include <cstdint>
#include <mutex>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace penumbra {
namespace {

size_t RoundUp(size_t bytes, size_t to) { return (bytes + to - 1) / to * to; }

}  // namespace

#if defined(__linux__) && defined(MADV_HUGEPAGE)

namespace {

// An anonymous mapping of 'size' bytes (a multiple of 2 MiB) at a 2 MiB-aligned start (a huge
// page can only back an aligned 2 MiB range inside one mapping), marked for huge pages.
void* MapHugePages(size_t size) {
  const size_t mapped = size + HugePageBytes;
  void* map = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t begin = uintptr_t(map), aligned = RoundUp(begin, HugePageBytes);
  if (aligned > begin) munmap(map, aligned - begin);
  if (const size_t tail = begin + mapped - (aligned + size); tail > 0)
    munmap(reinterpret_cast<void*>(aligned + size), tail);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, size, MADV_HUGEPAGE);  // advice only: failure leaves ordinary pages
  return block;
}

// Blocks up to RegionBytes / 2 are packed one after the other into 64 MiB regions of
// address space, so that neighbouring buffers share huge pages: only the pages written are
// ever backed, and a 256x256 frame's buffers fill 38 MB of huge pages instead of 88 MB when
// each had its own (measured). A region whose blocks are all freed is unmapped, or, if it is
// the one being filled, filled again from its start (its pages are already backed: a frame
// loop's temporaries reuse them).
class Arena {
 public:
  static constexpr size_t RegionBytes = size_t(64) << 20;
  static constexpr size_t Alignment = 4096;

  void* Allocate(size_t bytes) {
    const size_t size = RoundUp(bytes, Alignment);
    std::lock_guard<std::mutex> lock(mutex_);
    if (regions_.empty() || regions_.back().used + size > RegionBytes)
      regions_.push_back({uintptr_t(MapHugePages(RegionBytes))});
    Region& r = regions_.back();
    void* block = reinterpret_cast<void*>(r.begin + r.used);
    r.used += size;
    r.live += size;
    return block;
  }

  void Free(void* block, size_t bytes) {
    const size_t size = RoundUp(bytes, Alignment);
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < regions_.size(); ++i) {
      Region& r = regions_[i];
      if (uintptr_t(block) < r.begin || uintptr_t(block) >= r.begin + RegionBytes) continue;
      r.live -= size;
      if (r.live > 0) return;
      if (i + 1 == regions_.size()) {
        r.used = 0;
      } else {
        munmap(reinterpret_cast<void*>(r.begin), RegionBytes);
        regions_.erase(regions_.begin() + std::ptrdiff_t(i));
      }
      return;
    }
  }

 private:
  struct Region {
    uintptr_t begin = 0;
    size_t used = 0, live = 0;  // bytes handed out from the start; of those, not yet freed
  };
  std::mutex mutex_;
  std::vector<Region> regions_;  // the last is the one being filled
};

// Never destroyed: blocks may be freed by static destructors after any other static's.
Arena& PixelArena() {
  static Arena* arena = new Arena;
  return *arena;
}

}  // namespace

void* AllocatePixelMemory(size_t bytes) {
  if (bytes < LargeBlockBytes) return ::operator new(bytes);
  if (bytes > size_t(-1) - 2 * HugePageBytes) throw std::bad_alloc();
  if (bytes <= Arena::RegionBytes / 2) return PixelArena().Allocate(bytes);
  return MapHugePages(RoundUp(bytes, HugePageBytes));
}

void FreePixelMemory(void* block, size_t bytes) noexcept {
  if (!block) return;
  if (bytes < LargeBlockBytes) return ::operator delete(block);
  if (bytes <= Arena::RegionBytes / 2) return PixelArena().Free(block, bytes);
  munmap(block, RoundUp(bytes, HugePageBytes));
}

#else

void* AllocatePixelMemory(size_t bytes) { return ::operator new(bytes); }
void FreePixelMemory(void* block, size_t) noexcept { ::operator delete(block); }

#endif

}  // namespace penumbra
