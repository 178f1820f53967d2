#pragma once
// Flush-to-zero and denormals-are-zero for the lifetime of a scope, in the calling thread:
// denormal floats are slow on x86 (Embree's advice for its callers), and neither penumbra's
// shading nor its filters need them. The previous mode is restored on exit, so a TBB worker
// hands its next task (perhaps a library user's) the floating-point mode it had.

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

namespace penumbra {

class FlushToZeroScope {
 public:
#if defined(__SSE__) || defined(__x86_64__)
  FlushToZeroScope() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }  // FTZ | DAZ
  ~FlushToZeroScope() { _mm_setcsr(saved_); }
#endif
  FlushToZeroScope(const FlushToZeroScope&) = delete;
  FlushToZeroScope& operator=(const FlushToZeroScope&) = delete;

 private:
#if defined(__SSE__) || defined(__x86_64__)
  unsigned saved_;
#endif
};

}  // namespace penumbra
