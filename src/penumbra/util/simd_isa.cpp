#include "penumbra/util/simd_isa.h"

#include <hwy/highway.h>

#include <cstdlib>
#include <string>

#include "penumbra/util/log.h"

namespace penumbra {

namespace {

// The Highway target of each SIMD ISA (kernels are compiled for HWY_TARGETS, set in CMake).
int64_t HighwayTarget(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::Sse4: return HWY_SSE4;
    case SimdIsa::Avx2: return HWY_AVX2;
    case SimdIsa::Avx512: return HWY_AVX3;
    case SimdIsa::Scalar: break;
  }
  return 0;
}

}  // namespace

const char* SimdIsaName(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::Scalar: return "scalar";
    case SimdIsa::Sse4: return "sse4";
    case SimdIsa::Avx2: return "avx2";
    case SimdIsa::Avx512: return "avx512";
  }
  return "?";
}

std::optional<SimdIsa> ParseSimdIsa(std::string_view name) {
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Sse4, SimdIsa::Avx2, SimdIsa::Avx512})
    if (name == SimdIsaName(isa)) return isa;
  return std::nullopt;
}

bool IsSimdIsaSupported(SimdIsa isa) {
  if (isa == SimdIsa::Scalar) return true;
  // hwy::SupportedTargets() runs CPUID on every call: ask once (the kernels ask per tile).
  static const int64_t supported = hwy::SupportedTargets();
  const int64_t target = HighwayTarget(isa);
  return (HWY_TARGETS & target) != 0 && (supported & target) != 0;
}

std::vector<SimdIsa> SupportedSimdIsas() {
  std::vector<SimdIsa> isas;
  for (SimdIsa isa : {SimdIsa::Scalar, SimdIsa::Sse4, SimdIsa::Avx2, SimdIsa::Avx512})
    if (IsSimdIsaSupported(isa)) isas.push_back(isa);
  return isas;
}

SimdIsa DefaultSimdIsa() {
  static const SimdIsa chosen = [] {
    const SimdIsa best = SupportedSimdIsas().back();
    const char* env = std::getenv("PENUMBRA_ISA");
    if (!env || !*env) return best;
    const auto isa = ParseSimdIsa(env);
    if (!isa) {
      Warn(std::string("PENUMBRA_ISA='") + env + "' is not one of avx512, avx2, sse4, scalar; using " +
           SimdIsaName(best));
      return best;
    }
    if (!IsSimdIsaSupported(*isa)) {
      Warn(std::string("PENUMBRA_ISA=") + env + ": this CPU or build lacks it; using " + SimdIsaName(best));
      return best;
    }
    return *isa;
  }();
  return chosen;
}

}  // namespace penumbra
