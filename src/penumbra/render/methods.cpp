#include "penumbra/render/methods.h"
#include "penumbra/math/ratio.h"

#include <stdexcept>

namespace penumbra {

namespace {

struct MethodEntry {
  Method method;
  const char* name;
};
constexpr MethodEntry MethodNames[] = {
    {Method::Reference, "reference"},
    {Method::Analytic, "analytic"},
    {Method::Ratio, "ratio"},
    {Method::Stochastic, "stochastic"},
    {Method::AverageVisibility, "average-visibility"},
    {Method::HardShadow, "hard-shadow"},
};

}  // namespace

Method ParseMethod(const std::string& name) {
  for (const MethodEntry& e : MethodNames)
    if (name == e.name) return e.method;
  throw std::invalid_argument("unknown method '" + name + "'");
}

std::string MethodName(Method method) {
  for (const MethodEntry& e : MethodNames)
    if (method == e.method) return e.name;
  return "unknown";
}

LightRatio ParseLightRatio(const std::string& name) {
  if (name == "summed") return LightRatio::Summed;
  if (name == "per-light") return LightRatio::PerLight;
  throw std::invalid_argument("unknown light ratio '" + name + "' (summed or per-light)");
}

bool UsesLightingPass(Method method) { return method != Method::Reference && method != Method::Analytic; }

void CheckRayBudget(Method method, LightRatio lightRatio, int rayBudget) {
  if (rayBudget == 0) return;
  if (rayBudget < 0) throw std::invalid_argument("the ray budget must be 0 (off) or at least 1 ray per pixel");
  const bool summedRatio = method == Method::Ratio && lightRatio == LightRatio::Summed;
  if (!summedRatio && method != Method::Stochastic)
    throw std::invalid_argument(
        "a ray budget shares its rays among the lights: it serves the summed ratio and the "
        "stochastic estimate, not method '" +
        MethodName(method) + (method == Method::Ratio ? "' with the per-light ratio" : "'"));
}

Image ShadowRatio(const LightingBuffers& b) {
  const Image& s = b.shadowedEstimate;
  const Image& u = b.unshadowedEstimate;
  Image ratio(s.Width(), s.Height(), 3);
  const Image& analytic = b.unshadowed;
  for (size_t i = 0; i < s.PixelCount() * 3; ++i)
    ratio.Data()[i] = RatioChannel(s.Data()[i], u.Data()[i], analytic.Data()[i]);
  return ratio;
}

Image ComposeMethod(Method method, LightRatio lightRatio, const LightingBuffers& b, const GBuffer& g) {
  const int width = b.unshadowed.Width(), height = b.unshadowed.Height();
  Image image(width, height, 3);
  const float* unshadowed = b.unshadowed.Data();
  const float* shadowed = b.shadowedEstimate.Data();
  const float* estimate = b.unshadowedEstimate.Data();
  const Image* direct = nullptr;
  switch (method) {
    case Method::Stochastic: direct = &b.shadowedEstimate; break;
    case Method::AverageVisibility: direct = &b.averageVisibility; break;
    case Method::HardShadow: direct = &b.hardShadow; break;
    case Method::Ratio:
      if (lightRatio == LightRatio::PerLight) direct = &b.perLightRatio;
      break;
    default: throw std::invalid_argument("method '" + MethodName(method) + "' does not use the lighting pass");
  }
  for (size_t i = 0; i < image.PixelCount(); ++i) {
    if (!g.valid[i]) continue;
    const Vec3f e = g.emitted[i];
    float* out = image.Data() + i * 3;
    for (int c = 0; c < 3; ++c) {
      const size_t k = i * 3 + c;
      const float light =
          direct ? direct->Data()[k] : unshadowed[k] * RatioChannel(shadowed[k], estimate[k], unshadowed[k]);
      out[c] = light + e[c];
    }
  }
  return image;
}

}  // namespace penumbra
