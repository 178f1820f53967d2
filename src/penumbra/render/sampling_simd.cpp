// SIMD kernels of ShadowRayMis::Sample for rectangular lights (see sampling_simd.h). Highway
// compiles this file once per target (foreach_target.h re-includes it); between
// HWY_BEFORE_NAMESPACE and HWY_AFTER_NAMESPACE only Highway ops are used.

#include "penumbra/render/sampling_simd.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "penumbra/render/sampling_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "penumbra/render/frame_simd-inl.h"

#include "penumbra/math/constants.h"
#include "penumbra/math/sampling.h"

HWY_BEFORE_NAMESPACE();
namespace penumbra {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

struct V3 {
  V x, y, z;
};

V3 Add3(V3 a, V3 b) { return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)}; }
V3 Sub3(V3 a, V3 b) { return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)}; }
V3 Scale3(V3 a, V s) { return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)}; }
V Dot(V3 a, V3 b) { return hn::Add(hn::Add(hn::Mul(a.x, b.x), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z)); }
V3 Cross(V3 a, V3 b) {
  return {hn::Sub(hn::Mul(a.y, b.z), hn::Mul(a.z, b.y)), hn::Sub(hn::Mul(a.z, b.x), hn::Mul(a.x, b.z)),
          hn::Sub(hn::Mul(a.x, b.y), hn::Mul(a.y, b.x))};
}
V Length(V3 a) { return hn::Sqrt(Dot(a, a)); }
// As Vec3f's Normalize: a * (1 / |a|).
V3 Normalize(D d, V3 a) { return Scale3(a, hn::Div(hn::Set(d, 1.0f), Length(a))); }
M SelectMask(M m, M a, M b) { return hn::Or(hn::And(m, a), hn::AndNot(m, b)); }
V3 Select3(M m, V3 a, V3 b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}
V3 Set3(D d, const float* v) { return {hn::Set(d, v[0]), hn::Set(d, v[1]), hn::Set(d, v[2])}; }
V Clamp(V v, V lo, V hi) { return hn::Min(hn::Max(v, lo), hi); }
V SafeSqrt(D d, V v) { return hn::Sqrt(hn::Max(v, hn::Zero(d))); }
V CopySignOne(D d, V v) { return hn::IfThenElse(hn::Lt(v, hn::Zero(d)), hn::Set(d, -1.0f), hn::Set(d, 1.0f)); }

// sin and cos on [-pi/4, pi/4] by their Taylor series (the truncation error is below 2e-9 there),
// Horner's scheme with separate multiplies and adds.
V SinReduced(D d, V x) {
  const V x2 = hn::Mul(x, x);
  V p = hn::Set(d, 1.0f / 362880.0f);
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, -1.0f / 5040.0f));
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, 1.0f / 120.0f));
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, -1.0f / 6.0f));
  return hn::Add(x, hn::Mul(hn::Mul(p, x2), x));
}
V CosReduced(D d, V x) {
  const V x2 = hn::Mul(x, x);
  V p = hn::Set(d, -1.0f / 3628800.0f);
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, 1.0f / 40320.0f));
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, -1.0f / 720.0f));
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, 1.0f / 24.0f));
  p = hn::Add(hn::Mul(p, x2), hn::Set(d, -0.5f));
  return hn::Add(hn::Set(d, 1.0f), hn::Mul(p, x2));
}

// sin and cos of (pi / 2) t for t >= 0: t = q + f, q the nearest integer (t - q is exact),
// then the quadrant q mod 4: sin = (sf, cf, -sf, -cf), cos = (cf, -sf, -cf, sf).
void SinCosQuarterTurns(D d, V t, V& s, V& c) {
  using DI = hn::RebindToSigned<D>;
  const DI di;
  const V q = hn::Round(t);
  const V f = hn::Mul(hn::Sub(t, q), hn::Set(d, PiOver2));
  const V sf = SinReduced(d, f), cf = CosReduced(d, f);
  const auto quadrant = hn::And(hn::ConvertTo(di, q), hn::Set(di, 3));
  const auto odd = hn::RebindMask(d, hn::Eq(hn::And(quadrant, hn::Set(di, 1)), hn::Set(di, 1)));
  const auto negateSin = hn::RebindMask(d, hn::Gt(quadrant, hn::Set(di, 1)));
  const auto negateCos =
      hn::RebindMask(d, hn::Eq(hn::And(hn::Add(quadrant, hn::Set(di, 1)), hn::Set(di, 2)), hn::Set(di, 2)));
  const V s0 = hn::IfThenElse(odd, cf, sf), c0 = hn::IfThenElse(odd, sf, cf);
  s = hn::IfThenElse(negateSin, hn::Neg(s0), s0);
  c = hn::IfThenElse(negateCos, hn::Neg(c0), c0);
}

// atan(x) for 0 <= x <= 1: atan x = pi/4 + atan((x - 1) / (x + 1)) above tan(pi/8), then the
// Taylor series y - y^3/3 + y^5/5 - ... to y^21 on |y| <= tan(pi/8) (truncation below 1e-10).
V AtanUnit(D d, V x) {
  const auto high = hn::Gt(x, hn::Set(d, 0.41421356f));
  const V one = hn::Set(d, 1.0f);
  const V y = hn::IfThenElse(high, hn::Div(hn::Sub(x, one), hn::Add(x, one)), x);
  const V y2 = hn::Mul(y, y);
  // p = -1/3 + y^2/5 - y^4/7 + ... + y^18/21, by Horner from the highest power.
  V p = hn::Set(d, 1.0f / 21.0f);
  for (int k = 8; k >= 0; --k) {
    const float c = (k % 2 == 0 ? -1.0f : 1.0f) / float(2 * k + 3);
    p = hn::Add(hn::Mul(p, y2), hn::Set(d, c));
  }
  const V r = hn::Add(y, hn::Mul(hn::Mul(p, y2), y));
  return hn::IfThenElse(high, hn::Add(hn::Set(d, Pi / 4), r), r);
}

// atan2(y, x) for y >= 0.
V Atan2NonNegative(D d, V y, V x) {
  const V ax = hn::Abs(x);
  const V big = hn::Max(y, ax), small = hn::Min(y, ax);
  const V t = AtanUnit(d, hn::IfThenElseZero(hn::Gt(big, hn::Zero(d)), hn::Div(small, big)));
  const V a = hn::IfThenElse(hn::Gt(y, ax), hn::Sub(hn::Set(d, PiOver2), t), t);
  return hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, Pi), a), a);
}

// The solid angle of the triangle (a, b, c) from the origin, given its triple product:
// tan(Omega / 2) = [a b c] / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|).
V TriangleSolidAngle(D d, V3 a, V3 b, V3 c, V triple) {
  const V la = Length(a), lb = Length(b), lc = Length(c);
  const V den = hn::Add(hn::Add(hn::Add(hn::Mul(hn::Mul(la, lb), lc), hn::Mul(Dot(a, b), lc)), hn::Mul(Dot(b, c), la)),
                        hn::Mul(Dot(c, a), lb));
  return hn::Mul(hn::Set(d, 2.0f), Atan2NonNegative(d, triple, den));
}

// cos and sin of the interior angle between great-circle edges of unit normals a, b:
// cos g = -a.b, sin g = |a x b|.
void InteriorAngle(V3 a, V3 b, V& c, V& s) {
  c = hn::Neg(Dot(a, b));
  s = Length(Cross(a, b));
}

// A sphere seen from the point (AreaLight::SphereCapOneMinusCos and Faces, LightFromPoint's
// solid angle 2 pi (1 - cos alpha)), in the scalar code's operations.
void SetupSphere(D d, const SamplingLight& light, V3 p, V lobe, size_t i, SamplingSetup& out) {
  auto store = [&](SamplingSetup::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V3 toCentre = Sub3(Set3(d, light.centre), p);
  const V distance2 = Dot(toCentre, toCentre);
  const auto faces = hn::Gt(hn::Sqrt(distance2), hn::Set(d, light.radius + light.planeTolerance));
  const V sin2 = hn::Min(hn::Div(hn::Set(d, light.radius * light.radius), distance2), one);
  const V cap = hn::Div(sin2, hn::Add(one, SafeSqrt(d, hn::Sub(one, sin2))));
  const V3 axis = Scale3(toCentre, hn::Div(one, hn::Sqrt(distance2)));
  const V solidAngle = hn::IfThenElseZero(faces, hn::Mul(hn::Set(d, TwoPi), cap));
  lobe = hn::IfThenElse(hn::Gt(solidAngle, zero), lobe, one);
  store(SamplingSetup::LobeProbability, lobe);
  store(SamplingSetup::LightWeight, hn::Sub(one, lobe));
  store(SamplingSetup::SolidAngle, solidAngle);
  store(SamplingSetup::AreaSampling, zero);
  store(SamplingSetup::NeedsDouble, zero);
  store(SamplingSetup::AxisX, axis.x);
  store(SamplingSetup::AxisY, axis.y);
  store(SamplingSetup::AxisZ, axis.z);
  store(SamplingSetup::CapOneMinusCos, cap);
}

// A disk seen from the point: sampled by area wherever it faces the point (LightFromPoint keeps
// its solid angle's sign only: 1).
void SetupDisk(D d, const SamplingLight& light, V3 p, V lobe, size_t i, SamplingSetup& out) {
  auto store = [&](SamplingSetup::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V side = Dot(Set3(d, light.n), Sub3(p, Set3(d, light.v[0])));
  const V tolerance = hn::Set(d, light.planeTolerance);
  const auto faces = light.twoSided ? hn::Gt(hn::Abs(side), tolerance) : hn::Gt(side, tolerance);
  const V solidAngle = hn::IfThenElseZero(faces, one);
  lobe = hn::IfThenElse(faces, lobe, one);
  store(SamplingSetup::LobeProbability, lobe);
  store(SamplingSetup::LightWeight, hn::Sub(one, lobe));
  store(SamplingSetup::SolidAngle, solidAngle);
  store(SamplingSetup::AreaSampling, one);
  store(SamplingSetup::NeedsDouble, zero);
}

// A tube seen from the point: sampled by area wherever the point lies outside it (AreaLight::Faces:
// farther than the radius from the segment; LightFromPoint keeps its solid angle's sign only).
void SetupTube(D d, const SamplingLight& light, V3 p, V lobe, size_t i, SamplingSetup& out) {
  auto store = [&](SamplingSetup::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V3 e0 = Set3(d, light.end0), axis = Set3(d, light.axis);
  const V t = Clamp(hn::Div(Dot(Sub3(p, e0), axis), Dot(axis, axis)), zero, one);
  const V3 offset = Sub3(p, Add3(e0, Scale3(axis, t)));
  const auto faces = hn::Gt(Length(offset), hn::Set(d, light.radius + light.planeTolerance));
  lobe = hn::IfThenElse(faces, lobe, one);
  store(SamplingSetup::LobeProbability, lobe);
  store(SamplingSetup::LightWeight, hn::Sub(one, lobe));
  store(SamplingSetup::SolidAngle, hn::IfThenElseZero(faces, one));
  store(SamplingSetup::AreaSampling, one);
  store(SamplingSetup::NeedsDouble, zero);
}

void Setup(const SamplingPoints& points, const SamplingLight& light, const float* diffuseIntegral,
           const float* specularIntegral, size_t i, SamplingSetup& out) {
  const D d;
  auto load = [&](SamplingPoints::Field f) { return hn::LoadU(d, points[f] + i); };
  auto store = [&](SamplingSetup::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V3 p{load(SamplingPoints::Px), load(SamplingPoints::Py), load(SamplingPoints::Pz)};

  // P_brdf = clamp(lerp(I_S, I_D, P_diff)); lobes only where the light cannot be sampled.
  const V pDiff = load(SamplingPoints::DiffuseProbability);
  const V iD = hn::LoadU(d, diffuseIntegral + i), iS = hn::LoadU(d, specularIntegral + i);
  V lobe = Clamp(hn::Add(iS, hn::Mul(pDiff, hn::Sub(iD, iS))), zero, one);
  if (light.sphere) return SetupSphere(d, light, p, lobe, i, out);
  if (light.disk) return SetupDisk(d, light, p, lobe, i, out);
  if (light.tube) return SetupTube(d, light, p, lobe, i, out);

  // AreaLight::Faces.
  const V3 v0 = Set3(d, light.v[0]), n = Set3(d, light.n);
  const V side = Dot(n, Sub3(p, v0));
  const V tolerance = hn::Set(d, light.planeTolerance);
  const auto faces = light.twoSided ? hn::Gt(hn::Abs(side), tolerance) : hn::Gt(side, tolerance);

  // The rectangle's frame (Urena et al. 2013, section 3): z0 < 0.
  const V3 toCorner = Sub3(v0, p);
  V3 ez = Set3(d, light.ez);
  V z0 = Dot(toCorner, ez);
  const auto flip = hn::Gt(z0, zero);
  const V flipZ = hn::IfThenElse(flip, hn::Set(d, -1.0f), one);
  z0 = hn::Mul(z0, flipZ);
  const V x0 = Dot(toCorner, Set3(d, light.ex)), y0 = Dot(toCorner, Set3(d, light.ey));
  const V x1 = hn::Add(x0, hn::Set(d, light.lengthX)), y1 = hn::Add(y0, hn::Set(d, light.lengthY));

  // The solid angle, two triangles (v00 v10 v11), (v00 v11 v01), each of triple product
  // |z0| (x1 - x0) (y1 - y0).
  const V3 v00{x0, y0, z0}, v10{x1, y0, z0}, v11{x1, y1, z0}, v01{x0, y1, z0};
  const V triple = hn::Mul(hn::Mul(hn::Abs(z0), hn::Set(d, light.lengthX)), hn::Set(d, light.lengthY));
  V solidAngle = hn::Add(TriangleSolidAngle(d, v00, v10, v11, triple), TriangleSolidAngle(d, v00, v11, v01, triple));
  solidAngle = hn::IfThenElseZero(hn::And(faces, hn::Ne(z0, zero)), solidAngle);

  // The edges' great-circle normals, and k through its cosine and sine.
  const V3 n0 = Normalize(d, Cross(v00, v10)), n2 = Normalize(d, Cross(v11, v01)), n3 = Normalize(d, Cross(v01, v00));
  V c2, s2, c3, s3;
  InteriorAngle(n2, n3, c2, s2);
  InteriorAngle(n3, n0, c3, s3);
  // k = 2 pi - (g2 + g3): cos k = cos(g2 + g3), sin k = -sin(g2 + g3).
  const V cosK = hn::Sub(hn::Mul(c2, c3), hn::Mul(s2, s3));
  const V sinK = hn::Neg(hn::Add(hn::Mul(s2, c3), hn::Mul(c2, s3)));

  const auto visible = hn::Gt(solidAngle, zero);
  lobe = hn::IfThenElse(visible, lobe, one);
  store(SamplingSetup::LobeProbability, lobe);
  store(SamplingSetup::LightWeight, hn::Sub(one, lobe));
  store(SamplingSetup::SolidAngle, solidAngle);
  store(SamplingSetup::AreaSampling, hn::IfThenElseZero(hn::Lt(solidAngle, hn::Set(d, SmallSolidAngle)), one));
  store(SamplingSetup::FlipZ, flipZ);
  store(SamplingSetup::X0, x0);
  store(SamplingSetup::Y0, y0);
  store(SamplingSetup::Z0, z0);
  store(SamplingSetup::X1, x1);
  store(SamplingSetup::Y1, y1);
  store(SamplingSetup::B0, n0.z);
  store(SamplingSetup::B1, n2.z);
  store(SamplingSetup::CosK, cosK);
  store(SamplingSetup::SinK, sinK);
  const V extent = hn::Max(hn::Max(hn::Abs(x0), hn::Abs(x1)), hn::Max(hn::Abs(y0), hn::Abs(y1)));
  const auto grazing = hn::And(visible, hn::Gt(extent, hn::Mul(hn::Set(d, GrazingRatio), hn::Abs(z0))));
  store(SamplingSetup::NeedsDouble, hn::IfThenElseZero(grazing, one));
}

// SphericalRectangle::Sample (Urena et al. 2013, Algorithm 1), in float with cos(k + u S) and
// sin(k + u S) by the angle sum: the point on the light, relative to the shading point.
V3 SampleSphericalRectangle(D d, const SamplingLight& light, V3 p, const SamplingSetup& setup, size_t i, V ux, V uy) {
  auto load = [&](SamplingSetup::Field f) { return hn::LoadU(d, setup[f] + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V solidAngle = load(SamplingSetup::SolidAngle), b0 = load(SamplingSetup::B0), b1 = load(SamplingSetup::B1);
  const V cosK = load(SamplingSetup::CosK), sinK = load(SamplingSetup::SinK);
  const V x0 = load(SamplingSetup::X0), y0 = load(SamplingSetup::Y0), z0 = load(SamplingSetup::Z0);
  const V x1 = load(SamplingSetup::X1), y1 = load(SamplingSetup::Y1);
  // t = u S; sin t = 2 sin(t/2) cos(t/2), 1 - cos t = 2 sin^2(t/2); t / 2 in quarter turns.
  V sh, ch;
  SinCosQuarterTurns(d, hn::Mul(hn::Mul(ux, solidAngle), hn::Set(d, 1.0f / Pi)), sh, ch);
  const V sinT = hn::Mul(hn::Set(d, 2.0f), hn::Mul(sh, ch));
  const V oneMinusCosT = hn::Mul(hn::Set(d, 2.0f), hn::Mul(sh, sh));
  const V cosAu = hn::Sub(cosK, hn::Add(hn::Mul(cosK, oneMinusCosT), hn::Mul(sinK, sinT)));
  const V sinAu = hn::Add(hn::Sub(sinK, hn::Mul(sinK, oneMinusCosT)), hn::Mul(cosK, sinT));
  const V fu = hn::Div(hn::Sub(hn::Mul(cosAu, b0), b1), sinAu);
  V cu = hn::Div(CopySignOne(d, fu), hn::Sqrt(hn::Add(hn::Mul(fu, fu), hn::Mul(b0, b0))));
  cu = Clamp(cu, hn::Set(d, -1.0f), one);
  V xu = hn::Div(hn::Neg(hn::Mul(cu, z0)), hn::Sqrt(hn::Max(zero, hn::Sub(one, hn::Mul(cu, cu)))));
  xu = Clamp(xu, x0, x1);
  const V dist = hn::Sqrt(hn::Add(hn::Mul(xu, xu), hn::Mul(z0, z0)));
  const V d2 = hn::Mul(dist, dist);
  const V h0 = hn::Div(y0, hn::Sqrt(hn::Add(d2, hn::Mul(y0, y0))));
  const V h1 = hn::Div(y1, hn::Sqrt(hn::Add(d2, hn::Mul(y1, y1))));
  const V hv = hn::Add(h0, hn::Mul(uy, hn::Sub(h1, h0)));
  const V hv2 = hn::Mul(hv, hv);
  const V yv = hn::IfThenElse(hn::Lt(hv2, one), hn::Div(hn::Mul(hv, dist), hn::Sqrt(hn::Sub(one, hv2))), y1);
  const V yc = Clamp(yv, y0, y1);
  const V flip = load(SamplingSetup::FlipZ);
  const V3 ez = Scale3(Set3(d, light.ez), flip);
  return Add3(Add3(Add3(p, Scale3(Set3(d, light.ex), xu)), Scale3(Set3(d, light.ey), yc)), Scale3(ez, z0));
}

// AreaLight's area sampling of a rectangle: a fan triangle by area (u.x reused), then
// uniform in it.
V3 SampleByArea(D d, const SamplingLight& light, V ux, V uy) {
  const V w0 = hn::Set(d, light.triangleArea[0]), w1 = hn::Set(d, light.triangleArea[1]);
  const V scaled = hn::Mul(ux, hn::Set(d, light.area));
  const auto first = hn::Lt(scaled, w0);
  const V reused = hn::IfThenElse(first, hn::Div(scaled, w0), hn::Div(hn::Sub(scaled, w0), w1));
  const V u = Clamp(reused, hn::Zero(d), hn::Set(d, OneMinusEpsilon));
  const V3 a = Set3(d, light.v[0]);
  const V3 b = Select3(first, Set3(d, light.v[1]), Set3(d, light.v[2]));
  const V3 c = Select3(first, Set3(d, light.v[2]), Set3(d, light.v[3]));
  const V su = hn::Sqrt(u);
  const V one = hn::Set(d, 1.0f);
  return Add3(Add3(Scale3(a, hn::Sub(one, su)), Scale3(b, hn::Mul(su, hn::Sub(one, uy)))), Scale3(c, hn::Mul(su, uy)));
}

// SampleUniformDiskConcentric (Shirley & Chiu 1997): a point of the unit disk.
void SampleConcentricDisk(D d, V ux, V uy, V& dx, V& dy) {
  const V one = hn::Set(d, 1.0f), two = hn::Set(d, 2.0f), zero = hn::Zero(d);
  const V ox = hn::Sub(hn::Mul(two, ux), one), oy = hn::Sub(hn::Mul(two, uy), one);
  const auto alongX = hn::Gt(hn::Abs(ox), hn::Abs(oy));
  const V r = hn::IfThenElse(alongX, ox, oy);
  // theta = (pi/4) (oy / ox), or pi/2 - (pi/4) (ox / oy): sin and cos of phi = (pi/4) ratio.
  const V ratio = hn::IfThenElse(alongX, hn::Div(oy, ox), hn::Div(ox, oy));
  const V phi = hn::Mul(hn::Set(d, Pi / 4), ratio);
  const V s = SinReduced(d, phi), c = CosReduced(d, phi);
  const auto origin = hn::And(hn::Eq(ox, zero), hn::Eq(oy, zero));
  dx = hn::IfThenElseZero(hn::Not(origin), hn::Mul(r, hn::IfThenElse(alongX, c, s)));
  dy = hn::IfThenElseZero(hn::Not(origin), hn::Mul(r, hn::IfThenElse(alongX, s, c)));
}

// SampleCosineHemisphere: the concentric disk lifted to the hemisphere.
V3 SampleCosine(D d, V ux, V uy) {
  const V one = hn::Set(d, 1.0f);
  V dx, dy;
  SampleConcentricDisk(d, ux, uy, dx, dy);
  const V dz = SafeSqrt(d, hn::Sub(hn::Sub(one, hn::Mul(dx, dx)), hn::Mul(dy, dy)));
  return {dx, dy, dz};
}

// Bsdf::SampleSpecular: a GGX visible normal (Heitz 2018), reflected.
V3 SampleSpecular(D d, V3 wo, V alpha, V ux, V uy) {
  const V one = hn::Set(d, 1.0f), zero = hn::Zero(d);
  const V3 vh = Normalize(d, V3{hn::Mul(alpha, wo.x), hn::Mul(alpha, wo.y), wo.z});
  const V lensq = hn::Add(hn::Mul(vh.x, vh.x), hn::Mul(vh.y, vh.y));
  const auto tilted = hn::Gt(lensq, zero);
  const V inv = hn::Div(one, hn::Sqrt(lensq));
  const V3 t1{hn::IfThenElse(tilted, hn::Mul(hn::Neg(vh.y), inv), one), hn::IfThenElseZero(tilted, hn::Mul(vh.x, inv)),
              zero};
  const V3 t2 = Cross(vh, t1);
  const V r = hn::Sqrt(ux);
  V sinPhi, cosPhi;
  SinCosQuarterTurns(d, hn::Mul(uy, hn::Set(d, 4.0f)), sinPhi, cosPhi);
  const V p1 = hn::Mul(r, cosPhi);
  V p2 = hn::Mul(r, sinPhi);
  const V s = hn::Mul(hn::Set(d, 0.5f), hn::Add(one, vh.z));
  p2 = hn::Add(hn::Mul(hn::Sub(one, s), SafeSqrt(d, hn::Sub(one, hn::Mul(p1, p1)))), hn::Mul(s, p2));
  const V3 nh = Add3(Add3(Scale3(t1, p1), Scale3(t2, p2)),
                     Scale3(vh, SafeSqrt(d, hn::Sub(hn::Sub(one, hn::Mul(p1, p1)), hn::Mul(p2, p2)))));
  const V3 h = Normalize(d, V3{hn::Mul(alpha, nh.x), hn::Mul(alpha, nh.y), hn::Max(hn::Set(d, 1e-6f), nh.z)});
  return Sub3(Scale3(h, hn::Mul(hn::Set(d, 2.0f), Dot(wo, h))), wo);
}

// Ggx::D, Lambda.
V GgxD(D d, V alpha, V3 h) {
  const V a2 = hn::Mul(alpha, alpha);
  const V t = hn::Add(hn::Add(hn::Mul(h.x, h.x), hn::Mul(h.y, h.y)), hn::Mul(a2, hn::Mul(h.z, h.z)));
  return hn::IfThenElseZero(hn::Gt(h.z, hn::Zero(d)), hn::Div(a2, hn::Mul(hn::Mul(hn::Set(d, Pi), t), t)));
}
V GgxLambda(D d, V alpha, V z) {
  const V cos2 = hn::Mul(z, z);
  const V tan2 = hn::Div(hn::Max(hn::Zero(d), hn::Sub(hn::Set(d, 1.0f), cos2)), cos2);
  const V lambda =
      hn::Div(hn::Sub(hn::Sqrt(hn::Add(hn::Set(d, 1.0f), hn::Mul(hn::Mul(alpha, alpha), tan2))), hn::Set(d, 1.0f)),
              hn::Set(d, 2.0f));
  return hn::IfThenElse(hn::Le(cos2, hn::Zero(d)), hn::Set(d, 1e30f), lambda);
}

struct Material {
  V3 wo;
  V alpha, hasSpecular, diffuse[3], f0[3], f90[3];
};

// The half vector of (wo, wi) where both are above the horizon and it exists.
struct HalfVector {
  V3 h;
  M valid;
};
HalfVector Half(D d, V3 wo, V3 wi) {
  const V3 sum = Add3(wo, wi);
  const auto above = hn::And(hn::Gt(wo.z, hn::Zero(d)), hn::Gt(wi.z, hn::Zero(d)));
  return {Normalize(d, sum), hn::And(above, hn::Ne(Dot(sum, sum), hn::Zero(d)))};
}

// Bsdf::SpecularPDF: D_wo(h) / (4 wo.h).
V SpecularPdf(D d, const Material& m, const HalfVector& hv) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V woh = Dot(m.wo, hv.h);
  const V g1 = hn::Div(one, hn::Add(one, GgxLambda(d, m.alpha, m.wo.z)));
  const V visible = hn::Div(hn::Mul(hn::Mul(g1, hn::Max(zero, woh)), GgxD(d, m.alpha, hv.h)), m.wo.z);
  const V pdf = hn::Div(visible, hn::Mul(hn::Set(d, 4.0f), woh));
  return hn::IfThenElseZero(hn::And(hv.valid, hn::Gt(woh, zero)), pdf);
}

// Bsdf::Eval for channel c, given the shared specular factor D G2 / (4 wo.z wi.z) and Fresnel's m^5.
V EvalChannel(D d, const Material& m, int c, M diffuseOn, M specularOn, V specular, V m5) {
  const V diffuse = hn::IfThenElseZero(diffuseOn, hn::Mul(m.diffuse[c], hn::Set(d, InvPi)));
  const V fresnel = hn::Add(m.f0[c], hn::Mul(hn::Sub(m.f90[c], m.f0[c]), m5));
  return hn::Add(diffuse, hn::IfThenElseZero(specularOn, hn::Mul(fresnel, specular)));
}

// AreaLight::Intersect for a rectangle: the distance along (p, wi), where it hits.
V IntersectRectangle(D d, const SamplingLight& light, V3 p, V3 wi, M& hit) {
  const V zero = hn::Zero(d);
  const V3 n = Set3(d, light.n);
  const V denom = Dot(n, wi);
  const V t = hn::Div(Dot(n, Sub3(Set3(d, light.v[0]), p)), denom);
  hit = hn::And(hn::Ne(denom, zero), hn::Gt(t, zero));
  const V3 x = Add3(p, Scale3(wi, t));
  for (int k = 0; k < 4; ++k) {
    const V3 a = Set3(d, light.v[k]), b = Set3(d, light.v[(k + 1) % 4]);
    hit = hn::And(hit, hn::Not(hn::Lt(Dot(Cross(Sub3(b, a), Sub3(x, a)), n), zero)));
  }
  return t;
}

// AreaLight::Intersect for a disk: its plane, within its radius of the centre.
V IntersectDisk(D d, const SamplingLight& light, V3 p, V3 wi, M& hit) {
  const V zero = hn::Zero(d);
  const V3 n = Set3(d, light.n);
  const V denom = Dot(n, wi);
  const V t = hn::Div(Dot(n, Sub3(Set3(d, light.v[0]), p)), denom);
  const V3 offset = Sub3(Add3(p, Scale3(wi, t)), Set3(d, light.centre));
  hit = hn::And(hn::And(hn::Ne(denom, zero), hn::Gt(t, zero)),
                hn::Not(hn::Gt(Dot(offset, offset), hn::Set(d, light.radius * light.radius))));
  return t;
}

// AreaLight::SampleTube: a point uniform by area over the capsule and the surface's normal there:
// the side with probability 2 pi r L / A (t = u.x / share, phi = 2 pi u.y), else a uniform
// direction of the sphere (SampleUniformSphere, u.x rescaled) about the end it points from.
V3 SampleTubeByArea(D d, const SamplingLight& light, V ux, V uy, V3& normal) {
  const V one = hn::Set(d, 1.0f), share = hn::Set(d, light.sideShare);
  const auto onSide = hn::Lt(ux, share);
  V sinPhi, cosPhi;
  SinCosQuarterTurns(d, hn::Mul(uy, hn::Set(d, 4.0f)), sinPhi, cosPhi);
  const V3 fx = Set3(d, light.frameX), fy = Set3(d, light.frameY), unit = Set3(d, light.unit);
  const V3 radial = Add3(Scale3(fx, cosPhi), Scale3(fy, sinPhi));
  const V3 sidePoint = Add3(Add3(Set3(d, light.end0), Scale3(Set3(d, light.axis), hn::Div(ux, share))),
                            Scale3(radial, hn::Set(d, light.radius)));
  const V us = hn::Min(hn::Div(hn::Sub(ux, share), hn::Set(d, 1 - light.sideShare)), hn::Set(d, OneMinusEpsilon));
  const V z = hn::Sub(one, hn::Mul(hn::Set(d, 2.0f), us));
  const V r = SafeSqrt(d, hn::Sub(one, hn::Mul(z, z)));
  const V3 capNormal = Add3(Add3(Scale3(fx, hn::Mul(r, cosPhi)), Scale3(fy, hn::Mul(r, sinPhi))), Scale3(unit, z));
  const V3 end = Select3(hn::Gt(Dot(capNormal, unit), hn::Zero(d)), Set3(d, light.end1), Set3(d, light.end0));
  const V3 capPoint = Add3(end, Scale3(capNormal, hn::Set(d, light.radius)));
  normal = Select3(onSide, radial, capNormal);
  return Select3(onSide, sidePoint, capPoint);
}

// AreaLight::Intersect for a tube: the nearest entry of the ray into the capsule (its end spheres
// and the cylinder between), and |cos| of the surface normal there with the ray.
V IntersectCapsule(D d, const SamplingLight& light, V3 p, V3 wi, M& hit, V& cosHit) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f), r2 = hn::Set(d, light.radius * light.radius);
  const V big = hn::Set(d, 3.40282347e38f);
  V best = big;
  // (Squared distances of closest approach as |a x w|^2 and |op - wp qb / qa|^2, not differences
  // of squares: in float those cancel for a thin or far tube, which double hides in the scalar code.)
  for (const float* centre : {light.end0, light.end1}) {
    const V3 toCentre = Sub3(Set3(d, centre), p);
    const V along = Dot(toCentre, wi);
    const V3 across = Cross(toCentre, wi);
    const V miss2 = Dot(across, across);
    const V h = SafeSqrt(d, hn::Sub(r2, miss2));
    const V near = hn::Sub(along, h), far = hn::Add(along, h);
    const V t = hn::IfThenElse(hn::Gt(near, zero), near, far);
    best = hn::IfThenElse(hn::And(hn::And(hn::Le(miss2, r2), hn::Gt(t, zero)), hn::Lt(t, best)), t, best);
  }
  // The side: |(p + t wi - p0) x u| = r, between the ends.
  const V3 unit = Set3(d, light.unit), fromEnd = Sub3(p, Set3(d, light.end0));
  const V3 wp = Sub3(wi, Scale3(unit, Dot(wi, unit))), op = Sub3(fromEnd, Scale3(unit, Dot(fromEnd, unit)));
  const V qa = Dot(wp, wp), qb = Dot(wp, op);
  const V3 closest = Sub3(op, Scale3(wp, hn::Div(qb, qa)));
  const V disc = hn::Mul(qa, hn::Sub(r2, Dot(closest, closest)));  // qb^2 - qa (|op|^2 - r^2)
  const V root = SafeSqrt(d, disc);
  const auto solvable = hn::And(hn::Gt(qa, zero), hn::Ge(disc, zero));
  const V length = hn::Set(d, light.length);
  M sideFound = hn::Lt(one, zero);
  V sideT = zero;
  for (const bool first : {true, false}) {
    const V t = hn::Div(first ? hn::Sub(hn::Neg(qb), root) : hn::Sub(root, qb), qa);
    const V s = Dot(Add3(fromEnd, Scale3(wi, t)), unit);
    const auto ok =
        hn::AndNot(sideFound, hn::And(solvable, hn::And(hn::Gt(t, zero), hn::And(hn::Ge(s, zero), hn::Le(s, length)))));
    sideT = hn::IfThenElse(ok, t, sideT);
    sideFound = hn::Or(sideFound, ok);
  }
  best = hn::IfThenElse(hn::And(sideFound, hn::Lt(sideT, best)), sideT, best);
  hit = hn::Lt(best, big);
  // The normal at the hit: from the segment's nearest point.
  const V3 axis = Set3(d, light.axis);
  const V3 x = Add3(p, Scale3(wi, best));
  const V along = Clamp(hn::Div(Dot(Sub3(x, Set3(d, light.end0)), axis), Dot(axis, axis)), zero, one);
  const V3 radial = Sub3(x, Add3(Set3(d, light.end0), Scale3(axis, along)));
  cosHit = hn::Div(hn::Abs(Dot(radial, wi)), Length(radial));
  return best;
}

// AreaLight's disk sampling: the concentric map in the disk's frame.
V3 SampleDiskByArea(D d, const SamplingLight& light, V ux, V uy) {
  V dx, dy;
  SampleConcentricDisk(d, ux, uy, dx, dy);
  const V3 across = Add3(Scale3(Set3(d, light.frameX), dx), Scale3(Set3(d, light.frameY), dy));
  return Add3(Set3(d, light.centre), Scale3(across, hn::Set(d, light.radius)));
}

// AreaLight::Intersect for a sphere: the nearer root along (p, wi), where the ray meets it in front.
V IntersectSphere(D d, const SamplingLight& light, V3 p, V3 wi, M& hit) {
  const V3 toCentre = Sub3(Set3(d, light.centre), p);
  const V along = Dot(toCentre, wi);
  const V3 c = Cross(toCentre, wi);
  const V miss2 = Dot(c, c), r2 = hn::Set(d, light.radius * light.radius);
  const V t = hn::Sub(along, hn::Sqrt(hn::Max(hn::Sub(r2, miss2), hn::Zero(d))));
  hit = hn::And(hn::And(hn::Gt(along, hn::Zero(d)), hn::Le(miss2, r2)), hn::Gt(t, hn::Zero(d)));
  return t;
}

// AreaLight::SampleSphere: a direction uniform in the cap, 1 - cos(theta) = u.x (1 - cos alpha),
// and the distance to the sphere's near side along it (valid where it is positive).
V3 SampleSphereCap(D d, const SamplingLight& light, V3 p, const SamplingSetup& setup, size_t i, V ux, V uy,
                   V& distance) {
  auto load = [&](SamplingSetup::Field f) { return hn::LoadU(d, setup[f] + i); };
  const V one = hn::Set(d, 1.0f);
  const V oneMinusCos = hn::Mul(ux, load(SamplingSetup::CapOneMinusCos));
  const V cosTheta = hn::Sub(one, oneMinusCos);
  const V sinTheta = SafeSqrt(d, hn::Mul(oneMinusCos, hn::Sub(hn::Set(d, 2.0f), oneMinusCos)));
  V sinPhi, cosPhi;
  SinCosQuarterTurns(d, hn::Mul(uy, hn::Set(d, 4.0f)), sinPhi, cosPhi);
  const V3 axis{load(SamplingSetup::AxisX), load(SamplingSetup::AxisY), load(SamplingSetup::AxisZ)};
  V3 x, y;
  FrameFromZ(d, axis.x, axis.y, axis.z, x.x, x.y, x.z, y.x, y.y, y.z);
  const V3 wi = Normalize(d, Add3(Add3(Scale3(x, hn::Mul(sinTheta, cosPhi)), Scale3(y, hn::Mul(sinTheta, sinPhi))),
                                  Scale3(axis, cosTheta)));
  const V3 toCentre = Sub3(Set3(d, light.centre), p);
  const V along = Dot(toCentre, wi);
  const V3 c = Cross(toCentre, wi);
  distance = hn::Sub(along, SafeSqrt(d, hn::Sub(hn::Set(d, light.radius * light.radius), Dot(c, c))));
  return wi;
}

void SampleBatch(const SamplingPoints& points, const SamplingLight& light, const SamplingSetup& setup,
                 const SamplingNumbers& numbers, size_t i, SamplingResults& out) {
  const D d;
  auto load = [&](SamplingPoints::Field f) { return hn::LoadU(d, points[f] + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V3 p{load(SamplingPoints::Px), load(SamplingPoints::Py), load(SamplingPoints::Pz)};
  const V3 sx{load(SamplingPoints::Sxx), load(SamplingPoints::Sxy), load(SamplingPoints::Sxz)};
  const V3 sy{load(SamplingPoints::Syx), load(SamplingPoints::Syy), load(SamplingPoints::Syz)};
  const V3 sz{load(SamplingPoints::Szx), load(SamplingPoints::Szy), load(SamplingPoints::Szz)};
  Material m;
  m.wo = {load(SamplingPoints::Wox), load(SamplingPoints::Woy), load(SamplingPoints::Woz)};
  m.alpha = load(SamplingPoints::Alpha);
  m.hasSpecular = load(SamplingPoints::HasSpecular);
  for (int c = 0; c < 3; ++c) {
    m.diffuse[c] = load(SamplingPoints::Field(SamplingPoints::DiffuseR + c));
    m.f0[c] = load(SamplingPoints::Field(SamplingPoints::F0R + c));
    m.f90[c] = load(SamplingPoints::Field(SamplingPoints::F90R + c));
  }
  const V pDiff = load(SamplingPoints::DiffuseProbability);
  const V lobeP = hn::LoadU(d, setup[SamplingSetup::LobeProbability] + i);
  const V lightW = hn::LoadU(d, setup[SamplingSetup::LightWeight] + i);
  const V solidAngle = hn::LoadU(d, setup[SamplingSetup::SolidAngle] + i);
  const auto byArea = hn::Gt(hn::LoadU(d, setup[SamplingSetup::AreaSampling] + i), zero);
  const V uStrategy = hn::LoadU(d, numbers.strategy.data() + i);
  const V ux = hn::LoadU(d, numbers.u0.data() + i), uy = hn::LoadU(d, numbers.u1.data() + i);

  // The strategy (ShadowRayMis::Draw): a lobe when uStrategy < P_brdf, the diffuse one when
  // uStrategy < P_brdf P_diff (without a division), else the light.
  const auto lobe = hn::Lt(uStrategy, lobeP);
  const auto diffuse =
      hn::Or(hn::Ge(pDiff, one), hn::And(hn::Gt(pDiff, zero), hn::Lt(uStrategy, hn::Mul(lobeP, pDiff))));
  const auto specularLanes = hn::AndNot(diffuse, lobe);

  // The lobe sample, in the shading frame, then in the world.
  // Each sampler runs only where a lane of the batch uses it; the others' lanes are ignored.
  V3 wiLobe{zero, zero, zero};
  if (!hn::AllFalse(d, hn::And(lobe, diffuse))) wiLobe = SampleCosine(d, ux, uy);
  if (!hn::AllFalse(d, specularLanes))
    wiLobe = Select3(specularLanes, SampleSpecular(d, m.wo, m.alpha, ux, uy), wiLobe);
  const auto lobeValid = hn::Gt(wiLobe.z, zero);
  const V3 lobeWorld = Normalize(d, Add3(Add3(Scale3(sx, wiLobe.x), Scale3(sy, wiLobe.y)), Scale3(sz, wiLobe.z)));

  // The light sample (AreaLight::SampleTowards): the point, its direction and distance; a
  // sphere's from its cap.
  const auto lightLanes = hn::Not(lobe);
  V3 lightWorld;
  V dist, dist2;
  V3 tubeNormal{zero, zero, zero};  // a tube's surface normal at the light sample
  if (light.sphere) {
    lightWorld = SampleSphereCap(d, light, p, setup, i, ux, uy, dist);
    dist2 = hn::IfThenElseZero(hn::Gt(dist, zero), hn::Mul(dist, dist));
  } else if (light.tube) {
    const V3 toPoint = Sub3(SampleTubeByArea(d, light, ux, uy, tubeNormal), p);
    dist2 = Dot(toPoint, toPoint);
    dist = hn::Sqrt(dist2);
    lightWorld = Scale3(toPoint, hn::Div(one, dist));
  } else {
    V3 point = p;
    if (!hn::AllFalse(d, hn::And(byArea, lightLanes)))
      point = light.disk ? SampleDiskByArea(d, light, ux, uy) : SampleByArea(d, light, ux, uy);
    const auto spherical = hn::AndNot(byArea, lightLanes);
    const auto doubled = hn::And(spherical, hn::Gt(hn::LoadU(d, setup[SamplingSetup::NeedsDouble] + i), zero));
    const auto singled = hn::AndNot(doubled, spherical);
    if (!hn::AllFalse(d, singled))
      point = Select3(singled, SampleSphericalRectangle(d, light, p, setup, i, ux, uy), point);
    if (!hn::AllFalse(d, doubled)) {
      const V3 exact{hn::LoadU(d, out.doublePoint[0].data() + i), hn::LoadU(d, out.doublePoint[1].data() + i),
                     hn::LoadU(d, out.doublePoint[2].data() + i)};
      point = Select3(doubled, exact, point);
    }
    if (light.texture) {
      const auto textured = hn::Gt(hn::LoadU(d, out.fromTexture.data() + i), zero);
      const V3 drawn{hn::LoadU(d, out.texturePoint[0].data() + i), hn::LoadU(d, out.texturePoint[1].data() + i),
                     hn::LoadU(d, out.texturePoint[2].data() + i)};
      point = Select3(textured, drawn, point);
    }
    const V3 toPoint = Sub3(point, p);
    dist2 = Dot(toPoint, toPoint);
    dist = hn::Sqrt(dist2);
    lightWorld = Scale3(toPoint, hn::Div(one, dist));
  }
  const V3 n = Set3(d, light.n);
  // (A tube's far half faces away: a sample there has cos <= 0 and is no sample.)
  const V cosLightSample = light.tube ? hn::Neg(Dot(tubeNormal, lightWorld)) : hn::Abs(Dot(n, lightWorld));
  const V areaPdf = hn::Div(dist2, hn::Mul(hn::Set(d, light.area), cosLightSample));
  const V lightSamplePdf = hn::IfThenElse(byArea, areaPdf, hn::Div(one, solidAngle));
  const auto lightValid = hn::And(hn::And(hn::Gt(dist2, zero), hn::Gt(solidAngle, zero)),
                                  hn::Or(hn::Not(byArea), hn::Gt(cosLightSample, zero)));

  // A lobe sample looks for the light, and asks the light's density.
  const V3 wi = Select3(lobe, lobeWorld, lightWorld);
  M lobeHits = hn::Lt(one, zero);
  V tHit = zero;
  V cosLightHit = hn::Abs(Dot(n, wi));
  if (!hn::AllFalse(d, lobe))
    tHit = light.sphere ? IntersectSphere(d, light, p, wi, lobeHits)
           : light.disk ? IntersectDisk(d, light, p, wi, lobeHits)
           : light.tube ? IntersectCapsule(d, light, p, wi, lobeHits, cosLightHit)
                        : IntersectRectangle(d, light, p, wi, lobeHits);
  // (AreaLight::Intersect meets a tube only from outside it, where it faces the point.)
  if (light.tube) lobeHits = hn::And(lobeHits, hn::Gt(solidAngle, zero));
  const V lobeLightPdf =
      hn::IfThenElse(byArea,
                     hn::IfThenElseZero(hn::Gt(cosLightHit, zero),
                                        hn::Div(hn::Mul(tHit, tHit), hn::Mul(hn::Set(d, light.area), cosLightHit))),
                     hn::Div(one, solidAngle));
  const auto lobeLightPdfOn = hn::And(lobeHits, hn::And(hn::Gt(lightW, zero), hn::Gt(solidAngle, zero)));
  const V lightPdf = hn::IfThenElse(lobe, hn::IfThenElseZero(lobeLightPdfOn, lobeLightPdf), lightSamplePdf);
  const auto hitsLight = SelectMask(lobe, lobeHits, lightValid);
  const V distance = hn::IfThenElse(lobe, tHit, dist);

  // q(wi) = (1 - P_brdf) q_light + P_brdf (P_diff q_diff + (1 - P_diff) q_spec).
  const V3 wl{Dot(wi, sx), Dot(wi, sy), Dot(wi, sz)};
  const HalfVector hv = Half(d, m.wo, wl);
  const V cosinePdf = hn::IfThenElseZero(hn::Gt(wl.z, zero), hn::Mul(wl.z, hn::Set(d, InvPi)));
  V lobePdf = hn::IfThenElseZero(hn::Gt(pDiff, zero), hn::Mul(pDiff, cosinePdf));
  lobePdf =
      hn::Add(lobePdf, hn::IfThenElseZero(hn::Lt(pDiff, one), hn::Mul(hn::Sub(one, pDiff), SpecularPdf(d, m, hv))));
  lobePdf = hn::IfThenElseZero(hn::Gt(wl.z, zero), lobePdf);
  const V pdf = hn::Add(hn::Mul(lightW, lightPdf), hn::IfThenElseZero(hn::Gt(lobeP, zero), hn::Mul(lobeP, lobePdf)));
  const auto drawn = SelectMask(lobe, lobeValid, lightValid);
  const auto pdfOk = hn::And(hn::Gt(pdf, zero), hn::Le(pdf, hn::Set(d, 3.40282347e38f)));

  // Emission towards the point; f L cos / q where the sample reaches the light from above.
  V emitted[3];
  // (A sphere or tube emits outwards all over: a ray meets its outside first.)
  const auto front = light.twoSided || light.sphere || light.tube ? hn::Eq(zero, zero) : hn::Lt(Dot(n, wi), zero);
  for (int c = 0; c < 3; ++c) emitted[c] = hn::IfThenElseZero(front, hn::Set(d, light.radiance[c]));
  const V maxEmitted = hn::Max(emitted[0], hn::Max(emitted[1], emitted[2]));
  const V3 ng{load(SamplingPoints::Ngx), load(SamplingPoints::Ngy), load(SamplingPoints::Ngz)};
  const auto reaches =
      hn::And(hn::And(hitsLight, hn::Gt(wl.z, zero)), hn::And(hn::Gt(Dot(wi, ng), zero), hn::Gt(maxEmitted, zero)));
  const auto hit = hn::And(hn::And(drawn, pdfOk), reaches);

  // Bsdf::Eval: diffuse / pi + F D G2 / (4 wo.z wi.z).
  const auto diffuseOn = hn::And(hn::Gt(m.wo.z, zero), hn::Gt(wl.z, zero));
  const auto specularOn = hn::And(hv.valid, hn::Gt(m.hasSpecular, zero));
  const V g2 = hn::Div(one, hn::Add(hn::Add(one, GgxLambda(d, m.alpha, m.wo.z)), GgxLambda(d, m.alpha, wl.z)));
  const V specular = hn::Div(hn::Mul(GgxD(d, m.alpha, hv.h), g2), hn::Mul(hn::Mul(hn::Set(d, 4.0f), m.wo.z), wl.z));
  const V fm = Clamp(hn::Sub(one, Dot(m.wo, hv.h)), zero, one);
  const V m5 = hn::Mul(hn::Mul(hn::Mul(fm, fm), hn::Mul(fm, fm)), fm);
  const V weight = hn::Div(wl.z, pdf);
  V value[3];
  for (int c = 0; c < 3; ++c)
    value[c] =
        hn::IfThenElseZero(hit, hn::Mul(hn::Mul(EvalChannel(d, m, c, diffuseOn, specularOn, specular, m5), emitted[c]),
                                        weight));

  hn::StoreU(hn::IfThenElseZero(hit, one), d, out.hit.data() + i);
  hn::StoreU(wi.x, d, out.wx.data() + i);
  hn::StoreU(wi.y, d, out.wy.data() + i);
  hn::StoreU(wi.z, d, out.wz.data() + i);
  hn::StoreU(pdf, d, out.pdf.data() + i);
  hn::StoreU(distance, d, out.distance.data() + i);
  hn::StoreU(value[0], d, out.valueR.data() + i);
  hn::StoreU(value[1], d, out.valueG.data() + i);
  hn::StoreU(value[2], d, out.valueB.data() + i);
}

// SamplingPoints::Set over one batch: the G-buffer's fields, the shading frame Frame::FromZ(ns),
// wo in it, and P_diff from the lobes' albedos E_D, E_S of AnalyticPoints, in the scalar order.
void SetPointsBatch(D d, const SurfacePoints& in, const AnalyticPoints& analytic, size_t i, SamplingPoints& out) {
  auto load = [&](SurfacePoints::Field f) { return hn::LoadU(d, in[f] + i); };
  auto store = [&](SamplingPoints::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const SurfacePoints::Field copied[] = {SurfacePoints::Px,       SurfacePoints::Py,       SurfacePoints::Pz,
                                         SurfacePoints::Ngx,      SurfacePoints::Ngy,      SurfacePoints::Ngz,
                                         SurfacePoints::DiffuseR, SurfacePoints::DiffuseG, SurfacePoints::DiffuseB,
                                         SurfacePoints::F0R,      SurfacePoints::F0G,      SurfacePoints::F0B,
                                         SurfacePoints::F90R,     SurfacePoints::F90G,     SurfacePoints::F90B,
                                         SurfacePoints::Alpha};
  const SamplingPoints::Field to[] = {SamplingPoints::Px,       SamplingPoints::Py,       SamplingPoints::Pz,
                                      SamplingPoints::Ngx,      SamplingPoints::Ngy,      SamplingPoints::Ngz,
                                      SamplingPoints::DiffuseR, SamplingPoints::DiffuseG, SamplingPoints::DiffuseB,
                                      SamplingPoints::F0R,      SamplingPoints::F0G,      SamplingPoints::F0B,
                                      SamplingPoints::F90R,     SamplingPoints::F90G,     SamplingPoints::F90B,
                                      SamplingPoints::Alpha};
  for (size_t k = 0; k < sizeof(to) / sizeof(to[0]); ++k) store(to[k], load(copied[k]));
  const V3 n{load(SurfacePoints::Nsx), load(SurfacePoints::Nsy), load(SurfacePoints::Nsz)};
  V3 x, y;
  FrameFromZ(d, n.x, n.y, n.z, x.x, x.y, x.z, y.x, y.y, y.z);
  const V frame[9] = {x.x, x.y, x.z, y.x, y.y, y.z, n.x, n.y, n.z};
  for (int k = 0; k < 9; ++k) store(SamplingPoints::Field(SamplingPoints::Sxx + k), frame[k]);
  const V3 wo{load(SurfacePoints::Wox), load(SurfacePoints::Woy), load(SurfacePoints::Woz)};
  store(SamplingPoints::Wox, Dot(wo, x));
  store(SamplingPoints::Woy, Dot(wo, y));
  store(SamplingPoints::Woz, Dot(wo, n));
  const V f0 = hn::Max(load(SurfacePoints::F0R), hn::Max(load(SurfacePoints::F0G), load(SurfacePoints::F0B)));
  const V f90 = hn::Max(load(SurfacePoints::F90R), hn::Max(load(SurfacePoints::F90G), load(SurfacePoints::F90B)));
  store(SamplingPoints::HasSpecular, hn::IfThenElseZero(hn::Or(hn::Gt(f90, zero), hn::Gt(f0, zero)), one));
  // P_diff = E_D / (E_D + E_S) in luminance (Rec. 709), as ShadowRayMis.
  auto luminance = [&](AnalyticPoints::Field r, AnalyticPoints::Field g, AnalyticPoints::Field b) {
    return hn::Add(hn::Add(hn::Mul(hn::Set(d, 0.2126f), hn::LoadU(d, analytic[r] + i)),
                           hn::Mul(hn::Set(d, 0.7152f), hn::LoadU(d, analytic[g] + i))),
                   hn::Mul(hn::Set(d, 0.0722f), hn::LoadU(d, analytic[b] + i)));
  };
  const V diffuse = luminance(AnalyticPoints::DiffuseR, AnalyticPoints::DiffuseG, AnalyticPoints::DiffuseB);
  const V specular = luminance(AnalyticPoints::SpecularR, AnalyticPoints::SpecularG, AnalyticPoints::SpecularB);
  const V total = hn::Add(diffuse, specular);
  store(SamplingPoints::DiffuseProbability,
        hn::IfThenElse(hn::Gt(total, zero), Clamp(hn::Div(diffuse, total), zero, one), one));
}

}  // namespace

void SetSamplingPoints(const SurfacePoints& in, const AnalyticPoints& analytic, SamplingPoints& out) {
  const size_t lanes = hn::Lanes(D());
  for (size_t i = 0; i < PaddedSimdCount(in.count); i += lanes) SetPointsBatch(D(), in, analytic, i, out);
}

void SetupSampling(const SamplingPoints& points, const SamplingLight& light, const float* diffuseIntegral,
                   const float* specularIntegral, SamplingSetup& out) {
  const size_t lanes = hn::Lanes(D());
  for (size_t i = 0; i < PaddedSimdCount(points.count); i += lanes)
    Setup(points, light, diffuseIntegral, specularIntegral, i, out);
}

// ShadowRay's origin and end for every point, operation by operation (OffsetRayOrigin: Waechter &
// Binder 2019, a float offset near the origin, an offset in ulps of the position elsewhere).
void ShadowRayEndsOf(const SurfacePoints& points, const SamplingResults& samples, ShadowRayEnds& out) {
  const D d;
  const hn::RebindToSigned<D> di;
  const size_t lanes = hn::Lanes(d), padded = PaddedSimdCount(points.count);
  const V zero = hn::Zero(d), near = hn::Set(d, 1.0f / 32.0f), floatScale = hn::Set(d, 1.0f / 65536.0f),
          intScale = hn::Set(d, 256.0f), shortened = hn::Set(d, 1 - ShadowRayShortening);
  auto offset = [&](V p, V n) {
    const auto ulps = hn::ConvertTo(di, hn::Mul(intScale, n));  // truncated, as int32_t(float)
    const auto bits =
        hn::Add(hn::BitCast(di, p), hn::IfThenElse(hn::RebindMask(di, hn::Lt(p, zero)), hn::Neg(ulps), ulps));
    return hn::IfThenElse(hn::Lt(hn::Abs(p), near), hn::Add(p, hn::Mul(floatScale, n)), hn::BitCast(d, bits));
  };
  for (size_t i = 0; i < padded; i += lanes) {
    const V3 ng{hn::LoadU(d, points[SurfacePoints::Ngx] + i), hn::LoadU(d, points[SurfacePoints::Ngy] + i),
                hn::LoadU(d, points[SurfacePoints::Ngz] + i)};
    const V3 w{hn::LoadU(d, samples.wx.data() + i), hn::LoadU(d, samples.wy.data() + i),
               hn::LoadU(d, samples.wz.data() + i)};
    const M flip = hn::Lt(Dot(ng, w), zero);
    hn::StoreU(offset(hn::LoadU(d, points[SurfacePoints::Px] + i), hn::IfThenElse(flip, hn::Neg(ng.x), ng.x)), d,
               out.ox.data() + i);
    hn::StoreU(offset(hn::LoadU(d, points[SurfacePoints::Py] + i), hn::IfThenElse(flip, hn::Neg(ng.y), ng.y)), d,
               out.oy.data() + i);
    hn::StoreU(offset(hn::LoadU(d, points[SurfacePoints::Pz] + i), hn::IfThenElse(flip, hn::Neg(ng.z), ng.z)), d,
               out.oz.data() + i);
    hn::StoreU(hn::Mul(hn::LoadU(d, samples.distance.data() + i), shortened), d, out.tfar.data() + i);
  }
}

void SampleShadowRays(const SamplingPoints& points, const SamplingLight& light, const SamplingSetup& setup,
                      const SamplingNumbers& numbers, SamplingResults& out) {
  const size_t lanes = hn::Lanes(D());
  for (size_t i = 0; i < PaddedSimdCount(points.count); i += lanes) SampleBatch(points, light, setup, numbers, i, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace penumbra
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace penumbra {

SamplingLight::SamplingLight(const AreaLight& light) {
  if (light.Shape() == LightShape::Sphere) {
    sphere = true;
    for (int c = 0; c < 3; ++c) {
      centre[c] = light.Centroid()[c];
      radiance[c] = light.Radiance()[c];
    }
    radius = light.Radius();
    area = light.Area();
    planeTolerance = light.PlaneTolerance();
    return;
  }
  if (light.Shape() == LightShape::Tube) {
    tube = true;
    const Vec3f a = light.End(1) - light.End(0);
    length = Length(a);
    const Vec3f u = a * (1 / length);
    const Frame f = Frame::FromZ(u);
    for (int c = 0; c < 3; ++c) {
      end0[c] = light.End(0)[c];
      end1[c] = light.End(1)[c];
      axis[c] = a[c];
      unit[c] = u[c];
      frameX[c] = f.x[c];
      frameY[c] = f.y[c];
      radiance[c] = light.Radiance()[c];
    }
    radius = light.Radius();
    area = light.Area();
    sideShare = TwoPi * radius * length / area;
    planeTolerance = light.PlaneTolerance();
    return;
  }
  const auto& vs = light.Vertices();
  if (light.Shape() == LightShape::Disk) {
    disk = true;
    const Frame f = Frame::FromZ(light.Normal());
    for (int c = 0; c < 3; ++c) {
      centre[c] = light.Centroid()[c];
      frameX[c] = f.x[c];
      frameY[c] = f.y[c];
    }
    radius = light.Radius();
  }
  for (int k = 0; k < 4 && k < int(vs.size()); ++k)
    for (int c = 0; c < 3; ++c) v[k][c] = vs[size_t(k)][c];
  for (int c = 0; c < 3; ++c) n[c] = light.Normal()[c];
  // The spherical rectangle's frame, as SphericalRectangle: x, y the unit edges, z = x cross y.
  if (vs.size() == 4) {
    const Vec3f edgeU = vs[1] - vs[0], edgeV = vs[3] - vs[0];
    const double exl = std::sqrt(double(edgeU.x) * edgeU.x + double(edgeU.y) * edgeU.y + double(edgeU.z) * edgeU.z);
    const double eyl = std::sqrt(double(edgeV.x) * edgeV.x + double(edgeV.y) * edgeV.y + double(edgeV.z) * edgeV.z);
    const Vec3f x = edgeU / float(exl), y = edgeV / float(eyl), z = Cross(x, y);
    for (int c = 0; c < 3; ++c) {
      ex[c] = x[c];
      ey[c] = y[c];
      ez[c] = z[c];
    }
    lengthX = float(exl);
    lengthY = float(eyl);
    triangleArea[0] = Length(Cross(vs[1] - vs[0], vs[2] - vs[0])) / 2;
    triangleArea[1] = Length(Cross(vs[2] - vs[0], vs[3] - vs[0])) / 2;
  }
  area = light.Area();
  planeTolerance = light.PlaneTolerance();
  twoSided = light.TwoSided();
  for (int c = 0; c < 3; ++c) radiance[c] = light.Radiance()[c];
  texture = light.Texture();
}

void SamplingPoints::Resize(size_t n) {
  count = n;
  for (auto& f : field) f.resize(PaddedSimdCount(n));
}

void SamplingPoints::Set(size_t i, const SurfacePoint& s, Vec3f woLocal, Vec3f diffuseAlbedo, Vec3f specularAlbedo) {
  const BsdfParams& b = s.bsdf;
  // P_diff = E_D / (E_D + E_S) in luminance, as ShadowRayMis.
  const float diffuse = Luminance(diffuseAlbedo), specular = Luminance(specularAlbedo);
  const float total = diffuse + specular;
  const float pDiff = total > 0 ? Clamp(diffuse / total, 0, 1) : 1;
  // clang-format off
  const float values[FieldCount] = {
      s.position.x, s.position.y, s.position.z,
      s.shading.x.x, s.shading.x.y, s.shading.x.z,
      s.shading.y.x, s.shading.y.y, s.shading.y.z,
      s.shading.z.x, s.shading.z.y, s.shading.z.z,
      s.ng.x, s.ng.y, s.ng.z,
      woLocal.x, woLocal.y, woLocal.z,
      b.diffuse.x, b.diffuse.y, b.diffuse.z,
      b.f0.x, b.f0.y, b.f0.z, b.f90.x, b.f90.y, b.f90.z,
      b.alpha, b.HasSpecular() ? 1.0f : 0.0f,
      pDiff};
  // clang-format on
  for (int f = 0; f < FieldCount; ++f) field[f][i] = values[f];
}

void SamplingPoints::Pad() { PadFields(field, count); }

void SamplingSetup::Resize(size_t padded) {
  for (auto& f : field) f.resize(padded);
}

void SamplingNumbers::Resize(size_t padded) {
  strategy.resize(padded);
  u0.resize(padded);
  u1.resize(padded);
}

void ShadowRayEnds::Resize(size_t padded) {
  for (auto* v : {&ox, &oy, &oz, &tfar}) v->resize(padded);
}

void SamplingResults::Resize(size_t padded) {
  for (auto* v : {&hit, &wx, &wy, &wz, &pdf, &distance, &valueR, &valueG, &valueB, &doublePoint[0], &doublePoint[1],
                  &doublePoint[2]})
    v->resize(padded);
}

namespace {

Vec3f Vec3Of(const float* v) { return {v[0], v[1], v[2]}; }

// A textured rectangle's light lanes, before the kernel: u0 < 1/2 picks the rectangle's own
// strategy (u0 doubled for it), the rest the texture's, whose point is drawn here (the shading
// point itself where the texture is black all over: no sample).
void DrawTextureLanes(const SamplingPoints& points, const SamplingLight& light, const SamplingSetup& setup,
                      const SamplingNumbers& numbers, SamplingResults& out) {
  const size_t padded = numbers.u0.size();
  out.textureNumbers = numbers;
  out.fromTexture.assign(padded, 0.0f);
  for (auto& c : out.texturePoint) c.resize(padded);
  const Vec3f v0 = Vec3Of(light.v[0]), edgeU = Vec3Of(light.v[1]) - v0, edgeV = Vec3Of(light.v[3]) - v0;
  for (size_t i = 0; i < points.count; ++i) {
    if (numbers.strategy[i] < setup[SamplingSetup::LobeProbability][i]) continue;  // a lobe sample
    const float ux = numbers.u0[i];
    const bool byTexture = ux >= 0.5f;
    out.textureNumbers.u0[i] = std::min(byTexture ? 2 * ux - 1 : 2 * ux, OneMinusEpsilon);
    if (!byTexture) continue;
    float density;
    const Vec2f uv = light.texture->Sample({out.textureNumbers.u0[i], numbers.u1[i]}, density);
    const Vec3f p{points[SamplingPoints::Px][i], points[SamplingPoints::Py][i], points[SamplingPoints::Pz][i]};
    const Vec3f point = density > 0 ? v0 + edgeU * uv.x + edgeV * uv.y : p;
    out.fromTexture[i] = 1;
    for (int c = 0; c < 3; ++c) out.texturePoint[c][i] = point[c];
  }
}

// After the kernel: each lane that reaches the light gets the texture's radiance where it does,
// and the mixture's density, q = q_kernel + (1 - P_brdf) (p_tex d^2 / (A cos) - q_own) / 2
// (AreaLight::TexturedPDF; the kernel weighed the light by its own strategy's q_own alone).
void WeighTextureLanes(const SamplingPoints& points, const SamplingLight& light, const SamplingSetup& setup,
                       SamplingResults& out) {
  const Vec3f v0 = Vec3Of(light.v[0]), edgeU = Vec3Of(light.v[1]) - v0, edgeV = Vec3Of(light.v[3]) - v0;
  const Vec3f n = Vec3Of(light.n);
  for (size_t i = 0; i < points.count; ++i) {
    if (!(out.hit[i] > 0)) continue;
    const Vec3f p{points[SamplingPoints::Px][i], points[SamplingPoints::Py][i], points[SamplingPoints::Pz][i]};
    const Vec3f wi{out.wx[i], out.wy[i], out.wz[i]};
    const float distance = out.distance[i];
    const Vec3f d = p + wi * distance - v0;
    const Vec2f uv{Dot(d, edgeU) / LengthSquared(edgeU), Dot(d, edgeV) / LengthSquared(edgeV)};
    const float perArea = distance * distance / (light.area * std::abs(Dot(n, wi)));
    const float own = setup[SamplingSetup::AreaSampling][i] > 0 ? perArea : 1 / setup[SamplingSetup::SolidAngle][i];
    const float q = out.pdf[i] + setup[SamplingSetup::LightWeight][i] * 0.5f * (light.texture->Pdf(uv) * perArea - own);
    const Vec3f radiance = light.texture->Radiance(uv);
    float* value[3] = {&out.valueR[i], &out.valueG[i], &out.valueB[i]};
    if (!(MaxComponent(radiance) > 0) || !(q > 0) || !std::isfinite(q)) {
      out.hit[i] = 0;
      for (float* v : value) *v = 0;
      continue;
    }
    const float scale = out.pdf[i] / q;
    for (int c = 0; c < 3; ++c) *value[c] *= radiance[c] * scale;
    out.pdf[i] = q;
  }
}

}  // namespace

namespace {

// Never run an instruction set the CPU lacks (that would be SIGILL, not a slow path).
SimdIsa Runnable(SimdIsa isa) { return IsSimdIsaSupported(isa) ? isa : SupportedSimdIsas().back(); }

// The NeedsDouble lanes' rectangles in double, as LightFromPoint: their solid angle, the choice
// of area sampling, and the mixture's weights where the light turns out invisible.
void SetupGrazingLanes(const SamplingPoints& points, const SamplingLight& light, SamplingSetup& out) {
  const Vec3f v0{light.v[0][0], light.v[0][1], light.v[0][2]}, v1{light.v[1][0], light.v[1][1], light.v[1][2]},
      v3{light.v[3][0], light.v[3][1], light.v[3][2]};
  out.exact.resize(out.field[0].size());
  for (size_t i = 0; i < points.count; ++i) {
    out.exact[i].reset();
    if (!(out.field[SamplingSetup::NeedsDouble][i] > 0)) continue;
    const Vec3f p{points[SamplingPoints::Px][i], points[SamplingPoints::Py][i], points[SamplingPoints::Pz][i]};
    const SphericalRectangle& rectangle = out.exact[i].emplace(p, v0, v1 - v0, v3 - v0);
    const float solidAngle = rectangle.SolidAngle();
    out.field[SamplingSetup::SolidAngle][i] = solidAngle;
    out.field[SamplingSetup::AreaSampling][i] = solidAngle < SmallSolidAngle ? 1.0f : 0.0f;
    if (!(solidAngle > 0)) {
      out.field[SamplingSetup::LobeProbability][i] = 1;
      out.field[SamplingSetup::LightWeight][i] = 0;
    }
  }
}

void SetupSamplingKernel(SimdIsa isa, const SamplingPoints& points, const SamplingLight& light,
                         const float* diffuseIntegral, const float* specularIntegral, SamplingSetup& out) {
  switch (Runnable(isa)) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::SetupSampling(points, light, diffuseIntegral, specularIntegral, out);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::SetupSampling(points, light, diffuseIntegral, specularIntegral, out);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::SetupSampling(points, light, diffuseIntegral, specularIntegral, out);
#endif
    default: break;
  }
  HWY_STATIC_DISPATCH(SetupSampling)(points, light, diffuseIntegral, specularIntegral, out);
}

// The light samples of the lanes the float spherical rectangle cannot take (NeedsDouble), by the
// scalar SphericalRectangle (double), as LightFromPoint.
void SampleGrazingLanes(const SamplingPoints& points, const SamplingSetup& setup, const SamplingNumbers& numbers,
                        SamplingResults& out) {
  for (size_t i = 0; i < points.count; ++i) {
    if (!(setup[SamplingSetup::NeedsDouble][i] > 0) || setup[SamplingSetup::AreaSampling][i] > 0 ||
        numbers.strategy[i] < setup[SamplingSetup::LobeProbability][i])
      continue;
    const Vec3f point = setup.exact[i]->Sample({numbers.u0[i], numbers.u1[i]});
    for (int c = 0; c < 3; ++c) out.doublePoint[c][i] = point[c];
  }
}
}  // namespace

void SetSamplingPointsSimd(SimdIsa isa, const SurfacePoints& in, const AnalyticPoints& analytic, SamplingPoints& out) {
  out.Resize(in.count);
  if (in.count == 0) return;
  switch (Runnable(isa)) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::SetSamplingPoints(in, analytic, out);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::SetSamplingPoints(in, analytic, out);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::SetSamplingPoints(in, analytic, out);
#endif
    default: break;
  }
  HWY_STATIC_DISPATCH(SetSamplingPoints)(in, analytic, out);
}

void SetupSamplingSimd(SimdIsa isa, const SamplingPoints& points, const SamplingLight& light,
                       const float* diffuseIntegral, const float* specularIntegral, SamplingSetup& out) {
  out.Resize(PaddedSimdCount(points.count));
  if (points.count == 0) return;
  SetupSamplingKernel(isa, points, light, diffuseIntegral, specularIntegral, out);
  SetupGrazingLanes(points, light, out);
}

void SampleShadowRaysSimd(SimdIsa isa, const SamplingPoints& points, const SamplingLight& light,
                          const SamplingSetup& setup, const SamplingNumbers& numbers, SamplingResults& out) {
  out.Resize(PaddedSimdCount(points.count));
  if (points.count == 0) return;
  if (light.texture) DrawTextureLanes(points, light, setup, numbers, out);
  const SamplingNumbers& used = light.texture ? out.textureNumbers : numbers;
  SampleGrazingLanes(points, setup, used, out);
  switch (Runnable(isa)) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: N_AVX3::SampleShadowRays(points, light, setup, used, out); break;
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: N_AVX2::SampleShadowRays(points, light, setup, used, out); break;
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: N_SSE4::SampleShadowRays(points, light, setup, used, out); break;
#endif
    default: HWY_STATIC_DISPATCH(SampleShadowRays)(points, light, setup, used, out);
  }
  if (light.texture) WeighTextureLanes(points, light, setup, out);
}

void ShadowRayEndsSimd(SimdIsa isa, const SurfacePoints& points, const SamplingResults& samples, ShadowRayEnds& out) {
  out.Resize(PaddedSimdCount(points.count));
  if (points.count == 0) return;
  switch (Runnable(isa)) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::ShadowRayEndsOf(points, samples, out);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::ShadowRayEndsOf(points, samples, out);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::ShadowRayEndsOf(points, samples, out);
#endif
    default: break;
  }
  HWY_STATIC_DISPATCH(ShadowRayEndsOf)(points, samples, out);
}

}  // namespace penumbra
#endif  // HWY_ONCE
