#include "penumbra/math/screen_sampler.h"

#include <stdexcept>

#include "penumbra/math/rng.h"
#include "penumbra/math/sampler.h"

namespace penumbra {

namespace {

uint64_t PixelKey(int x, int y) { return (uint64_t(uint32_t(y)) << 32) | uint32_t(x); }

// White: 64 hashed bits per (seed, pixel, stream, sample, dimension pair), 32 per coordinate.
uint64_t WhiteBits(uint64_t seed, int x, int y, uint32_t stream, uint32_t sample, uint32_t dimension) {
  return HashKey(HashKey(seed, PixelKey(x, y), stream), sample, dimension);
}

// BlueNoise: the scramble shared by all pixels, and the mask's placement, both from
// (seed, stream, dimension pair).
struct BlueNoiseMask {
  uint64_t scrambleKey;
  int offsetX, offsetY, channel;  // the pair of channels (channel, channel + 1) mod channels
};
BlueNoiseMask MaskFor(uint64_t seed, uint32_t stream, uint32_t dimension, int channels) {
  const uint64_t key = HashKey(seed ^ 0xb7e151628aed2a6bull, stream, dimension);
  const uint64_t placement = MixBits(key ^ 0x243f6a8885a308d3ull);
  // Offsets of 16 bits wrap on any texture size (a power of two); for 4 channels the pair is
  // (0, 1), (1, 2), (2, 3) or (3, 0).
  return {key, int(placement & 0xFFFF), int((placement >> 16) & 0xFFFF), int((placement >> 32) % uint64_t(channels))};
}

}  // namespace

SamplerKind ParseSamplerKind(std::string_view name) {
  if (name == "blue-noise") return SamplerKind::BlueNoise;
  if (name == "sobol") return SamplerKind::Sobol;
  if (name == "white") return SamplerKind::White;
  throw std::invalid_argument("unknown sampler '" + std::string(name) + "' (expected one of " + SamplerKindNames() +
                              ")");
}

const char* SamplerKindName(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::BlueNoise: return "blue-noise";
    case SamplerKind::Sobol: return "sobol";
    case SamplerKind::White: return "white";
  }
  return "?";
}

std::string SamplerKindNames() { return "blue-noise, sobol, white"; }

ScreenSampler::ScreenSampler(SamplerKind kind, uint64_t seed)
    : ScreenSampler(kind, seed, BlueNoiseTexture::Builtin()) {}

ScreenSampler::ScreenSampler(SamplerKind kind, uint64_t seed, const BlueNoiseTexture& texture)
    : kind_(kind), seed_(seed), texture_(&texture) {
  if (texture.Channels() < 2) throw std::invalid_argument("ScreenSampler: the blue-noise texture needs 2 channels");
}

Vec2f ScreenSampler::Get2D(int x, int y, uint32_t stream, uint32_t sample, uint32_t dimension) const {
  switch (kind_) {
    case SamplerKind::White: {
      const uint64_t bits = WhiteBits(seed_, x, y, stream, sample, dimension);
      return {BitsToUnitFloat(uint32_t(bits)), BitsToUnitFloat(uint32_t(bits >> 32))};
    }
    case SamplerKind::Sobol: return PixelSampler::Sample2D(HashKey(seed_, PixelKey(x, y), stream), sample, dimension);
    case SamplerKind::BlueNoise: break;
  }
  // One Owen-scrambled point for all pixels, XORed with the pixel's blue-noise shift.
  const BlueNoiseMask mask = MaskFor(seed_, stream, dimension, texture_->Channels());
  const Point2u p = ScrambledSobol2D(mask.scrambleKey, sample);
  const int tx = x + mask.offsetX, ty = y + mask.offsetY;
  const int channelY = mask.channel + 1 == texture_->Channels() ? 0 : mask.channel + 1;
  return {BitsToUnitFloat(p.x ^ texture_->FixedPointValue(tx, ty, mask.channel)),
          BitsToUnitFloat(p.y ^ texture_->FixedPointValue(tx, ty, channelY))};
}

float ScreenSampler::Get1D(int x, int y, uint32_t stream, uint32_t sample, uint32_t dimension) const {
  switch (kind_) {
    case SamplerKind::White: return BitsToUnitFloat(uint32_t(WhiteBits(seed_, x, y, stream, sample, dimension)));
    case SamplerKind::Sobol: return PixelSampler::Sample1D(HashKey(seed_, PixelKey(x, y), stream), sample, dimension);
    case SamplerKind::BlueNoise: break;
  }
  const BlueNoiseMask mask = MaskFor(seed_, stream, dimension, texture_->Channels());
  const uint32_t px = ScrambledSobolX(mask.scrambleKey, ShuffledSobolIndex(mask.scrambleKey, sample));
  return BitsToUnitFloat(px ^ texture_->FixedPointValue(x + mask.offsetX, y + mask.offsetY, mask.channel));
}

void ScreenSampler::Get2D(const int* x, const int* y, size_t n, uint32_t stream, uint32_t sample, uint32_t dimension,
                          float* outX, float* outY) const {
  if (kind_ != SamplerKind::BlueNoise) {
    for (size_t i = 0; i < n; ++i) {
      const Vec2f u = Get2D(x[i], y[i], stream, sample, dimension);
      outX[i] = u.x;
      outY[i] = u.y;
    }
    return;
  }
  const BlueNoiseMask mask = MaskFor(seed_, stream, dimension, texture_->Channels());
  const Point2u p = ScrambledSobol2D(mask.scrambleKey, sample);
  const int channelY = mask.channel + 1 == texture_->Channels() ? 0 : mask.channel + 1;
  for (size_t i = 0; i < n; ++i) {
    const int tx = x[i] + mask.offsetX, ty = y[i] + mask.offsetY;
    outX[i] = BitsToUnitFloat(p.x ^ texture_->FixedPointValue(tx, ty, mask.channel));
    outY[i] = BitsToUnitFloat(p.y ^ texture_->FixedPointValue(tx, ty, channelY));
  }
}

void ScreenSampler::Get1D(const int* x, const int* y, size_t n, uint32_t stream, uint32_t sample, uint32_t dimension,
                          float* out) const {
  if (kind_ != SamplerKind::BlueNoise) {
    for (size_t i = 0; i < n; ++i) out[i] = Get1D(x[i], y[i], stream, sample, dimension);
    return;
  }
  const BlueNoiseMask mask = MaskFor(seed_, stream, dimension, texture_->Channels());
  const uint32_t px = ScrambledSobolX(mask.scrambleKey, ShuffledSobolIndex(mask.scrambleKey, sample));
  for (size_t i = 0; i < n; ++i)
    out[i] = BitsToUnitFloat(px ^ texture_->FixedPointValue(x[i] + mask.offsetX, y[i] + mask.offsetY, mask.channel));
}

}  // namespace penumbra
