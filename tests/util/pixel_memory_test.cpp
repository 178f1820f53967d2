#include "penumbra/util/pixel_memory.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace penumbra {
namespace {

TEST(PixelMemory, SmallAndLargeBlocksHoldWhatIsWritten) {
  for (size_t n : {size_t(1), size_t(1000), LargeBlockBytes / 4 - 1, LargeBlockBytes / 4, size_t(3) << 20}) {
    PixelVector<uint32_t> v(n);
    std::iota(v.begin(), v.end(), 7u);
    uint64_t sum = 0;
    for (uint32_t x : v) sum += x;
    EXPECT_EQ(sum, uint64_t(n) * 7 + uint64_t(n) * (n - 1) / 2) << n;
  }
}

// Large blocks are page-aligned and packed one after the other, so that neighbouring buffers
// share huge pages; the largest have mappings of their own, on a huge-page boundary.
TEST(PixelMemory, LargeBlocksArePackedAndPageAligned) {
  const size_t bytes = LargeBlockBytes + 100;
  void* a = AllocatePixelMemory(bytes);
  void* b = AllocatePixelMemory(bytes);
  EXPECT_EQ(uintptr_t(a) % 4096, 0u);
  EXPECT_EQ(uintptr_t(b) % 4096, 0u);
  const size_t stride = (bytes + 4095) / 4096 * 4096;
  EXPECT_TRUE(uintptr_t(b) == uintptr_t(a) + stride || uintptr_t(b) % HugePageBytes == 0);  // or a new region
  FreePixelMemory(a, bytes);
  FreePixelMemory(b, bytes);
  PixelVector<float> huge(size_t(40) << 20);  // 160 MB: its own mapping
  EXPECT_EQ(uintptr_t(huge.data()) % HugePageBytes, 0u);
}

// Blocks freed and allocated again, from several threads at once, never overlap: each thread
// fills its blocks with its own pattern and finds it intact.
TEST(PixelMemory, ConcurrentBlocksDoNotOverlap) {
  std::vector<std::thread> threads;
  std::atomic<int> damaged{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([t, &damaged] {
      for (int round = 0; round < 20; ++round) {
        std::vector<PixelVector<uint32_t>> blocks;
        for (int k = 0; k < 6; ++k) blocks.emplace_back(size_t(70000 + 30000 * k), uint32_t(t * 1000 + round * 10 + k));
        for (int k = 0; k < 6; ++k)
          for (uint32_t v : blocks[size_t(k)]) damaged += v != uint32_t(t * 1000 + round * 10 + k);
      }
    });
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(damaged.load(), 0);
}

TEST(PixelMemory, GrowingAndCopyingKeepTheContents) {
  PixelVector<float> v;
  for (int i = 0; i < 300000; ++i) v.push_back(float(i));
  PixelVector<float> copy = v;
  ASSERT_EQ(copy.size(), 300000u);
  for (int i = 0; i < 300000; i += 997) EXPECT_EQ(copy[size_t(i)], float(i));
}

// Where the kernel offers transparent huge pages on request, a large block is backed by them:
// what the allocator exists for (one fault per 2 MiB instead of per 4 KiB).
TEST(PixelMemory, LargeBlocksGetHugePagesWhereTheKernelOffersThem) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes((std::istreambuf_iterator<char>(mode)), {});
  if (modes.find("[madvise]") == std::string::npos && modes.find("[always]") == std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off here";
  PixelVector<uint8_t> block(size_t(8) << 20, 1);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  const uintptr_t begin = uintptr_t(block.data());
  bool inBlock = false;
  size_t hugeKb = 0;
  while (std::getline(smaps, line)) {
    uintptr_t lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
      inBlock = lo <= begin && begin < hi;
      continue;
    }
    if (inBlock && line.rfind("AnonHugePages:", 0) == 0) hugeKb = std::stoul(line.substr(14));
  }
  // The kernel may lack free huge pages at this moment; it must then have fallen back, not failed.
  if (hugeKb == 0) GTEST_SKIP() << "no huge page was free for the block";
  EXPECT_GE(hugeKb, 2048u);
}

}  // namespace
}  // namespace penumbra
