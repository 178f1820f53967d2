#pragma once
// Image files. Writes go to a temporary file that is renamed into place, so a failed
// write never leaves a half-written image behind.
//   .exr: linear float (half-float nothing: full 32-bit), extra layers as channels
//   .png: 8-bit sRGB of exposure-scaled, clamped linear values (docs/images.md)

#include <string>
#include <vector>

#include "penumbra/image/image.h"

namespace penumbra {

struct PngOptions {
  float exposure = 0;  // stops: value * 2^exposure before clamping to [0, 1]
};

void WriteExr(const std::string& path, const std::vector<ImageLayer>& layers);
void WritePng(const std::string& path, const Image& image, const PngOptions& options = {});
// By extension (.exr or .png); layers other than the first are dropped for PNG.
void WriteImage(const std::string& path, const std::vector<ImageLayer>& layers, const PngOptions& options = {});
// One file of a set that WriteImages writes together.
struct ImageOutput {
  std::string path;
  std::vector<ImageLayer> layers;
  PngOptions png;
};
// Writes every file as WriteImage does, all or none (an image and its AOV side files):
// each goes to its temporary first, and only when all are written are they renamed into
// place (output_file.h, CommitAll). A failure anywhere leaves none of them written and
// none of the files they would replace changed.
void WriteImages(const std::vector<ImageOutput>& outputs);
// Reads the RGB (or Y) channels of an EXR file.
Image ReadExr(const std::string& path);
// Reads an 8- or 16-bit PNG as linear RGB: palette and grey images are expanded, alpha
// is ignored, and every value is decoded with the sRGB transfer function (whatever gAMA
// or iCCP chunk the file has: penumbra writes sRGB, and so do nearly all tools).
Image ReadPng(const std::string& path);
// By extension: .exr (ReadExr) or .png (ReadPng).
Image ReadImage(const std::string& path);
// Whether the extension of 'path' is one WriteImage knows.
bool IsSupportedImageExtension(const std::string& path);

}  // namespace penumbra
