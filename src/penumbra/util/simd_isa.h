#pragma once
// Which instruction set the SIMD kernels run on (Google Highway, dynamic dispatch: every kernel
// is compiled for SSE4, AVX2 and AVX-512, and one is chosen at start-up). The scalar "ISA" is the
// readable reference code (AnalyticShader, ShadowRayMis), not a SIMD kernel.
//
// The choice: the environment variable PENUMBRA_ISA=avx512|avx2|sse4|scalar when set (an ISA
// the CPU lacks falls back to the best one it has, with a warning), else the best the CPU offers.

#include <optional>
#include <string_view>
#include <vector>

namespace penumbra {

enum class SimdIsa { Scalar, Sse4, Avx2, Avx512 };

const char* SimdIsaName(SimdIsa isa);  // "scalar", "sse4", "avx2", "avx512"
std::optional<SimdIsa> ParseSimdIsa(std::string_view name);
// Scalar, then every SIMD ISA this build has kernels for and this CPU runs, in that order.
std::vector<SimdIsa> SupportedSimdIsas();
bool IsSimdIsaSupported(SimdIsa isa);
// PENUMBRA_ISA or the best supported ISA, read once per process.
SimdIsa DefaultSimdIsa();

}  // namespace penumbra
