#pragma once
// Software prefetch of a tile of a per-pixel plane. A tile's rows lie in as many pages as it has
// rows, each only a few cache lines long, which the hardware prefetchers do not follow: asking
// for all of them at once lets their misses overlap instead of waiting for one after another.

#include <cstddef>
#include <cstdint>

#include "penumbra/util/parallel.h"

namespace penumbra {

// The cache lines of pixels [x0, x1) of rows [y0, y1) of a plane 'width' pixels wide.
template <class T>
void PrefetchTile(const T* plane, size_t width, const Tile& tile) {
  constexpr uintptr_t Line = 64;
  for (int y = tile.y0; y < tile.y1; ++y) {
    const uintptr_t begin = uintptr_t(plane + size_t(y) * width + size_t(tile.x0)) & ~(Line - 1);
    const uintptr_t end = uintptr_t(plane + size_t(y) * width + size_t(tile.x1));
    for (uintptr_t p = begin; p < end; p += Line) __builtin_prefetch(reinterpret_cast<const void*>(p));
  }
}

}  // namespace penumbra
