#pragma once
// Random numbers for the screen-space passes (the shadow-ray lighting pass): a stateless
// sampler addressed by (pixel, stream, sample, dimension pair), so a value does not depend on
// threads, tiles or the order of calls (docs/design.md section 3). Three kinds:
//
//   White      independent uniform values: a hash of (seed, pixel, stream, sample, dimension).
//   Sobol      per-pixel Owen-scrambled Sobol (0,2)-sequence (sampler.h, Burley 2020), an
//              independent scramble per (seed, pixel, stream, dimension pair): stratified within
//              a pixel, white noise across pixels.
//   BlueNoise  (the default) the same sequence, scrambled identically for every pixel (the
//              scramble keyed by (seed, stream, dimension pair) only), then digitally shifted
//              per pixel: both coordinates XORed with a blue-noise 2-vector, two channels of
//              BlueNoiseTexture::Builtin() (void-and-cluster, blue_noise.h) read at
//              (x + ox, y + oy) with a toroidal offset (ox, oy) and a channel pair drawn from
//              (seed, stream, dimension pair), so lights, dimensions and seeds see decorrelated
//              masks. Stratified within a pixel, blue noise across pixels.
//
// Guarantees (tests/math/screen_sampler_test.cpp):
//   - every value lies in [0, 1) (24-bit floats, clamped to OneMinusEpsilon like sampler.h);
//   - every value is uniform in [0, 1)^2 over seeds, so estimators stay unbiased: an
//     Owen-scrambled point is uniform (as far as the scramble's hash is: sampler.h), and an XOR
//     with a fixed shift maps uniform bits to uniform bits (a digital shift; Dick &
//     Pillichshammer 2010, "Digital Nets and Sequences");
//   - Sobol and BlueNoise: the first 2^k samples of a pixel form a (0,k,2)-net in every
//     dimension pair (a digital shift maps elementary intervals onto elementary intervals);
//   - Get1D(..., d) is Get2D(..., d).x.
//
// Why an XOR (digital shift) and not the Cranley-Patterson rotation (p + b mod 1, Cranley &
// Patterson 1976) of Georgiev & Fajardo 2016 ("Blue-noise dithered sampling", SIGGRAPH Talks):
// a rotation breaks the nets (a rotated elementary interval straddles two), and with them
// Owen scrambling's fast convergence, while the XOR keeps them. It is also the form of Heitz,
// Belcour, Ostromoukhov, Coeurjolly & Iehl 2019 ("A low-discrepancy sampler that distributes
// Monte Carlo errors as a blue noise in screen space", SIGGRAPH Talks), whose per-pixel XOR
// scrambling keys are optimised offline for chosen integrands; ours are dither-array values,
// for any integrand and without an optimisation. Measured on 128 x 128 error images over 16
// seeds (docs/sampling.md has the table), low-frequency error power (radius < 16) relative to
// White at the same spp, XOR vs rotation: at 1 spp half-plane 0.38 vs 0.38, disk 0.46 vs 0.43,
// 1-D step 0.08 vs 0.05 (per-pixel error equal); at 4 spp half-plane 0.32 vs 0.38, disk 0.42 vs
// 0.48. The rotation's per-pixel error is 1.4x the XOR's at 2 spp, 1.6x at 4 and 1.9x at 16
// (the XOR's equals Sobol's). Heitz & Belcour 2019 (EGSR, permuting pixel seeds between
// frames) needs the previous frame, and Ahmed & Wonka 2020 (hierarchical ordering of pixels)
// needs the sample count in the sample index: neither fits a single-frame, stateless sampler.
// Limitation: the 2-D shift comes from two independent scalar masks, so it is blue in each
// coordinate (1-D integrands: 0.08) but only partly for integrands of both (0.4 to 0.5); a
// jointly optimised vector mask would do better there (not done).
//
// Get2D/Get1D are const, thread-safe, allocation-free and cost a few hashes: they are called
// per pixel, per light, per sample in the lighting pass.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "penumbra/math/blue_noise.h"
#include "penumbra/math/vec.h"

namespace penumbra {

enum class SamplerKind { BlueNoise, Sobol, White };

// "blue-noise", "sobol", "white"; ParseSamplerKind throws std::invalid_argument on anything else.
SamplerKind ParseSamplerKind(std::string_view name);
const char* SamplerKindName(SamplerKind kind);
// "blue-noise, sobol, white", for help texts and error messages.
std::string SamplerKindNames();

class ScreenSampler {
 public:
  // BlueNoise reads BlueNoiseTexture::Builtin().
  ScreenSampler(SamplerKind kind, uint64_t seed);
  // The same with another texture (at least 2 channels; it must outlive the sampler).
  ScreenSampler(SamplerKind kind, uint64_t seed, const BlueNoiseTexture& texture);

  SamplerKind Kind() const { return kind_; }
  uint64_t Seed() const { return seed_; }

  // Sample 'sample' (0..N-1 of a pixel's N samples) of dimension pair 'dimension' (0, 1, 2, ...)
  // for 'stream' (the caller passes the light index) at pixel (x, y).
  Vec2f Get2D(int x, int y, uint32_t stream, uint32_t sample, uint32_t dimension) const;
  // The first coordinate of that pair.
  float Get1D(int x, int y, uint32_t stream, uint32_t sample, uint32_t dimension) const;
  // Get2D and Get1D at the n pixels (x[i], y[i]) for one (stream, sample, dimension): the same
  // values, with the part that does not depend on the pixel (BlueNoise: the scrambled Sobol
  // point and the mask's placement) computed once.
  void Get2D(const int* x, const int* y, size_t n, uint32_t stream, uint32_t sample, uint32_t dimension, float* outX,
             float* outY) const;
  void Get1D(const int* x, const int* y, size_t n, uint32_t stream, uint32_t sample, uint32_t dimension,
             float* out) const;

 private:
  SamplerKind kind_;
  uint64_t seed_;
  const BlueNoiseTexture* texture_;
};

}  // namespace penumbra
