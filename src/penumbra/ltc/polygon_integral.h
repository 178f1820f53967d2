#pragma once
// Integrals of the clamped cosine D_o(w) = max(0, w.z) / pi over spherical polygons, the
// core of LTC shading (Heitz, Dupuy, Hill & Neubelt 2016, "Real-time polygonal-light shading
// with linearly transformed cosines", Sec. 4 and Appendix): the polygon is clipped to the
// upper hemisphere and the integral is a sum over its edges (Lambert 1760 / Arvo 1995):
//
//   I = 1/(2 pi) sum_i acos(v_i . v_i+1) (v_i x v_i+1).z / |v_i x v_i+1|     (v unit)
//
// The vertices are given relative to the shading point, in the frame whose +z is the
// normal (or, for LTC, after the transform by M^-1). Orientation: penumbra's lights wind
// counter-clockwise about their emitting normal, so a light that faces the origin winds
// counter-clockwise seen from it; such a polygon integrates to a positive value here (the
// edge sum above is then negative: we return its negation).

#include "penumbra/lights/area_light.h"
#include "penumbra/math/vec.h"

namespace penumbra {

// Clips a convex polygon (vertices relative to the origin) to the half-space
// Dot(normal, v) >= 0 (Sutherland-Hodgman). Returns 'in' itself when nothing is clipped,
// else 'scratch' holding the clipped polygon; 'count' is updated. Geometrically clipping
// adds at most one vertex, but for points (nearly) in the polygon's plane the signs are
// rounding noise and each input vertex can emit two: 'scratch' must hold 2 * count.
const Vec3f* ClipToHalfSpace(const Vec3f* in, int& count, Vec3f normal, Vec3f* scratch);

// The edge term acos(a.b) (a x b).z / |a x b| for unit vectors a, b: exact form.
float EdgeIntegral(Vec3f a, Vec3f b);
// The same with the rational fit of Hill & Heitz (2017 "Real-time area lighting: a
// journey from research to production"), measured against the exact form in the tests.
float EdgeIntegralFast(Vec3f a, Vec3f b);

// Which edge form the polygon integrals use (measured in microbench/analytic_bench.cpp and
// tests/ltc/polygon_integral_test.cpp).
enum class EdgeForm { Exact, Fast };

// Signed integral of max(0, z)/pi over the polygon (vertices relative to the origin, not
// necessarily unit, already above the horizon): positive when it winds counter-clockwise
// seen from the origin.
float SignedClampedCosineIntegral(const Vec3f* vertices, int count, EdgeForm form = EdgeForm::Fast);

// The form factor of a polygonal emitter (vertices relative to the point, in the frame
// whose +z is the normal, count <= 2 * MaxPolygonVertices): the integral of max(0, z)/pi
// over the part of the polygon above the horizon; 0 from behind a one-sided emitter.
float ClampedCosineIntegral(const Vec3f* vertices, int count, bool twoSided, EdgeForm form = EdgeForm::Fast);

}  // namespace penumbra
