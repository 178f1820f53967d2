#include "penumbra/image/error_image.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "penumbra/image/srgb.h"

namespace penumbra {

namespace {

// Entries 0, 16, 32, ..., 240 and 255 of matplotlib's 256-entry magma table.
constexpr std::array<Vec3f, 17> MagmaSamples = {{
    {0.001462f, 0.000466f, 0.013866f},
    {0.039608f, 0.031090f, 0.133515f},
    {0.113094f, 0.065492f, 0.276784f},
    {0.211718f, 0.061992f, 0.418647f},
    {0.316654f, 0.071690f, 0.485380f},
    {0.414709f, 0.110431f, 0.504662f},
    {0.512831f, 0.148179f, 0.507648f},
    {0.613617f, 0.181811f, 0.498536f},
    {0.716387f, 0.214982f, 0.475290f},
    {0.816914f, 0.255895f, 0.436461f},
    {0.904281f, 0.319610f, 0.388137f},
    {0.960949f, 0.418323f, 0.359630f},
    {0.986700f, 0.535582f, 0.382210f},
    {0.996096f, 0.653659f, 0.446213f},
    {0.996898f, 0.769591f, 0.534892f},
    {0.992440f, 0.884330f, 0.640099f},
    {0.987053f, 0.991438f, 0.749504f},
}};

// A 3x5 pixel font: five rows of three bits, most significant bit on the left.
struct Glyph {
  char c;
  std::array<uint8_t, 5> rows;
};
constexpr Glyph FontGlyphs[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 3, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 2, 2}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}},
    {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}}, {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}},
    {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}}, {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}},
    {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}}, {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}},
    {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}}, {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}},
    {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}}, {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}},
    {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}}, {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}},
    {'.', {0, 0, 0, 0, 2}}, {',', {0, 0, 0, 2, 4}}, {':', {0, 2, 0, 2, 0}}, {'(', {1, 2, 2, 2, 1}},
    {')', {4, 2, 2, 2, 4}}, {'-', {0, 0, 7, 0, 0}}, {'=', {0, 7, 0, 7, 0}}, {'/', {1, 1, 2, 4, 4}},
    {' ', {0, 0, 0, 0, 0}},
};

const Glyph* FindGlyph(char c) {
  c = char(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : FontGlyphs)
    if (g.c == c) return &g;
  return nullptr;
}

// Font scale (pixels per font pixel) for an image 'width' pixels wide.
int FontScale(int width) { return std::clamp(width / 320, 1, 4); }

Vec3f LinearFromDisplay(Vec3f srgb) { return {SrgbToLinear(srgb.x), SrgbToLinear(srgb.y), SrgbToLinear(srgb.z)}; }

void FillRect(Image& image, int x0, int y0, int x1, int y1, Vec3f color) {
  for (int y = std::max(y0, 0); y < std::min(y1, image.Height()); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, image.Width()); ++x) image.SetRgb(x, y, color);
}

// Text with its top-left corner at (x, y); glyphs that would cross the right edge are left out.
int TextWidth(const std::string& text, int scale) { return text.empty() ? 0 : int(text.size()) * 4 * scale - scale; }

void DrawText(Image& image, int x, int y, const std::string& text, int scale, Vec3f color) {
  for (char c : text) {
    if (x + 3 * scale > image.Width()) return;
    if (const Glyph* g = FindGlyph(c))
      for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 3; ++col)
          if (g->rows[row] >> (2 - col) & 1)
            FillRect(image, x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, color);
    x += 4 * scale;
  }
}

}  // namespace

Vec3f Magma(float t) {
  constexpr int last = int(MagmaSamples.size()) - 1;
  const float index = Clamp(std::isfinite(t) ? t : 1.0f, 0, 1) * 255;  // position in the 256-entry table
  const int k = std::min(int(index / 16), last - 1);
  const float lo = 16.0f * k, hi = k + 1 == last ? 255.0f : 16.0f * (k + 1);
  return Lerp((index - lo) / (hi - lo), MagmaSamples[k], MagmaSamples[k + 1]);
}

// Layout, in font-scale units s: 2 gap, 5 caption, 2 gap, 6 bar, 1 tick, 1 gap, 5 labels, 2 gap.
int ErrorImageLegendHeight(int width) { return 24 * FontScale(width); }

Image ErrorImage(const Image& map, const std::string& caption, const PixelMask& mask) {
  if (map.Channels() != 1) throw std::invalid_argument("error images take one-channel maps");
  if (!mask.empty() && mask.size() != map.PixelCount()) throw std::invalid_argument("mask size differs from map size");
  const int w = map.Width(), h = map.Height(), s = FontScale(w);
  Image out(w, h + ErrorImageLegendHeight(w), 3);
  const Vec3f grey = LinearFromDisplay(Vec3f(0.5f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      out.SetRgb(x, y, !mask.empty() && !mask[i] ? grey : LinearFromDisplay(Magma(map.Data()[i])));
    }

  // The legend: a dark strip, caption, colour bar, ticks and labels.
  const Vec3f background = LinearFromDisplay(Vec3f(0.12f)), ink = Vec3f(1);
  FillRect(out, 0, h, w, out.Height(), background);
  const int margin = 2 * s, captionY = h + 2 * s, barY = captionY + 7 * s, labelY = barY + 8 * s;
  DrawText(out, margin, captionY, caption, s, ink);
  const int barX0 = margin, barX1 = std::max(w - margin, barX0 + 1);
  for (int x = barX0; x < barX1; ++x)
    FillRect(out, x, barY, x + 1, barY + 6 * s,
             LinearFromDisplay(Magma(float(x - barX0) / std::max(barX1 - barX0 - 1, 1))));
  const struct {
    float t;
    const char* label;
  } ticks[] = {{0.0f, "0"}, {0.5f, "0.5"}, {1.0f, "1"}};
  for (const auto& tick : ticks) {
    const int x = barX0 + int(std::lround(tick.t * (barX1 - barX0 - 1)));
    FillRect(out, x - s / 2, barY + 6 * s, x - s / 2 + s, barY + 7 * s, ink);
    const int width = TextWidth(tick.label, s);
    const int left = std::clamp(x - width / 2, 0, std::max(w - width, 0));
    DrawText(out, left, labelY, tick.label, s, ink);
  }
  return out;
}

}  // namespace penumbra
