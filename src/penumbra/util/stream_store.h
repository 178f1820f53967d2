#pragma once
// Streaming (non-temporal) stores of a finished row of a per-pixel plane. A pass that writes a
// whole frame-sized plane tile by tile touches each cache line once; normal stores would first
// read every line from memory (a frame does not fit in the caches), and a tile's rows lie in
// different pages, so those reads would wait one after another. Streaming stores skip the read.
// StreamFence makes them visible to other threads (end of a tile's task).

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace penumbra {

// 'bytes' from 'from' to 'to': streaming 16-byte stores where 'to' and 'bytes' allow them, else
// a plain copy.
inline void StreamBytes(void* to, const void* from, size_t bytes) {
#if defined(__SSE2__)
  if (uintptr_t(to) % 16 == 0 && bytes % 16 == 0) {
    auto* out = static_cast<__m128i*>(to);
    const auto* in = static_cast<const __m128i*>(from);
    for (size_t k = 0; k < bytes / 16; ++k) _mm_stream_si128(out + k, _mm_loadu_si128(in + k));
    return;
  }
#endif
  std::memcpy(to, from, bytes);
}

inline void StreamFence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace penumbra
