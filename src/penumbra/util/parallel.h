#pragma once
// Tile parallelism over an image with TBB. Each tile is one task; results must not
// depend on which thread runs it or in which order (we key randomness by pixel).

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace penumbra {

struct Tile {
  int index, x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

inline int TileCount(int width, int height, int size) {
  return ((width + size - 1) / size) * ((height + size - 1) / size);
}

template <typename F>
void ParallelForTiles(int width, int height, int size, F&& body) {
  const int tilesX = (width + size - 1) / size;
  const int count = TileCount(width, height, size);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, count, 1),
      [&](const tbb::blocked_range<int>& range) {
        for (int t = range.begin(); t != range.end(); ++t) {
          const int tx = t % tilesX, ty = t / tilesX;
          const Tile tile{t, tx * size, ty * size, std::min(width, (tx + 1) * size), std::min(height, (ty + 1) * size)};
          body(tile);
        }
      },
      tbb::simple_partitioner());
}

}  // namespace penumbra
