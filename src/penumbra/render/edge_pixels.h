#pragma once
// The edge pass's search for the pixels of a G-buffer that lie beside a geometric edge
// (edge_antialias.h resolves them with sub-pixel rays). The scalar code is the reference; the
// SIMD kernel (Google Highway, 16 pixels per AVX-512 instruction) evaluates the same float
// operations in the same order, so both find the same pixels (tests/render/edge_pixels_test.cpp).

#include <cstdint>
#include <vector>

#include "penumbra/image/image.h"
#include "penumbra/render/gbuffer.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {

// The pixels of g beside a geometric edge: one of the 4 neighbours differs in coverage,
// object or material, its shading normal by more than ~18 degrees, or its point lies off this
// pixel's tangent plane by more than 2 % of the depth — and, given the frame's image, their
// luminances differ by more than 'contrast' of the larger (an edge nobody can see is left
// alone). Raster order.
std::vector<uint32_t> FindEdgePixels(const GBuffer& g, const Image* image = nullptr, float contrast = 0,
                                     SimdIsa isa = DefaultSimdIsa());

}  // namespace penumbra
