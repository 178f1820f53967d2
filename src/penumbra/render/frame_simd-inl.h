// Frame::FromZ (math/vec.h; Duff et al. 2017, "Building an orthonormal basis, revisited") over
// SIMD lanes, in the scalar code's order of float operations, so every lane is bit-identical to
// it. A Highway "-inl" header: included by kernel files once per target (foreach_target.h).

#if defined(PENUMBRA_RENDER_FRAME_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PENUMBRA_RENDER_FRAME_SIMD_INL_H_
#undef PENUMBRA_RENDER_FRAME_SIMD_INL_H_
#else
#define PENUMBRA_RENDER_FRAME_SIMD_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace penumbra {
namespace HWY_NAMESPACE {

// The frame's x and y for the unit normal n (its z is n itself).
template <class D, class V = hwy::HWY_NAMESPACE::Vec<D>>
void FrameFromZ(D d, V nx, V ny, V nz, V& xx, V& xy, V& xz, V& yx, V& yy, V& yz) {
  namespace hn = hwy::HWY_NAMESPACE;
  const V one = hn::Set(d, 1.0f);
  const V sign = hn::CopySign(one, nz);
  const V a = hn::Div(hn::Set(d, -1.0f), hn::Add(sign, nz));
  const V b = hn::Mul(hn::Mul(nx, ny), a);
  xx = hn::Add(one, hn::Mul(hn::Mul(hn::Mul(sign, nx), nx), a));
  xy = hn::Mul(sign, b);
  xz = hn::Mul(hn::Neg(sign), nx);
  yx = b;
  yy = hn::Add(sign, hn::Mul(hn::Mul(ny, ny), a));
  yz = hn::Neg(ny);
}

}  // namespace HWY_NAMESPACE
}  // namespace penumbra
HWY_AFTER_NAMESPACE();

#endif  // PENUMBRA_RENDER_FRAME_SIMD_INL_H_
