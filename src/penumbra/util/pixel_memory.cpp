#include "penumbra/util/pixel_memory.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace penumbra {
namespace {

size_t RoundUp(size_t bytes, size_t to) { return (bytes + to - 1) / to * to; }

}  // namespace

#if defined(__linux__) && defined(MADV_HUGEPAGE)

// An anonymous mapping of the block rounded up to 2 MiB, cut down to a 2 MiB-aligned start
// (a huge page can only back an aligned 2 MiB range inside one mapping).
void* AllocatePixelMemory(size_t bytes) {
  if (bytes < LargeBlockBytes) return ::operator new(bytes);
  if (bytes > size_t(-1) - 2 * HugePageBytes) throw std::bad_alloc();
  const size_t size = RoundUp(bytes, HugePageBytes), mapped = size + HugePageBytes;
  void* map = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t begin = uintptr_t(map), aligned = RoundUp(begin, HugePageBytes);
  if (aligned > begin) munmap(map, aligned - begin);
  if (const size_t tail = begin + mapped - (aligned + size); tail > 0) munmap(reinterpret_cast<void*>(aligned + size), tail);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, size, MADV_HUGEPAGE);  // advice only: failure leaves ordinary pages
  return block;
}

void FreePixelMemory(void* block, size_t bytes) noexcept {
  if (!block) return;
  if (bytes < LargeBlockBytes) return ::operator delete(block);
  munmap(block, RoundUp(bytes, HugePageBytes));
}

#else

void* AllocatePixelMemory(size_t bytes) { return ::operator new(bytes); }
void FreePixelMemory(void* block, size_t) noexcept { ::operator delete(block); }

#endif

}  // namespace penumbra
