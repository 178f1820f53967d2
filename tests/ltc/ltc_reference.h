#pragma once
// Brute-force references for the LTC tests, independent of the LTC code under test: area
// quadrature of a direction function over a polygon, a Monte Carlo integral of the true
// GGX.cos lobe over a polygon, and the test polygons.

#include <algorithm>
#include <cmath>
#include <vector>

#include "../math/chi2.h"
#include "penumbra/ltc/ltc_fit.h"
#include "penumbra/math/rng.h"
#include "penumbra/math/vec.h"

namespace penumbra::test {

// The part z >= 0 of a convex polygon (a plain Sutherland-Hodgman clip, written here apart
// from the library's).
inline std::vector<Vec3f> ClipAboveHorizon(const std::vector<Vec3f>& poly) {
  std::vector<Vec3f> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec3f a = poly[i], b = poly[(i + 1) % poly.size()];
    if (a.z >= 0) out.push_back(a);
    if ((a.z >= 0) != (b.z >= 0)) out.push_back(a + (b - a) * (a.z / (a.z - b.z)));
  }
  return out;
}

// Integral over the solid angle of the polygon (above the horizon z = 0), seen from the
// origin, of f(w) for unit w: the midpoint rule on an n x n regular subdivision of each fan
// triangle of the clipped polygon, dw = |cos theta_light| dA / r^2, in double.
template <typename F>
double AreaIntegral(const std::vector<Vec3f>& polygon, const F& f, int n = 400) {
  const std::vector<Vec3f> poly = ClipAboveHorizon(polygon);
  double sum = 0;
  for (size_t t = 1; t + 1 < poly.size(); ++t) {
    const Vec3f a = poly[0], e1 = poly[t] - a, e2 = poly[t + 1] - a;
    const Vec3f nrm = Cross(e1, e2);
    const double area2 = Length(nrm);
    if (area2 <= 0) continue;
    const double cellArea = area2 / (2.0 * n * n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n - i; ++j)
        for (int up = 0; up < (j < n - i - 1 ? 2 : 1); ++up) {
          const double u = up == 0 ? (i + 1.0 / 3) / n : (i + 2.0 / 3) / n;
          const double v = up == 0 ? (j + 1.0 / 3) / n : (j + 2.0 / 3) / n;
          const double p[3] = {a.x + u * e1.x + v * e2.x, a.y + u * e1.y + v * e2.y, a.z + u * e1.z + v * e2.z};
          const double r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], r = std::sqrt(r2);
          const double cosLight = std::abs(p[0] * nrm.x + p[1] * nrm.y + p[2] * nrm.z) / (r * area2);
          sum += f(Vec3f(float(p[0] / r), float(p[1] / r), float(p[2] / r))) * cosLight / r2 * cellArea;
        }
  }
  return sum;
}

// The integral of the true lobe f cos over the polygon (above the horizon): visible-normal
// sampling of the lobe with n x n jittered strata, f cos / pdf times the indicator of the
// polygon (RayHitsConvexPolygon, chi2.h). The lobe's sampler and pdf are the project's
// GGX code (GgxCosLobe: Bsdf::EvalSpecular, Bsdf::SpecularPDF, Ggx::SampleVisibleNormal).
inline double BrdfPolygonIntegral(const GgxCosLobe& lobe, const std::vector<Vec3f>& poly, int n, uint64_t seed) {
  Rng rng(seed);
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2f u{(float(i) + rng.Uniform()) / float(n), (float(j) + rng.Uniform()) / float(n)};
      const std::optional<Vec3f> wi = lobe.Sample(u);
      if (!wi || !RayHitsConvexPolygon(Vec3f{0, 0, 0}, poly, *wi)) continue;
      const float pdf = lobe.PDF(*wi);
      if (pdf > 0) sum += double(lobe.Evaluate(*wi)) / double(pdf);
    }
  return sum / (double(n) * double(n));
}

// The same for several polygons from one set of samples (their errors are then correlated).
inline std::vector<double> BrdfPolygonIntegrals(const GgxCosLobe& lobe, const std::vector<std::vector<Vec3f>>& polys,
                                                int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<double> sum(polys.size(), 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2f u{(float(i) + rng.Uniform()) / float(n), (float(j) + rng.Uniform()) / float(n)};
      const std::optional<Vec3f> wi = lobe.Sample(u);
      if (!wi) continue;
      const float pdf = lobe.PDF(*wi);
      if (!(pdf > 0)) continue;
      const double value = double(lobe.Evaluate(*wi)) / double(pdf);
      for (size_t k = 0; k < polys.size(); ++k)
        if (RayHitsConvexPolygon(Vec3f{0, 0, 0}, polys[k], *wi)) sum[k] += value;
    }
  for (double& s : sum) s /= double(n) * double(n);
  return sum;
}

// A square of half-size 'half' centred at distance 'dist' in direction 'dir', facing the
// origin and winding counter-clockwise seen from it (penumbra's convention for a light that
// faces the point), turned by 'spin' about its normal.
inline std::vector<Vec3f> FacingSquare(Vec3f dir, float dist, float half, float spin = 0) {
  const Vec3f c = Normalize(dir) * dist;
  const Frame f = Frame::FromZ(-Normalize(dir));  // z = the emitting normal, towards the origin
  const Vec3f u = (f.x * std::cos(spin) + f.y * std::sin(spin)) * half;
  const Vec3f v = Cross(f.z, u);
  // Counter-clockwise about the emitting normal f.z: c - u - v, c + u - v, c + u + v, c - u + v.
  return {c - u - v, c + u - v, c + u + v, c - u + v};
}

// The polygon, reversed if needed so that it winds counter-clockwise seen from the origin
// (its right-hand normal points at the origin).
inline std::vector<Vec3f> FacingOrigin(std::vector<Vec3f> poly) {
  if (Dot(Cross(poly[1] - poly[0], poly[2] - poly[0]), poly[0]) > 0) std::reverse(poly.begin(), poly.end());
  return poly;
}

inline Vec3f SphericalDirection(float thetaDegrees, float phiDegrees) {
  const float t = thetaDegrees * 3.14159265f / 180, p = phiDegrees * 3.14159265f / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

}  // namespace penumbra::test
