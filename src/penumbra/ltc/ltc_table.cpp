#include "penumbra/ltc/ltc_table.h"

#include <algorithm>
#include <cmath>

// Defines penumbra::ltc_data::GgxTableSize, GgxTable[GgxTableSize^2], SphereTableSize and
// SphereTable[SphereTableSize^2].
#include "penumbra/ltc/ltc_table_data.inc"

namespace penumbra {
namespace {

static_assert(sizeof(ltc_data::GgxTable) / sizeof(ltc_data::GgxTable[0]) ==
              size_t(ltc_data::GgxTableSize) * ltc_data::GgxTableSize);
static_assert(sizeof(ltc_data::SphereTable) / sizeof(ltc_data::SphereTable[0]) ==
              size_t(ltc_data::SphereTableSize) * ltc_data::SphereTableSize);
static_assert(ltc_data::GgxTableSize >= 2 && ltc_data::SphereTableSize >= 2);

// Index coordinate of parameter p in [0, 1] on n samples (see ltc_table.h): the lower sample
// and the weight of the upper one.
struct Bilerp {
  int i0;
  float t;
};
Bilerp IndexCoordinate(float p, int n) {
  const float f = Clamp(std::isnan(p) ? 0.0f : p, 0, 1) * float(n - 1);
  const int i0 = std::min(int(f), n - 2);
  return {i0, f - float(i0)};
}

float Mix(float a, float b, float t) { return (1 - t) * a + t * b; }

LtcTableRecord Mix(const LtcTableRecord& a, const LtcTableRecord& b, float t) {
  return {Mix(a.inv11, b.inv11, t),
          Mix(a.inv13, b.inv13, t),
          Mix(a.inv31, b.inv31, t),
          Mix(a.inv33, b.inv33, t),
          Mix(a.magnitude, b.magnitude, t),
          Mix(a.fresnel, b.fresnel, t),
          Mix(a.m11, b.m11, t),
          Mix(a.m22, b.m22, t),
          Mix(a.m13, b.m13, t),
          Mix(a.phi, b.phi, t),
          Mix(a.cosineWeight, b.cosineWeight, t)};
}

}  // namespace

int GgxLtcTableSize() { return ltc_data::GgxTableSize; }

const LtcTableRecord& GgxLtcTableEntry(int i, int j) {
  const int n = ltc_data::GgxTableSize;
  return ltc_data::GgxTable[std::clamp(i, 0, n - 1) * n + std::clamp(j, 0, n - 1)];
}

LtcTableRecord InterpolateGgxLtc(float roughness, float cosThetaO) {
  const int n = ltc_data::GgxTableSize;
  const Bilerp r = IndexCoordinate(roughness, n);
  const Bilerp v = IndexCoordinate(SafeSqrt(1 - Clamp(cosThetaO, 0, 1)), n);
  const LtcTableRecord lo = Mix(GgxLtcTableEntry(r.i0, v.i0), GgxLtcTableEntry(r.i0, v.i0 + 1), v.t);
  const LtcTableRecord hi = Mix(GgxLtcTableEntry(r.i0 + 1, v.i0), GgxLtcTableEntry(r.i0 + 1, v.i0 + 1), v.t);
  return Mix(lo, hi, r.t);
}

LtcLookup LookupGgxLtc(float roughness, float cosThetaO) {
  const LtcTableRecord e = InterpolateGgxLtc(roughness, cosThetaO);
  LtcLookup out;
  out.ltc = Ltc::FromCosineFromLocal(LtcMatrix{e.inv11, e.inv13, 1, e.inv31, e.inv33});
  out.magnitude = e.magnitude;
  out.fresnel = e.fresnel;
  out.cosineWeight = e.cosineWeight;
  out.ltcScale = (1 - e.cosineWeight) / out.ltc.HorizonFraction();
  return out;
}

int SphereTableSize() { return ltc_data::SphereTableSize; }

float SphereTableEntry(int i, int j) {
  const int n = ltc_data::SphereTableSize;
  return ltc_data::SphereTable[std::clamp(i, 0, n - 1) * n + std::clamp(j, 0, n - 1)];
}

float LookupSphereTable(float z, float formFactorLength) {
  const int n = ltc_data::SphereTableSize;
  const Bilerp u = IndexCoordinate(0.5f * Clamp(z, -1, 1) + 0.5f, n);
  const Bilerp v = IndexCoordinate(formFactorLength, n);
  const float lo = Mix(SphereTableEntry(u.i0, v.i0), SphereTableEntry(u.i0, v.i0 + 1), v.t);
  const float hi = Mix(SphereTableEntry(u.i0 + 1, v.i0), SphereTableEntry(u.i0 + 1, v.i0 + 1), v.t);
  return Mix(lo, hi, u.t);
}

float ClippedSphereFormFactor(Vec3f formFactor) {
  const float len = Length(formFactor);
  if (!(len > 0)) return 0;
  return len * LookupSphereTable(formFactor.z / len, len);
}

}  // namespace penumbra
