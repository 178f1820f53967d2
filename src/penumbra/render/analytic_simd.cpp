// SIMD kernels of AnalyticShader::Shade (see analytic_simd.h). Highway compiles this file once
// per target (foreach_target.h re-includes it); everything between HWY_BEFORE_NAMESPACE and
// HWY_AFTER_NAMESPACE is per target and uses Highway ops only, so no inline function of a shared
// header is compiled with two different instruction sets.

#include "penumbra/render/analytic_simd.h"

#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "penumbra/render/analytic_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "penumbra/render/frame_simd-inl.h"

#include "penumbra/ltc/ltc_table.h"
#include "penumbra/math/constants.h"

HWY_BEFORE_NAMESPACE();
namespace penumbra {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

// A polygon per lane: vertex slots, each with a 1/0 flag for "emitted by this lane" (see the
// header: slots a lane did not emit repeat its previous emitted vertex).
struct Slots {
  V* x;
  V* y;
  V* z;
  V* real;
  size_t n;
};

V Dot3(V ax, V ay, V az, V bx, V by, V bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

// Slots not emitted by a lane take the lane's previous emitted vertex, cyclically.
void FillUnemitted(D d, Slots s) {
  const V zero = hn::Zero(d);
  V lx = s.x[s.n - 1], ly = s.y[s.n - 1], lz = s.z[s.n - 1];
  for (size_t i = 0; i < s.n; ++i) {
    const auto emitted = hn::Gt(s.real[i], zero);
    lx = hn::IfThenElse(emitted, s.x[i], lx);
    ly = hn::IfThenElse(emitted, s.y[i], ly);
    lz = hn::IfThenElse(emitted, s.z[i], lz);
  }
  for (size_t i = 0; i < s.n; ++i) {
    const auto emitted = hn::Gt(s.real[i], zero);
    lx = hn::IfThenElse(emitted, s.x[i], lx);
    ly = hn::IfThenElse(emitted, s.y[i], ly);
    lz = hn::IfThenElse(emitted, s.z[i], lz);
    s.x[i] = lx;
    s.y[i] = ly;
    s.z[i] = lz;
  }
}

// Sutherland-Hodgman against Dot(normal, v) >= 0, as ClipToHalfSpace: returns 'in' when no lane
// has a vertex outside, else 'out' (2 in.n slots) with the clipped polygons.
Slots ClipSlots(D d, Slots in, V nx, V ny, V nz, Slots out) {
  const V zero = hn::Zero(d);
  V dist[8 * MaxPolygonVertices];
  auto allInside = hn::Ge(zero, zero);
  for (size_t i = 0; i < in.n; ++i) {
    dist[i] = Dot3(nx, ny, nz, in.x[i], in.y[i], in.z[i]);
    allInside = hn::And(allInside, hn::Ge(dist[i], zero));
  }
  if (hn::AllTrue(d, allInside)) return in;
  const V one = hn::Set(d, 1.0f);
  for (size_t i = 0; i < in.n; ++i) {
    const size_t j = i + 1 == in.n ? 0 : i + 1;
    const V da = dist[i], db = dist[j];
    const auto insideA = hn::Ge(da, zero), insideB = hn::Ge(db, zero);
    out.x[2 * i] = in.x[i];
    out.y[2 * i] = in.y[i];
    out.z[2 * i] = in.z[i];
    out.real[2 * i] = hn::IfThenElseZero(insideA, in.real[i]);
    // The edge crosses the plane: a + (b - a) (da / (da - db)).
    const auto crosses = hn::Xor(insideA, insideB);
    const V t = hn::Div(da, hn::Sub(da, db));
    out.x[2 * i + 1] = hn::Add(in.x[i], hn::Mul(hn::Sub(in.x[j], in.x[i]), t));
    out.y[2 * i + 1] = hn::Add(in.y[i], hn::Mul(hn::Sub(in.y[j], in.y[i]), t));
    out.z[2 * i + 1] = hn::Add(in.z[i], hn::Mul(hn::Sub(in.z[j], in.z[i]), t));
    out.real[2 * i + 1] = hn::IfThenElseZero(crosses, one);
  }
  out.n = 2 * in.n;
  FillUnemitted(d, out);
  return out;
}

V EmittedCount(D d, Slots s) {
  V count = hn::Zero(d);
  for (size_t i = 0; i < s.n; ++i) count = hn::Add(count, s.real[i]);
  return count;
}

// The edge term with the rational fit of theta / (2 pi sin theta) (Hill & Heitz 2017), as
// EdgeIntegralFast, for unit a and b.
V EdgeIntegralFast(D d, V ax, V ay, V az, V bx, V by, V bz) {
  const V x = Dot3(ax, ay, az, bx, by, bz);
  const V y = hn::Abs(x);
  const V num =
      hn::Add(hn::Set(d, 0.8543985f), hn::Mul(hn::Add(hn::Set(d, 0.4965155f), hn::Mul(hn::Set(d, 0.0145206f), y)), y));
  const V den = hn::Add(hn::Set(d, 3.4175940f), hn::Mul(hn::Add(hn::Set(d, 4.1616724f), y), y));
  const V v = hn::Div(num, den);
  const V far =
      hn::Sub(hn::Div(hn::Set(d, 0.5f), hn::Sqrt(hn::Max(hn::Sub(hn::Set(d, 1.0f), hn::Mul(x, x)), hn::Set(d, 1e-7f)))),
              v);
  const V thetaOverSin = hn::IfThenElse(hn::Gt(x, hn::Zero(d)), v, far);
  const V crossZ = hn::Sub(hn::Mul(ax, by), hn::Mul(ay, bx));
  return hn::Mul(crossZ, hn::Mul(thetaOverSin, hn::Set(d, TwoPi)));
}

// SignedClampedCosineIntegral of polygons already above the horizon (LTC 2016, Eq. 11 with the
// edge sum of polygon_integral.h); 0 where a lane has fewer than 3 vertices.
V SignedIntegral(D d, Slots s) {
  V ux[8 * MaxPolygonVertices], uy[8 * MaxPolygonVertices], uz[8 * MaxPolygonVertices];
  const V one = hn::Set(d, 1.0f);
  for (size_t i = 0; i < s.n; ++i) {
    const V inverseLength = hn::Div(one, hn::Sqrt(Dot3(s.x[i], s.y[i], s.z[i], s.x[i], s.y[i], s.z[i])));
    ux[i] = hn::Mul(s.x[i], inverseLength);
    uy[i] = hn::Mul(s.y[i], inverseLength);
    uz[i] = hn::Mul(s.z[i], inverseLength);
  }
  V sum = hn::Zero(d);
  for (size_t i = 0; i < s.n; ++i) {
    const size_t j = i + 1 == s.n ? 0 : i + 1;
    sum = hn::Add(sum, EdgeIntegralFast(d, ux[i], uy[i], uz[i], ux[j], uy[j], uz[j]));
  }
  const V integral = hn::Mul(hn::Neg(sum), hn::Set(d, Inv2Pi));
  return hn::IfThenElseZero(hn::Ge(EmittedCount(d, s), hn::Set(d, 3.0f)), integral);
}

V OneOrTwoSided(V signedIntegral, bool twoSided) {
  return twoSided ? hn::Abs(signedIntegral) : hn::Max(signedIntegral, hn::Zero(D()));
}

// A sphere's polygon relative to each lane's point (AreaLight::PolygonSeenFrom, in its order of
// float operations): the regular polygon around the axis a towards the centre ('distance' its
// length), at tan(beta) = k tan(alpha).
void SpherePolygon(D d, V ax, V ay, V az, V distance, float radius, V* x, V* y, V* z) {
  const V one = hn::Set(d, 1.0f);
  const V inverseDistance = hn::Div(one, distance);
  const V wx = hn::Mul(ax, inverseDistance), wy = hn::Mul(ay, inverseDistance), wz = hn::Mul(az, inverseDistance);
  const V sinAlpha = hn::Min(hn::Div(hn::Set(d, radius), distance), one);
  const V cosAlpha = hn::Sqrt(hn::Max(hn::Mul(hn::Sub(one, sinAlpha), hn::Add(one, sinAlpha)), hn::Zero(d)));
  const V k = hn::Add(hn::Set(d, EqualAreaScale), hn::Mul(hn::Set(d, 6.7e-5f), hn::Mul(sinAlpha, sinAlpha)));
  const V inverse =
      hn::Div(one, hn::Sqrt(hn::Add(hn::Mul(cosAlpha, cosAlpha), hn::Mul(hn::Mul(hn::Mul(k, k), sinAlpha), sinAlpha))));
  const V along = hn::Mul(cosAlpha, inverse), across = hn::Mul(hn::Mul(k, sinAlpha), inverse);
  V fxx, fxy, fxz, fyx, fyy, fyz;
  FrameFromZ(d, wx, wy, wz, fxx, fxy, fxz, fyx, fyy, fyz);
  const RegularPolygonAngles& angles = DiskPolygonAngles();
  for (int i = 0; i < DiskPolygonVertices; ++i) {
    const V c = hn::Set(d, angles.cos[i]), s = hn::Set(d, angles.sin[i]);
    x[i] = hn::Mul(hn::Add(hn::Mul(wx, along), hn::Mul(hn::Add(hn::Mul(fxx, c), hn::Mul(fyx, s)), across)), distance);
    y[i] = hn::Mul(hn::Add(hn::Mul(wy, along), hn::Mul(hn::Add(hn::Mul(fxy, c), hn::Mul(fyy, s)), across)), distance);
    z[i] = hn::Mul(hn::Add(hn::Mul(wz, along), hn::Mul(hn::Add(hn::Mul(fxz, c), hn::Mul(fyz, s)), across)), distance);
  }
}

// TubeAcos (area_light.h), operation for operation.
V TubeAcos(D d, V x) {
  const V a = hn::Min(hn::Abs(x), hn::Set(d, 1.0f));
  V p = hn::Set(d, -0.0012624911f);
  for (const float c :
       {0.0066700901f, -0.0170881256f, 0.0308918810f, -0.0501743046f, 0.0889789874f, -0.2145988016f, 1.5707963050f})
    p = hn::Add(hn::Mul(p, a), hn::Set(d, c));
  const V r = hn::Mul(hn::Sqrt(hn::Sub(hn::Set(d, 1.0f), a)), p);
  return hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, Pi), r), r);
}

// TubeSin and TubeCos (area_light.h), operation for operation.
V TubeSinHalf(D d, V x) {
  const V x2 = hn::Mul(x, x);
  V p = hn::Set(d, -2.5052108e-8f);
  for (const float c : {2.7557319e-6f, -1.9841270e-4f, 8.3333333e-3f, -1.6666667e-1f})
    p = hn::Add(hn::Mul(p, x2), hn::Set(d, c));
  return hn::Add(x, hn::Mul(hn::Mul(x, x2), p));
}
V TubeCosHalf(D d, V x) {
  const V x2 = hn::Mul(x, x);
  V p = hn::Set(d, 2.0876757e-9f);
  for (const float c : {-2.7557319e-7f, 2.4801587e-5f, -1.3888889e-3f, 4.1666667e-2f, -0.5f})
    p = hn::Add(hn::Mul(p, x2), hn::Set(d, c));
  return hn::Add(hn::Set(d, 1.0f), hn::Mul(x2, p));
}
V TubeSin(D d, V x) {
  const V halfPi = hn::Set(d, PiOver2), pi = hn::Set(d, Pi);
  const V reduced = hn::IfThenElse(hn::Gt(x, halfPi), hn::Sub(pi, x),
                                   hn::IfThenElse(hn::Lt(x, hn::Neg(halfPi)), hn::Sub(hn::Neg(pi), x), x));
  return TubeSinHalf(d, reduced);
}
V TubeCos(D d, V x) {
  const V a = hn::Abs(x);
  const auto far = hn::Gt(a, hn::Set(d, PiOver2));
  const V c = TubeCosHalf(d, hn::IfThenElse(far, hn::Sub(hn::Set(d, Pi), a), a));
  return hn::IfThenElse(far, hn::Neg(c), c);
}

V Cross3(V ax, V ay, V az, V bx, V by, V bz, int c) {
  if (c == 0) return hn::Sub(hn::Mul(ay, bz), hn::Mul(az, by));
  if (c == 1) return hn::Sub(hn::Mul(az, bx), hn::Mul(ax, bz));
  return hn::Sub(hn::Mul(ax, by), hn::Mul(ay, bx));
}

// A tube's silhouette relative to each lane's point (TubeSilhouette, in its order of float
// operations).
void TubePolygon(D d, V px, V py, V pz, const LightGeometry& light, V* x, V* y, V* z) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V radius = hn::Set(d, light.radius), r2 = hn::Set(d, light.radius * light.radius);
  V q[2][3];
  for (int i = 0; i < 2; ++i) {
    q[i][0] = hn::Sub(hn::Set(d, light.end[i][0]), px);
    q[i][1] = hn::Sub(hn::Set(d, light.end[i][1]), py);
    q[i][2] = hn::Sub(hn::Set(d, light.end[i][2]), pz);
  }
  V axis[3];
  for (int c = 0; c < 3; ++c) axis[c] = hn::Sub(q[1][c], q[0][c]);
  const V length2 = Dot3(axis[0], axis[1], axis[2], axis[0], axis[1], axis[2]);
  const V t = hn::Div(hn::Neg(Dot3(q[0][0], q[0][1], q[0][2], axis[0], axis[1], axis[2])), length2);
  V v[3];
  for (int c = 0; c < 3; ++c) v[c] = hn::Neg(hn::Add(q[0][c], hn::Mul(axis[c], t)));
  const V rho2 = Dot3(v[0], v[1], v[2], v[0], v[1], v[2]);
  const auto endOn = hn::Le(rho2, r2);
  if (!hn::AllFalse(d, endOn)) {
    // The near end's sphere alone (where the point lies within the cylinder's radius).
    const auto nearFirst = hn::Lt(t, zero);
    const V ex = hn::IfThenElse(nearFirst, q[0][0], q[1][0]), ey = hn::IfThenElse(nearFirst, q[0][1], q[1][1]),
            ez = hn::IfThenElse(nearFirst, q[0][2], q[1][2]);
    SpherePolygon(d, ex, ey, ez, hn::Sqrt(Dot3(ex, ey, ez, ex, ey, ez)), light.radius, x, y, z);
    if (hn::AllTrue(d, endOn)) return;
  }
  const V rho = hn::Sqrt(rho2);
  const V inverseLength = hn::Div(one, hn::Sqrt(length2)), inverseRho = hn::Div(one, rho);
  V unit[3], vUnit[3], side[3], tangent[3];
  for (int c = 0; c < 3; ++c) unit[c] = hn::Mul(axis[c], inverseLength), vUnit[c] = hn::Mul(v[c], inverseRho);
  for (int c = 0; c < 3; ++c) side[c] = Cross3(unit[0], unit[1], unit[2], vUnit[0], vUnit[1], vUnit[2], c);
  const V cosPhi = hn::Div(radius, rho);
  const V sinPhi = hn::Sqrt(hn::Max(hn::Mul(hn::Sub(one, cosPhi), hn::Add(one, cosPhi)), zero));
  for (int c = 0; c < 3; ++c)
    tangent[c] = hn::Mul(hn::Add(hn::Mul(vUnit[c], cosPhi), hn::Mul(side[c], sinPhi)), radius);
  V m[2][3], u[2][3], w[2][3], circle[2], beta[2];
  for (int i = 0; i < 2; ++i) {
    const V distance = hn::Sqrt(Dot3(q[i][0], q[i][1], q[i][2], q[i][0], q[i][1], q[i][2]));
    const V inverse = hn::Div(one, distance);
    V qUnit[3];
    for (int c = 0; c < 3; ++c) qUnit[c] = hn::Mul(q[i][c], inverse);
    const V sinAlpha = hn::Min(hn::Div(radius, distance), one);
    const V cosAlpha = hn::Sqrt(hn::Max(hn::Mul(hn::Sub(one, sinAlpha), hn::Add(one, sinAlpha)), zero));
    const V toCentre = hn::Sub(distance, hn::Mul(radius, sinAlpha));
    for (int c = 0; c < 3; ++c) m[i][c] = hn::Mul(qUnit[c], toCentre);
    circle[i] = hn::Mul(radius, cosAlpha);
    V away[3];
    for (int c = 0; c < 3; ++c) away[c] = i == 0 ? hn::Neg(unit[c]) : unit[c];
    const V awayAlong = Dot3(away[0], away[1], away[2], qUnit[0], qUnit[1], qUnit[2]);
    for (int c = 0; c < 3; ++c) u[i][c] = hn::Sub(away[c], hn::Mul(qUnit[c], awayAlong));
    const V inverseU = hn::Div(one, hn::Sqrt(Dot3(u[i][0], u[i][1], u[i][2], u[i][0], u[i][1], u[i][2])));
    for (int c = 0; c < 3; ++c) u[i][c] = hn::Mul(u[i][c], inverseU);
    for (int c = 0; c < 3; ++c) w[i][c] = Cross3(qUnit[0], qUnit[1], qUnit[2], u[i][0], u[i][1], u[i][2], c);
    V offset[3];
    for (int c = 0; c < 3; ++c) offset[c] = hn::Sub(hn::Add(q[i][c], tangent[c]), m[i][c]);
    const V cosBeta = hn::Div(Dot3(offset[0], offset[1], offset[2], u[i][0], u[i][1], u[i][2]), circle[i]);
    beta[i] = TubeAcos(d, cosBeta);
  }
  constexpr float ArcPoints = DiskPolygonVertices - 2;
  const V first = hn::Add(hn::Set(d, 2.0f),
                          hn::Floor(hn::Add(hn::Div(hn::Mul(hn::Set(d, 10.0f), beta[0]), hn::Add(beta[0], beta[1])),
                                            hn::Set(d, 0.5f))));
  const V count[2] = {first, hn::Sub(hn::Set(d, ArcPoints), first)};
  // Point j of arc i (lanes: j, and i where 'second'), as TubeSilhouette's arcPoint.
  auto arcPoint = [&](hn::Mask<D> second, V j, V* out) {
    const V n = hn::IfThenElse(second, count[1], count[0]);
    const V b = hn::IfThenElse(second, beta[1], beta[0]);
    const V delta = hn::Div(hn::Mul(hn::Set(d, 2.0f), b), hn::Sub(n, one));
    const V psi = hn::Add(hn::Neg(b), hn::Mul(delta, j));
    // ArcPush(delta, n).
    const V sinDelta = TubeSin(d, delta);
    const V push = hn::Add(one, hn::Div(hn::Mul(hn::Sub(n, one), hn::Sub(delta, sinDelta)),
                                        hn::Mul(hn::Mul(hn::Set(d, 2.0f), hn::Sub(n, hn::Set(d, 2.0f))), sinDelta)));
    const auto pushes = hn::And(hn::Gt(n, hn::Set(d, 2.5f)), hn::Gt(delta, hn::Set(d, 1e-3f)));
    const auto endPoint = hn::Or(hn::Eq(j, zero), hn::Eq(j, hn::Sub(n, one)));
    const V c0 = hn::IfThenElse(second, circle[1], circle[0]);
    const V scale = hn::IfThenElse(hn::AndNot(endPoint, pushes), hn::Mul(c0, push), c0);
    const V cosPsi = TubeCos(d, psi), sinPsi = TubeSin(d, psi);
    for (int c = 0; c < 3; ++c) {
      const V mc = hn::IfThenElse(second, m[1][c], m[0][c]), uc = hn::IfThenElse(second, u[1][c], u[0][c]),
              wc = hn::IfThenElse(second, w[1][c], w[0][c]);
      out[c] = hn::Add(mc, hn::Mul(hn::Add(hn::Mul(uc, cosPsi), hn::Mul(wc, sinPsi)), scale));
    }
  };
  const auto none = hn::Lt(one, zero), all = hn::Lt(zero, one);
  V end0[3], start1[3], end1[3], start0[3];
  arcPoint(none, hn::Sub(count[0], one), end0);
  arcPoint(all, zero, start1);
  arcPoint(all, hn::Sub(count[1], one), end1);
  arcPoint(none, zero, start0);
  // The points of the tangent lines nearest to the viewer (TubeSilhouette's 'nearest').
  V split[2][3];
  for (int s = 0; s < 2; ++s) {
    const V* a = s == 0 ? end0 : end1;
    const V* b = s == 0 ? start1 : start0;
    V ab[3];
    for (int c = 0; c < 3; ++c) ab[c] = hn::Sub(b[c], a[c]);
    const V t =
        hn::Div(hn::Neg(Dot3(a[0], a[1], a[2], ab[0], ab[1], ab[2])), Dot3(ab[0], ab[1], ab[2], ab[0], ab[1], ab[2]));
    const V clamped = hn::Min(hn::Max(t, zero), one);
    for (int c = 0; c < 3; ++c) split[s][c] = hn::Add(a[c], hn::Mul(ab[c], clamped));
  }
  for (int k = 0; k < DiskPolygonVertices; ++k) {
    // Loop slot k: arc 0 (k < n_0), the line's middle (k = n_0), arc 1, the middle back (k = 15).
    const V kf = hn::Set(d, float(k));
    const auto onFirst = hn::Lt(kf, first), firstMiddle = hn::Eq(kf, first);
    V out[3];
    arcPoint(hn::Not(onFirst), hn::IfThenElse(onFirst, kf, hn::Sub(kf, hn::Add(first, one))), out);
    for (int c = 0; c < 3; ++c) {
      if (k == DiskPolygonVertices - 1) out[c] = split[1][c];
      else out[c] = hn::IfThenElse(firstMiddle, split[0][c], out[c]);
    }
    const int slot = DiskPolygonVertices - 1 - k;
    x[slot] = hn::IfThenElse(endOn, x[slot], out[0]);
    y[slot] = hn::IfThenElse(endOn, y[slot], out[1]);
    z[slot] = hn::IfThenElse(endOn, z[slot], out[2]);
  }
}

// One batch of lanes starting at point i; MaxIn bounds the light's vertex count.
template <size_t MaxIn>
void ShadeBatch(D d, const AnalyticPoints& pts, const LightGeometry& light, bool accumulate, size_t i,
                AnalyticTermsSoA& out) {
  // Stores a result, or adds it to what is there (a textured light's cells).
  auto put = [&](V v, std::vector<float>& plane) {
    hn::StoreU(accumulate ? hn::Add(hn::LoadU(d, plane.data() + i), v) : v, d, plane.data() + i);
  };
  auto load = [&](AnalyticPoints::Field f) { return hn::LoadU(d, pts[f] + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const V px = load(AnalyticPoints::Px), py = load(AnalyticPoints::Py), pz = load(AnalyticPoints::Pz);

  // AreaLight::Faces: in front of the light's plane by more than its tolerance (a sphere: outside it).
  const V tolerance = hn::Set(d, light.planeTolerance);
  auto faces = hn::Gt(zero, zero);
  V toCx = zero, toCy = zero, toCz = zero, toCentre = one;
  if (light.tube) {
    // Outside the capsule: farther than the radius from the nearest point of the segment.
    const V wx = hn::Sub(px, hn::Set(d, light.end[0][0])), wy = hn::Sub(py, hn::Set(d, light.end[0][1])),
            wz = hn::Sub(pz, hn::Set(d, light.end[0][2]));
    const V ax = hn::Set(d, light.axis[0]), ay = hn::Set(d, light.axis[1]), az = hn::Set(d, light.axis[2]);
    const V t = hn::Min(hn::Max(hn::Div(Dot3(wx, wy, wz, ax, ay, az), hn::Set(d, light.axisLength2)), zero), one);
    const V nx = hn::Sub(px, hn::Add(hn::Set(d, light.end[0][0]), hn::Mul(ax, t))),
            ny = hn::Sub(py, hn::Add(hn::Set(d, light.end[0][1]), hn::Mul(ay, t))),
            nz = hn::Sub(pz, hn::Add(hn::Set(d, light.end[0][2]), hn::Mul(az, t)));
    faces = hn::Gt(hn::Sqrt(Dot3(nx, ny, nz, nx, ny, nz)), hn::Add(hn::Set(d, light.radius), tolerance));
  } else if (light.sphere) {
    toCx = hn::Sub(hn::Set(d, light.cx), px);
    toCy = hn::Sub(hn::Set(d, light.cy), py);
    toCz = hn::Sub(hn::Set(d, light.cz), pz);
    toCentre = hn::Sqrt(Dot3(toCx, toCy, toCz, toCx, toCy, toCz));
    faces = hn::Gt(toCentre, hn::Add(hn::Set(d, light.radius), tolerance));
  } else {
    const V nx = hn::Set(d, light.nx), ny = hn::Set(d, light.ny), nz = hn::Set(d, light.nz);
    const V plane = Dot3(nx, ny, nz, hn::Sub(px, hn::Set(d, light.vx[0])), hn::Sub(py, hn::Set(d, light.vy[0])),
                         hn::Sub(pz, hn::Set(d, light.vz[0])));
    faces = light.twoSided ? hn::Gt(hn::Abs(plane), tolerance) : hn::Gt(plane, tolerance);
  }
  if (hn::AllFalse(d, faces)) {
    if (accumulate) return;
    hn::StoreU(zero, d, out.diffuseIntegral.data() + i);
    hn::StoreU(zero, d, out.specularIntegral.data() + i);
    for (int c = 0; c < 3; ++c) hn::StoreU(zero, d, out.unshadowed[c].data() + i);
    return;
  }

  // The light's vertices relative to the point, in the LTC frame (T1, T2, N).
  V x0[MaxIn], y0[MaxIn], z0[MaxIn], r0[MaxIn];
  {
    const V t1x = load(AnalyticPoints::T1x), t1y = load(AnalyticPoints::T1y), t1z = load(AnalyticPoints::T1z);
    const V t2x = load(AnalyticPoints::T2x), t2y = load(AnalyticPoints::T2y), t2z = load(AnalyticPoints::T2z);
    const V ax = load(AnalyticPoints::Nx), ay = load(AnalyticPoints::Ny), az = load(AnalyticPoints::Nz);
    V rx[MaxIn], ry[MaxIn], rz[MaxIn];
    bool round = false;
    if constexpr (MaxIn >= DiskPolygonVertices) {
      round = light.sphere || light.tube;
      if (light.sphere) SpherePolygon(d, toCx, toCy, toCz, toCentre, light.radius, rx, ry, rz);
      if (light.tube) TubePolygon(d, px, py, pz, light, rx, ry, rz);
    }
    if (!round)
      for (int k = 0; k < light.count; ++k) {
        rx[k] = hn::Sub(hn::Set(d, light.vx[k]), px);
        ry[k] = hn::Sub(hn::Set(d, light.vy[k]), py);
        rz[k] = hn::Sub(hn::Set(d, light.vz[k]), pz);
      }
    for (int k = 0; k < light.count; ++k) {
      const V dx = rx[k], dy = ry[k], dz = rz[k];
      x0[k] = Dot3(t1x, t1y, t1z, dx, dy, dz);
      y0[k] = Dot3(t2x, t2y, t2z, dx, dy, dz);
      z0[k] = Dot3(ax, ay, az, dx, dy, dz);
      r0[k] = one;
    }
  }
  const Slots relative{x0, y0, z0, r0, size_t(light.count)};

  // Clip to the geometric normal's half-space.
  V x1[2 * MaxIn], y1[2 * MaxIn], z1[2 * MaxIn], r1[2 * MaxIn];
  const Slots local = ClipSlots(d, relative, load(AnalyticPoints::GnX), load(AnalyticPoints::GnY),
                                load(AnalyticPoints::GnZ), Slots{x1, y1, z1, r1, 0});
  const auto lit = hn::And(faces, hn::Ge(EmittedCount(d, local), hn::Set(d, 3.0f)));

  // I_D: the clamped cosine of the polygon clipped to the horizon (ClampedCosineIntegral).
  V x2[4 * MaxIn], y2[4 * MaxIn], z2[4 * MaxIn], r2[4 * MaxIn];
  const Slots above = ClipSlots(d, local, zero, zero, one, Slots{x2, y2, z2, r2, 0});
  const V diffuse = hn::IfThenElseZero(lit, OneOrTwoSided(SignedIntegral(d, above), light.twoSided));

  // I_S: the same in the specular LTC's cosine frame, after clipping to the local horizon
  // (Ltc::PolygonIntegral).
  V specular = zero;
  const V hasSpecular = load(AnalyticPoints::HasSpecular);
  const auto shadeSpecular = hn::And(lit, hn::Gt(hasSpecular, zero));
  if (!hn::AllFalse(d, shadeSpecular)) {
    const V m11 = load(AnalyticPoints::Inv11), m13 = load(AnalyticPoints::Inv13), m22 = load(AnalyticPoints::Inv22),
            m31 = load(AnalyticPoints::Inv31), m33 = load(AnalyticPoints::Inv33);
    V x3[4 * MaxIn], y3[4 * MaxIn], z3[4 * MaxIn], r3[4 * MaxIn];
    for (size_t k = 0; k < local.n; ++k) {
      x3[k] = hn::Add(hn::Mul(m11, local.x[k]), hn::Mul(m13, local.z[k]));
      y3[k] = hn::Mul(m22, local.y[k]);
      z3[k] = hn::Add(hn::Mul(m31, local.x[k]), hn::Mul(m33, local.z[k]));
      r3[k] = local.real[k];
    }
    // A reflection (det M^-1 < 0) reverses the winding: reverse those lanes' order back.
    const V det = hn::Mul(m22, hn::Sub(hn::Mul(m11, m33), hn::Mul(m13, m31)));
    const auto flip = hn::Lt(det, zero);
    if (!hn::AllFalse(d, flip)) {
      for (size_t k = 0, l = local.n - 1; k < l; ++k, --l) {
        auto swap = [&](V* a) {
          const V ak = a[k], al = a[l];
          a[k] = hn::IfThenElse(flip, al, ak);
          a[l] = hn::IfThenElse(flip, ak, al);
        };
        swap(x3);
        swap(y3);
        swap(z3);
        swap(r3);
      }
    }
    const Slots cosine{x3, y3, z3, r3, local.n};
    V x4[4 * MaxIn], y4[4 * MaxIn], z4[4 * MaxIn], r4[4 * MaxIn];
    const Slots aboveHorizon =
        ClipSlots(d, cosine, load(AnalyticPoints::Hor31), zero, load(AnalyticPoints::Hor33), Slots{x4, y4, z4, r4, 0});
    const auto enough = hn::Ge(EmittedCount(d, aboveHorizon), hn::Set(d, 3.0f));
    // Clip to the support of the clamped cosine, z >= 0, and integrate its edges.
    V x5[8 * MaxIn], y5[8 * MaxIn], z5[8 * MaxIn], r5[8 * MaxIn];
    const Slots clipped = ClipSlots(d, aboveHorizon, zero, zero, one, Slots{x5, y5, z5, r5, 0});
    const V integral = OneOrTwoSided(SignedIntegral(d, clipped), light.twoSided);
    specular = hn::IfThenElseZero(hn::And(shadeSpecular, enough), integral);
  }

  // U_l = L (E_D I_D + E_S ((1 - w) I_S / H + w I_D)).
  put(diffuse, out.diffuseIntegral);
  put(specular, out.specularIntegral);
  const AnalyticPoints::Field diffuseAlbedo[3] = {AnalyticPoints::DiffuseR, AnalyticPoints::DiffuseG,
                                                  AnalyticPoints::DiffuseB};
  const AnalyticPoints::Field specularAlbedo[3] = {AnalyticPoints::SpecularR, AnalyticPoints::SpecularG,
                                                   AnalyticPoints::SpecularB};
  // The specular lobe's model, (1 - w) I_S / H + w I_D, in the scalar code's order.
  const V modelled =
      hn::Add(hn::Mul(load(AnalyticPoints::LtcScale), specular), hn::Mul(load(AnalyticPoints::CosineWeight), diffuse));
  // E_S(P) (AnalyticShader::SpecularAlbedoTowards) where a lane shades a lobe whose Fresnel
  // varies (F0 != F90), else E_S.
  V towards[3] = {load(specularAlbedo[0]), load(specularAlbedo[1]), load(specularAlbedo[2])};
  const AnalyticPoints::Field f0Field[3] = {AnalyticPoints::F0R, AnalyticPoints::F0G, AnalyticPoints::F0B};
  const AnalyticPoints::Field f90Field[3] = {AnalyticPoints::F90R, AnalyticPoints::F90G, AnalyticPoints::F90B};
  const auto constantFresnel =
      hn::And(hn::And(hn::Eq(load(f0Field[0]), load(f90Field[0])), hn::Eq(load(f0Field[1]), load(f90Field[1]))),
              hn::Eq(load(f0Field[2]), load(f90Field[2])));
  const auto followLight = hn::AndNot(constantFresnel, shadeSpecular);
  if (!hn::AllFalse(d, followLight)) {
    V sx = zero, sy = zero, sz = zero;
    // (v / |v| is v * (1 / |v|), as Vec3f's operator/; unemitted slots add nothing.)
    for (size_t k = 0; k < local.n; ++k) {
      const V emitted = hn::IfThenElseZero(hn::Gt(local.real[k], zero), one);
      const V inverseLength =
          hn::Div(one, hn::Sqrt(Dot3(local.x[k], local.y[k], local.z[k], local.x[k], local.y[k], local.z[k])));
      sx = hn::Add(sx, hn::Mul(emitted, hn::Mul(local.x[k], inverseLength)));
      sy = hn::Add(sy, hn::Mul(emitted, hn::Mul(local.y[k], inverseLength)));
      sz = hn::Add(sz, hn::Mul(emitted, hn::Mul(local.z[k], inverseLength)));
    }
    const V inverseSum = hn::Div(one, hn::Sqrt(Dot3(sx, sy, sz, sx, sy, sz)));
    const V wx = load(AnalyticPoints::WoX), wy = load(AnalyticPoints::WoY), wz = load(AnalyticPoints::WoZ);
    const V hx = hn::Add(hn::Mul(sx, inverseSum), wx), hy = hn::Add(hn::Mul(sy, inverseSum), wy),
            hz = hn::Add(hn::Mul(sz, inverseSum), wz);
    const V cosThetaD =
        hn::Min(hn::Max(hn::Div(Dot3(wx, wy, wz, hx, hy, hz), hn::Sqrt(Dot3(hx, hy, hz, hx, hy, hz))), zero), one);
    const V x = hn::Sub(one, cosThetaD);
    const V toLight = hn::Mul(hn::Mul(hn::Mul(hn::Mul(x, x), x), x), x);
    const V coverage = hn::Min(hn::Max(specular, zero), one);
    const V lobeFresnel = load(AnalyticPoints::LobeFresnel);
    const V k = hn::Add(hn::Mul(hn::Sub(one, coverage), toLight), hn::Mul(coverage, lobeFresnel));
    const V fresnel = hn::IfThenElse(hn::And(hn::Ge(k, zero), hn::Le(k, one)), k, lobeFresnel);
    const V magnitude = load(AnalyticPoints::Magnitude);
    for (int c = 0; c < 3; ++c) {
      const V f0 = load(f0Field[c]);
      const V albedo = hn::Mul(hn::Add(f0, hn::Mul(hn::Sub(load(f90Field[c]), f0), fresnel)), magnitude);
      towards[c] = hn::IfThenElse(followLight, albedo, towards[c]);
    }
  }
  for (int c = 0; c < 3; ++c) {
    const V shading = hn::Add(hn::Mul(load(diffuseAlbedo[c]), diffuse), hn::Mul(towards[c], modelled));
    put(hn::Mul(hn::Set(d, light.radiance[c]), shading), out.unshadowed[c]);
  }
}

// One batch of SetupAnalyticSimd: AnalyticShader's constructor, operation for operation.
void SetupBatch(D d, const SurfacePoints& in, size_t i, AnalyticPoints& out) {
  using DI = hn::RebindToSigned<D>;
  const DI di;
  auto load = [&](SurfacePoints::Field f) { return hn::LoadU(d, in[f] + i); };
  auto store = [&](AnalyticPoints::Field f, V v) { hn::StoreU(v, d, out.field[f].data() + i); };
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  store(AnalyticPoints::Px, load(SurfacePoints::Px));
  store(AnalyticPoints::Py, load(SurfacePoints::Py));
  store(AnalyticPoints::Pz, load(SurfacePoints::Pz));

  // LtcShadingFrame(n, wo): x along wo's part orthogonal to n (orthogonalised twice), y = n x x;
  // Frame::FromZ(n) (Duff et al. 2017) at normal incidence.
  const V nx = load(SurfacePoints::Nsx), ny = load(SurfacePoints::Nsy), nz = load(SurfacePoints::Nsz);
  const V wox = load(SurfacePoints::Wox), woy = load(SurfacePoints::Woy), woz = load(SurfacePoints::Woz);
  const V nDotWo = Dot3(nx, ny, nz, wox, woy, woz);
  V tx = hn::Sub(wox, hn::Mul(nx, nDotWo)), ty = hn::Sub(woy, hn::Mul(ny, nDotWo)),
    tz = hn::Sub(woz, hn::Mul(nz, nDotWo));
  const auto normalIncidence = hn::Lt(Dot3(tx, ty, tz, tx, ty, tz), hn::Set(d, 1e-12f));
  const V nDotT = Dot3(nx, ny, nz, tx, ty, tz);
  tx = hn::Sub(tx, hn::Mul(nx, nDotT));
  ty = hn::Sub(ty, hn::Mul(ny, nDotT));
  tz = hn::Sub(tz, hn::Mul(nz, nDotT));
  const V inverseLength = hn::Div(one, hn::Sqrt(Dot3(tx, ty, tz, tx, ty, tz)));
  V xx = hn::Mul(tx, inverseLength), xy = hn::Mul(ty, inverseLength), xz = hn::Mul(tz, inverseLength);
  V yx = hn::Sub(hn::Mul(ny, xz), hn::Mul(nz, xy)), yy = hn::Sub(hn::Mul(nz, xx), hn::Mul(nx, xz)),
    yz = hn::Sub(hn::Mul(nx, xy), hn::Mul(ny, xx));
  {
    V fxx, fxy, fxz, fyx, fyy, fyz;
    FrameFromZ(d, nx, ny, nz, fxx, fxy, fxz, fyx, fyy, fyz);
    xx = hn::IfThenElse(normalIncidence, fxx, xx);
    xy = hn::IfThenElse(normalIncidence, fxy, xy);
    xz = hn::IfThenElse(normalIncidence, fxz, xz);
    yx = hn::IfThenElse(normalIncidence, fyx, yx);
    yy = hn::IfThenElse(normalIncidence, fyy, yy);
    yz = hn::IfThenElse(normalIncidence, fyz, yz);
  }
  store(AnalyticPoints::T1x, xx);
  store(AnalyticPoints::T1y, xy);
  store(AnalyticPoints::T1z, xz);
  store(AnalyticPoints::T2x, yx);
  store(AnalyticPoints::T2y, yy);
  store(AnalyticPoints::T2z, yz);
  store(AnalyticPoints::Nx, nx);
  store(AnalyticPoints::Ny, ny);
  store(AnalyticPoints::Nz, nz);
  const V gx = load(SurfacePoints::Ngx), gy = load(SurfacePoints::Ngy), gz = load(SurfacePoints::Ngz);
  store(AnalyticPoints::GnX, Dot3(gx, gy, gz, xx, xy, xz));
  store(AnalyticPoints::GnY, Dot3(gx, gy, gz, yx, yy, yz));
  store(AnalyticPoints::GnZ, Dot3(gx, gy, gz, nx, ny, nz));

  // Nothing when the viewer is below the shading horizon (Bsdf::EvalDiffuse).
  const V cosThetaO = hn::Min(hn::Max(nDotWo, zero), one);
  const auto front = hn::Gt(cosThetaO, zero);
  store(AnalyticPoints::DiffuseR, hn::IfThenElseZero(front, load(SurfacePoints::DiffuseR)));
  store(AnalyticPoints::DiffuseG, hn::IfThenElseZero(front, load(SurfacePoints::DiffuseG)));
  store(AnalyticPoints::DiffuseB, hn::IfThenElseZero(front, load(SurfacePoints::DiffuseB)));
  const V f0[3] = {load(SurfacePoints::F0R), load(SurfacePoints::F0G), load(SurfacePoints::F0B)};
  const V f90[3] = {load(SurfacePoints::F90R), load(SurfacePoints::F90G), load(SurfacePoints::F90B)};
  const V maxF0 = hn::Max(f0[0], hn::Max(f0[1], f0[2])), maxF90 = hn::Max(f90[0], hn::Max(f90[1], f90[2]));
  const auto hasSpecular = hn::And(hn::Or(hn::Gt(maxF90, zero), hn::Gt(maxF0, zero)), front);

  // LookupGgxLtc(sqrt(alpha), cos theta_o): bilinear in the table (IndexCoordinate, Mix).
  const int size = GgxLtcTableSize();
  auto indexCoordinate = [&](V p, hn::Vec<DI>& i0, V& t) {
    const V f = hn::Mul(hn::Min(hn::Max(hn::IfThenZeroElse(hn::IsNaN(p), p), zero), one), hn::Set(d, float(size - 1)));
    i0 = hn::Min(hn::ConvertTo(di, f), hn::Set(di, size - 2));
    t = hn::Sub(f, hn::ConvertTo(d, i0));
  };
  hn::Vec<DI> ri, vi;
  V rt, vt;
  indexCoordinate(hn::Sqrt(load(SurfacePoints::Alpha)), ri, rt);
  indexCoordinate(hn::Sqrt(hn::Max(hn::Sub(one, cosThetaO), zero)), vi, vt);
  constexpr int Stride = int(sizeof(LtcTableRecord) / sizeof(float));
  static_assert(sizeof(LtcTableRecord) == Stride * sizeof(float), "LtcTableRecord: floats only");
  const float* table = &GgxLtcTableEntry(0, 0).inv11;
  const auto entry = hn::Mul(hn::Add(hn::Mul(ri, hn::Set(di, size)), vi), hn::Set(di, Stride));
  const auto entryRow = hn::Add(entry, hn::Set(di, size * Stride));
  const auto next = hn::Set(di, Stride);
  auto mix = [&](V a, V b, V t) { return hn::Add(hn::Mul(hn::Sub(one, t), a), hn::Mul(t, b)); };
  auto lookup = [&](size_t fieldOffset) {  // offsetof the field in LtcTableRecord
    const float* base = table + fieldOffset / sizeof(float);
    const V lo = mix(hn::GatherIndex(d, base, entry), hn::GatherIndex(d, base, hn::Add(entry, next)), vt);
    const V hi = mix(hn::GatherIndex(d, base, entryRow), hn::GatherIndex(d, base, hn::Add(entryRow, next)), vt);
    return mix(lo, hi, rt);
  };
  const V inv11 = lookup(offsetof(LtcTableRecord, inv11)), inv13 = lookup(offsetof(LtcTableRecord, inv13)),
          inv31 = lookup(offsetof(LtcTableRecord, inv31)), inv33 = lookup(offsetof(LtcTableRecord, inv33));
  const V magnitude = lookup(offsetof(LtcTableRecord, magnitude)), fresnel = lookup(offsetof(LtcTableRecord, fresnel));
  const V cosineWeight = lookup(offsetof(LtcTableRecord, cosineWeight));
  // M = (M^-1)^-1 (LtcMatrix::Inverse), only its last row, and the LTC's mass above the horizon
  // (Ltc::HorizonFraction).
  const V inverseDet = hn::Div(one, hn::Sub(hn::Mul(inv11, inv33), hn::Mul(inv13, inv31)));
  const V m31 = hn::Mul(hn::Neg(inv31), inverseDet), m33 = hn::Mul(inv11, inverseDet);
  const V horizonLength = hn::Sqrt(hn::Add(hn::Mul(m31, m31), hn::Mul(m33, m33)));
  const V horizon = hn::IfThenElse(hn::Gt(horizonLength, zero),
                                   hn::Mul(hn::Set(d, 0.5f), hn::Add(one, hn::Div(m33, horizonLength))), one);
  // Without a specular lobe: the identity LTC and LtcLookup's defaults.
  store(AnalyticPoints::Inv11, hn::IfThenElse(hasSpecular, inv11, one));
  store(AnalyticPoints::Inv13, hn::IfThenElseZero(hasSpecular, inv13));
  store(AnalyticPoints::Inv22, one);
  store(AnalyticPoints::Inv31, hn::IfThenElseZero(hasSpecular, inv31));
  store(AnalyticPoints::Inv33, hn::IfThenElse(hasSpecular, inv33, one));
  store(AnalyticPoints::Hor31, hn::IfThenElseZero(hasSpecular, m31));
  store(AnalyticPoints::Hor33, hn::IfThenElse(hasSpecular, m33, one));
  store(AnalyticPoints::HasSpecular, hn::IfThenElseZero(hasSpecular, one));
  // E_S = F0 (A - B) + F90 B (LtcLookup::SpecularAlbedo).
  const V albedoWeight = hn::Sub(magnitude, fresnel);
  const AnalyticPoints::Field specularAlbedo[3] = {AnalyticPoints::SpecularR, AnalyticPoints::SpecularG,
                                                   AnalyticPoints::SpecularB};
  for (int c = 0; c < 3; ++c)
    store(specularAlbedo[c],
          hn::IfThenElseZero(hasSpecular, hn::Add(hn::Mul(f0[c], albedoWeight), hn::Mul(f90[c], fresnel))));
  store(AnalyticPoints::LtcScale, hn::IfThenElse(hasSpecular, hn::Div(hn::Sub(one, cosineWeight), horizon), one));
  store(AnalyticPoints::CosineWeight, hn::IfThenElseZero(hasSpecular, cosineWeight));
  // What E_S(P) needs: wo in the LTC frame (Frame::ToLocal), F0, F90, A and B / A.
  store(AnalyticPoints::WoX, hn::IfThenElseZero(hasSpecular, Dot3(xx, xy, xz, wox, woy, woz)));
  store(AnalyticPoints::WoY, hn::IfThenElseZero(hasSpecular, Dot3(yx, yy, yz, wox, woy, woz)));
  store(AnalyticPoints::WoZ, hn::IfThenElseZero(hasSpecular, Dot3(nx, ny, nz, wox, woy, woz)));
  const AnalyticPoints::Field f0Field[3] = {AnalyticPoints::F0R, AnalyticPoints::F0G, AnalyticPoints::F0B};
  const AnalyticPoints::Field f90Field[3] = {AnalyticPoints::F90R, AnalyticPoints::F90G, AnalyticPoints::F90B};
  for (int c = 0; c < 3; ++c) {
    store(f0Field[c], hn::IfThenElseZero(hasSpecular, f0[c]));
    store(f90Field[c], hn::IfThenElseZero(hasSpecular, f90[c]));
  }
  store(AnalyticPoints::Magnitude, hn::IfThenElseZero(hasSpecular, magnitude));
  const auto positive = hn::And(hasSpecular, hn::Gt(magnitude, zero));
  store(AnalyticPoints::LobeFresnel,
        hn::IfThenElseZero(positive, hn::Div(fresnel, hn::IfThenElse(positive, magnitude, one))));
}

}  // namespace

void SetupAnalytic(const SurfacePoints& in, AnalyticPoints& out) {
  const D d;
  const size_t lanes = hn::Lanes(d);
  const size_t padded = PaddedSimdCount(in.count);
  for (size_t i = 0; i < padded; i += lanes) SetupBatch(d, in, i, out);
}

void ShadeAnalytic(const AnalyticPoints& points, const LightGeometry& light, bool accumulate, AnalyticTermsSoA& out) {
  const D d;
  const size_t lanes = hn::Lanes(d);
  const size_t padded = PaddedSimdCount(points.count);
  for (size_t i = 0; i < padded; i += lanes) {
    if (light.count <= 4) ShadeBatch<4>(d, points, light, accumulate, i, out);
    else ShadeBatch<MaxPolygonVertices>(d, points, light, accumulate, i, out);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace penumbra
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace penumbra {

LightGeometry::LightGeometry(const AreaLight& light) {
  const auto& v = light.Vertices();
  count = int(v.size());
  for (int i = 0; i < count; ++i) {
    vx[i] = v[i].x;
    vy[i] = v[i].y;
    vz[i] = v[i].z;
  }
  if (light.Shape() == LightShape::Tube) {
    tube = true;
    count = DiskPolygonVertices;
    radius = light.Radius();
    const Vec3f a = light.End(1) - light.End(0);
    for (int c = 0; c < 3; ++c) {
      end[0][c] = light.End(0)[c];
      end[1][c] = light.End(1)[c];
      axis[c] = a[c];
    }
    axisLength2 = LengthSquared(a);
  }
  if (light.Shape() == LightShape::Sphere) {
    sphere = true;
    count = DiskPolygonVertices;
    cx = light.Centroid().x;
    cy = light.Centroid().y;
    cz = light.Centroid().z;
    radius = light.Radius();
  }
  nx = light.Normal().x;
  ny = light.Normal().y;
  nz = light.Normal().z;
  planeTolerance = light.PlaneTolerance();
  twoSided = light.TwoSided();
  radiance[0] = light.Radiance().x;
  radiance[1] = light.Radiance().y;
  radiance[2] = light.Radiance().z;
  for (const AreaLight& cell : light.TextureCells()) cells.emplace_back(cell);
}

void AnalyticPoints::Resize(size_t n) {
  count = n;
  for (auto& f : field) f.resize(PaddedSimdCount(n));
}

void AnalyticPoints::Set(size_t i, const AnalyticShader& s) {
  const Frame& frame = s.LtcFrame();
  const LtcMatrix& inv = s.SpecularLtc().CosineFromLocal();
  const LtcMatrix& m = s.SpecularLtc().LocalFromCosine();
  // clang-format off
  const float values[FieldCount] = {
      s.Position().x, s.Position().y, s.Position().z,
      frame.x.x, frame.x.y, frame.x.z,
      frame.y.x, frame.y.y, frame.y.z,
      frame.z.x, frame.z.y, frame.z.z,
      s.GeometricNormalLtc().x, s.GeometricNormalLtc().y, s.GeometricNormalLtc().z,
      inv.m11, inv.m13, inv.m22, inv.m31, inv.m33,
      m.m31, m.m33,
      s.HasSpecular() ? 1.0f : 0.0f,
      s.DiffuseAlbedo().x, s.DiffuseAlbedo().y, s.DiffuseAlbedo().z,
      s.SpecularAlbedo().x, s.SpecularAlbedo().y, s.SpecularAlbedo().z,
      s.SpecularModel().ltcScale, s.SpecularModel().cosineWeight,
      s.WoLtc().x, s.WoLtc().y, s.WoLtc().z,
      s.F0().x, s.F0().y, s.F0().z, s.F90().x, s.F90().y, s.F90().z,
      s.HasSpecular() ? s.SpecularModel().magnitude : 0.0f, s.LobeFresnel()};
  // clang-format on
  for (int f = 0; f < FieldCount; ++f) field[f][i] = values[f];
}

void AnalyticPoints::Pad() { PadFields(field, count); }

namespace {

// The planes' records of the n consecutive pixels from 'first' into fields x, y, z (and, for
// the BSDF, into its ten fields): copies in loops that vectorise, since the pixels are
// contiguous (__restrict parameters: GCC ignores it on local pointers).
void DeinterleaveVectors(size_t n, const float* __restrict from, float* __restrict x, float* __restrict y,
                         float* __restrict z) {
  for (size_t k = 0; k < n; ++k) {
    x[k] = from[3 * k];
    y[k] = from[3 * k + 1];
    z[k] = from[3 * k + 2];
  }
}

void DeinterleaveBsdf(size_t n, const BsdfParams* __restrict from, float* __restrict alpha, float* const* rgb) {
  for (size_t k = 0; k < n; ++k) {
    const BsdfParams& b = from[k];
    alpha[k] = b.alpha;
    const Vec3f colours[3] = {b.diffuse, b.f0, b.f90};
    for (int c = 0; c < 3; ++c) {
      rgb[3 * c][k] = colours[c].x;
      rgb[3 * c + 1][k] = colours[c].y;
      rgb[3 * c + 2][k] = colours[c].z;
    }
  }
}

}  // namespace

void SurfacePoints::Gather(const GBuffer& g, std::span<const uint32_t> pixels) {
  count = pixels.size();
  for (auto& f : field) f.resize(PaddedSimdCount(count));
  float* rgb[9];
  for (int c = 0; c < 9; ++c) rgb[c] = field[DiffuseR + c].data();
  // Run by run of consecutive pixels (a tile's rows, where every pixel is a surface).
  for (size_t begin = 0; begin < count;) {
    size_t end = begin + 1;
    while (end < count && pixels[end] == pixels[end - 1] + 1) ++end;
    const size_t n = end - begin, first = pixels[begin];
    const auto vectors = [&](const PixelVector<Vec3f>& plane, Field x) {
      DeinterleaveVectors(n, &plane[first].x, field[x].data() + begin, field[x + 1].data() + begin,
                          field[x + 2].data() + begin);
    };
    vectors(g.position, Px);
    vectors(g.geometricNormal, Ngx);
    vectors(g.shadingNormal, Nsx);
    vectors(g.wo, Wox);
    float* at[9];
    for (int c = 0; c < 9; ++c) at[c] = rgb[c] + begin;
    DeinterleaveBsdf(n, &g.bsdf[first], field[Alpha].data() + begin, at);
    begin = end;
  }
  PadFields(field, count);
}

void SurfacePoints::Set(std::span<const SurfacePoint> points) {
  count = points.size();
  for (auto& f : field) f.resize(PaddedSimdCount(count));
  for (size_t k = 0; k < count; ++k) {
    const SurfacePoint& s = points[k];
    const Vec3f vectors[4] = {s.position, s.ng, s.shading.z, s.wo};
    for (int v = 0; v < 4; ++v) {
      field[Px + 3 * v][k] = vectors[v].x;
      field[Px + 3 * v + 1][k] = vectors[v].y;
      field[Px + 3 * v + 2][k] = vectors[v].z;
    }
    field[Alpha][k] = s.bsdf.alpha;
    const Vec3f colours[3] = {s.bsdf.diffuse, s.bsdf.f0, s.bsdf.f90};
    for (int c = 0; c < 3; ++c) {
      field[DiffuseR + 3 * c][k] = colours[c].x;
      field[DiffuseR + 3 * c + 1][k] = colours[c].y;
      field[DiffuseR + 3 * c + 2][k] = colours[c].z;
    }
  }
  PadFields(field, count);
}

void AnalyticTermsSoA::Resize(size_t padded) {
  diffuseIntegral.resize(padded);
  specularIntegral.resize(padded);
  for (auto& u : unshadowed) u.resize(padded);
}

void SetupAnalyticSimd(SimdIsa isa, const SurfacePoints& in, AnalyticPoints& out) {
  out.Resize(in.count);
  if (in.count == 0) return;
  if (!IsSimdIsaSupported(isa)) isa = SupportedSimdIsas().back();
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::SetupAnalytic(in, out);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::SetupAnalytic(in, out);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::SetupAnalytic(in, out);
#endif
    default: break;
  }
  HWY_STATIC_DISPATCH(SetupAnalytic)(in, out);
}

namespace {

void DispatchShadeAnalytic(SimdIsa isa, const AnalyticPoints& points, const LightGeometry& light, bool accumulate,
                           AnalyticTermsSoA& out) {
  // Never run an instruction set the CPU lacks (that would be SIGILL, not a slow path).
  if (!IsSimdIsaSupported(isa)) isa = SupportedSimdIsas().back();
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case SimdIsa::Avx512: return N_AVX3::ShadeAnalytic(points, light, accumulate, out);
#endif
#if HWY_TARGETS & HWY_AVX2
    case SimdIsa::Avx2: return N_AVX2::ShadeAnalytic(points, light, accumulate, out);
#endif
#if HWY_TARGETS & HWY_SSE4
    case SimdIsa::Sse4: return N_SSE4::ShadeAnalytic(points, light, accumulate, out);
#endif
    default: break;
  }
  // Scalar, or an ISA this build lacks: the baseline target's kernel (same arithmetic).
  HWY_STATIC_DISPATCH(ShadeAnalytic)(points, light, accumulate, out);
}

}  // namespace

void ShadeAnalyticSimd(SimdIsa isa, const AnalyticPoints& points, const LightGeometry& light, AnalyticTermsSoA& out) {
  out.Resize(PaddedSimdCount(points.count));
  if (points.count == 0) return;
  if (light.cells.empty()) return DispatchShadeAnalytic(isa, points, light, false, out);
  // A textured light: the sum over its cells, in AnalyticShader::Shade's order.
  for (size_t c = 0; c < light.cells.size(); ++c) DispatchShadeAnalytic(isa, points, light.cells[c], c > 0, out);
}

}  // namespace penumbra
#endif  // HWY_ONCE
