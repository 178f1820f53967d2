#pragma once
// The LTC lobe (or the cosine lobe) conditioned on a light polygon, by capped rejection: the
// lobe sampler of the ratio estimator (Heitz, Hill & McGuire 2018) that does not waste its
// samples on directions that miss the light.
//
// Region and lobe. R is the set of directions, in the LTC local frame (ltc.h), through the
// convex polygon (vertices relative to the shading point), above the shading horizon (w.z > 0)
// and above the geometric surface (w . ng > 0) - exactly the region AnalyticShader integrates
// over - and, for a one-sided polygon, only when the polygon faces the point (it winds
// counter-clockwise seen from it: the rule of Ltc::PolygonIntegral). D is the LTC's density
// (Ltc::Evaluate; the identity Ltc is the clamped cosine of the diffuse lobe), and
//   P = integral over R of D
// is the analytic integral the shader already has (I_S = Ltc::PolygonIntegral, I_D =
// ClampedCosineIntegral, both of the polygon clipped to the geometric normal's half-space).
//
// Sampling. Up to K tries w_k ~ D (Ltc::Sample), i.i.d.; the first w_k in R is returned, or
// nothing when all K miss. Each try hits with probability P, so the returned direction has the
// sub-probability density (the missing mass (1 - P)^K is the chance of returning nothing)
//   q(w) = D(w) [w in R] sum_{k=1..K} (1 - P)^(k-1) = D(w) [w in R] (1 - (1 - P)^K) / P.
// This needs the tries to be independent. The caller's 2-D number u (stratified, blue noise
// across pixels) drives the first try, which keeps its stratification; tries 2..K use numbers
// hashed from a per-ray 64-bit key (RetryNumbers). A deterministic function of u alone (say
// u + k (0.7549, 0.5698) mod 1) makes every try uniform but the tries dependent, and q above
// is then wrong: tests/ltc/ltc_polygon_sampler_test.cpp shows the chi-square test reject it.
//
// Use in a mixture. When Sample() returns nothing the caller falls back to another sampler
// (the light's): the density of the combined strategy is q(w) + (1 - P)^K p_fallback(w). The
// fallback must not reuse u - given that the first try missed, u is no longer uniform on the
// square (in the tests, reusing it biased a light-fallback estimate by -14 %) - but fresh
// numbers such as RetryNumbers(key, MaxTries()), independent of every try.

#include <cstdint>
#include <optional>

#include "penumbra/lights/area_light.h"
#include "penumbra/ltc/ltc.h"
#include "penumbra/math/vec.h"

namespace penumbra {

class LtcPolygonSampler {
 public:
  // Polygons of up to this many vertices: a light of MaxPolygonVertices clipped to a half-space
  // (ClipToHalfSpace can double the count in the worst, rounding-noise case).
  static constexpr int MaxVertices = 2 * MaxPolygonVertices;

  // ltc: the lobe, in the local frame (Ltc() for the diffuse lobe). polygon: count vertices
  // relative to the shading point in the local frame, convex, already clipped to the half-space
  // of geometricNormalLocal (as AnalyticShader does). integral: P, the integral of D over R as
  // the shader computed it (clamped to [0, 1]). maxTries: K >= 1. A polygon that is degenerate,
  // has more than MaxVertices vertices, or is one-sided and seen from behind gives P = 0: such
  // a sampler always returns nothing.
  LtcPolygonSampler(const Ltc& ltc, const Vec3f* polygon, int count, bool twoSided, Vec3f geometricNormalLocal,
                    float integral, int maxTries = 8);

  // A unit direction of R in the local frame, distributed as PDF(), or nothing (with probability
  // 1 - AcceptanceProbability()). u drives the first try; key the others. The key must differ
  // from ray to ray and be independent of u (a hash of pixel, sample and light, say): rays that
  // share a key share their retries. Costs about 50 ns per try (mostly the cosine warp's sin and
  // cos), at most MaxTries() tries; no allocation.
  std::optional<Vec3f> Sample(Vec2f u, uint64_t key) const;
  // q(w) for a unit local direction: D(w) (1 - (1 - P)^K) / P inside R, 0 outside. Its integral
  // over the sphere is AcceptanceProbability() (up to the accuracy of the P given).
  float PDF(Vec3f wLocal) const { return Contains(wLocal) ? ltc_.Evaluate(wLocal) * tryFactor_ : 0; }
  // 1 - (1 - P)^K: the probability that Sample() returns a direction.
  float AcceptanceProbability() const { return integral_ * tryFactor_; }
  // Whether w (any length) lies in R.
  bool Contains(Vec3f wLocal) const;

  float Integral() const { return integral_; }  // P as used (0 for an empty region)
  int MaxTries() const { return maxTries_; }    // K

  // The 2-D numbers of try k >= 1 for this key: uniform on [0, 1)^2, and independent across keys
  // and across k (a counter-based hash, SplitMix64-style). RetryNumbers(key, MaxTries()) is used
  // by no try: it is the fallback's.
  static Vec2f RetryNumbers(uint64_t key, int k);

 private:
  Ltc ltc_;
  // Inward normals of the polygon's cone: w is inside when Dot(w, n) > 0 for all of them.
  Vec3f edgeNormals_[MaxVertices];
  int edgeCount_ = 0;
  Vec3f geometricNormal_;
  float integral_ = 0;   // P
  float tryFactor_ = 0;  // sum_{k=0..K-1} (1 - P)^k = (1 - (1 - P)^K) / P
  int maxTries_ = 1;
};

}  // namespace penumbra
