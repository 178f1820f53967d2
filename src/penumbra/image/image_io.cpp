#include "penumbra/image/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfThreading.h>
#include <ImfTileDescriptionAttribute.h>
#include <ImfVersion.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "penumbra/image/srgb.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"
#include "penumbra/util/output_file.h"
#include "penumbra/util/path.h"

namespace penumbra {

namespace {

// OpenEXR compresses and decompresses its line blocks on its own thread pool, which is empty
// by default: ZIP then takes ~18 ms for a 256x256 RGB float image on one core, ~12 ms on two.
void UseExrThreads() {
  static std::once_flag once;
  std::call_once(once, [] { Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency()))); });
}

// Images beyond this are refused rather than allocated (as big as the largest render).
constexpr uint64_t MaxImagePixels = uint64_t(16384) * 16384;

std::string TooManyPixels(int64_t w, int64_t h) {
  return "is " + std::to_string(w) + "x" + std::to_string(h) + " pixels, more than the 16384x16384 penumbra reads";
}

// An EXR file assembled in memory, so that every byte goes through OutputFile::Write,
// which reports a full disk: OpenEXR's own file stream loses the error of its final flush
// (a 0-byte file and no exception).
class MemoryOStream : public Imf::OStream {
 public:
  // 'expected': the bytes the file will likely take (reserved up front: no regrowth).
  explicit MemoryOStream(size_t expected) : Imf::OStream("memory") { bytes_.reserve(expected); }
  void write(const char c[], int n) override {
    if (position_ + size_t(n) > bytes_.size()) bytes_.resize(position_ + size_t(n));
    std::copy(c, c + n, bytes_.begin() + std::ptrdiff_t(position_));
    position_ += size_t(n);
  }
  uint64_t tellp() override { return position_; }
  void seekp(uint64_t pos) override { position_ = size_t(pos); }
  const PixelVector<char>& Bytes() const { return bytes_; }

 private:
  PixelVector<char> bytes_;
  size_t position_ = 0;
};

const char* ChannelSuffix(int channels, int c, bool vector) {
  static const char* rgb[] = {"R", "G", "B", "A"};
  static const char* xyz[] = {"X", "Y", "Z", "W"};
  if (channels == 1) return "Z";
  return vector ? xyz[c % 4] : rgb[c % 4];
}

// What one EXR compression method allows (OpenEXR's "Technical Introduction" and file
// layout): the scan lines in one chunk, and the most raw sample bytes one byte of the file
// can decode to. The ratios are upper bounds, so that no valid file is refused:
// deflate (zlib, RFC 1951) gives at most 1032:1 (a 258-byte match in at least 2 bits).
struct ExrCompressionLimits {
  int linesPerChunk;
  uint64_t maxRatio;
};

ExrCompressionLimits CompressionLimits(Imf::Compression compression) {
  switch (compression) {
    case Imf::NO_COMPRESSION: return {1, 1};
    case Imf::RLE_COMPRESSION: return {1, 64};     // a run of at most 127 bytes in 2
    case Imf::ZIPS_COMPRESSION: return {1, 1032};  // deflate
    case Imf::ZIP_COMPRESSION: return {16, 1032};
    // Huffman coding: a run of at most 256 16-bit values in at least 10 bits, about 410:1
    // (deflate's bound, the larger, is used).
    case Imf::PIZ_COMPRESSION: return {32, 1032};
    case Imf::PXR24_COMPRESSION: return {16, 1376};  // float samples cut to 3 bytes, then deflate
    case Imf::B44_COMPRESSION:
    case Imf::B44A_COMPRESSION:
      return {32, 11};  // a flat 4x4 block of halves (32 bytes) in 3
    // DWA: lossy DCT (an 8x8 block of 128 bytes becomes a DC value and an end-of-block code,
    // 4 bytes) or, for other channels, RLE (64:1), either then deflated: at most 64 x 1032.
    case Imf::DWAA_COMPRESSION: return {32, 66048};
    case Imf::DWAB_COMPRESSION: return {256, 66048};
    default: return {1, 66048};  // unknown: OpenEXR refuses it once it opens the file
  }
}

// The bytes of the raw samples of every channel in the data window (half 2 bytes, float and
// uint 4; a subsampled channel has w / xSampling x h / ySampling samples, rounded down).
uint64_t RawSampleBytes(const Imf::Header& header, uint64_t w, uint64_t h) {
  uint64_t bytes = 0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::Channel& c = it.channel();
    const uint64_t size = c.type == Imf::HALF ? 2 : 4;
    bytes += w / uint64_t(std::max(c.xSampling, 1)) * (h / uint64_t(std::max(c.ySampling, 1))) * size;
  }
  return bytes;
}

// Throws InputError unless the header's data window can be read from a file of
// 'fileBytes': w x h within MaxImagePixels, its raw samples within the file's bytes times
// the compression's ratio, and its chunks (each with an 8-byte entry in the offset table)
// within the file. Checked before Imf::InputFile, which allocates the offset table and
// chunk buffers from the header, and before the image is allocated.
void CheckExrHeader(const std::string& path, const Imf::Header& header, uint64_t fileBytes) {
  const Imath::Box2i dw = header.dataWindow();
  const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
  if (w < 1 || h < 1) throw InputError(path, "has an empty data window");
  if (uint64_t(w) > MaxImagePixels / uint64_t(h)) throw InputError(path, TooManyPixels(w, h));
  const ExrCompressionLimits limits = CompressionLimits(header.compression());
  const auto declares = [&](const std::string& what) {
    return "declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels" + what + ", more than its " +
           std::to_string(fileBytes) + " bytes can hold";
  };
  if (RawSampleBytes(header, uint64_t(w), uint64_t(h)) > fileBytes * limits.maxRatio)
    throw InputError(path, declares(""));
  uint64_t chunks = (uint64_t(h) + limits.linesPerChunk - 1) / limits.linesPerChunk;
  if (header.hasTileDescription()) {
    const Imf::TileDescription& tiles = header.tileDescription();
    const uint64_t tx = std::max(tiles.xSize, 1u), ty = std::max(tiles.ySize, 1u);
    chunks = ((uint64_t(w) + tx - 1) / tx) * ((uint64_t(h) + ty - 1) / ty);
  }
  if (chunks > fileBytes / 8) throw InputError(path, declares(" in " + std::to_string(chunks) + " chunks"));
}

// The header of an EXR file (of its first part), read as Imf::InputFile reads it.
Imf::Header ReadExrHeader(Imf::IStream& in) {
  char start[8];
  in.read(start, 8);
  if (!Imf::isImfMagic(start)) throw InputError(in.fileName(), "not an OpenEXR file");
  int version = 0;
  for (int i = 0; i < 4; ++i) version |= int(static_cast<unsigned char>(start[4 + i])) << (8 * i);
  Imf::Header header;
  header.readFrom(in, version);
  return header;
}

}  // namespace

bool IsSupportedImageExtension(const std::string& path) {
  const std::string ext = LowercaseExtension(path);
  return ext == ".exr" || ext == ".png";
}

namespace {

// The EXR file of 'layers' into file's temporary (the caller commits it).
void WriteExrInto(OutputFile& file, const std::vector<ImageLayer>& layers) {
  const std::string& path = file.Path();
  if (layers.empty() || !layers[0].image) throw InputError(path, "no image to write");
  const int w = layers[0].image->Width(), h = layers[0].image->Height();
  try {
    Imf::Header header(w, h);
    Imf::FrameBuffer frame;
    for (const ImageLayer& layer : layers) {
      const Image& img = *layer.image;
      if (img.Width() != w || img.Height() != h) throw InputError(path, "layers differ in size");
      for (int c = 0; c < img.Channels(); ++c) {
        std::string name = ChannelSuffix(img.Channels(), c, layer.vector);
        if (!layer.name.empty()) name = layer.name + "." + name;
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        frame.insert(name, Imf::Slice(Imf::FLOAT, (char*)(img.Data() + c), sizeof(float) * img.Channels(),
                                      sizeof(float) * img.Channels() * w));
      }
    }
    header.compression() = Imf::ZIP_COMPRESSION;
    size_t samples = 0;  // ZIP rarely grows float data: the raw size and a header's worth
    for (const ImageLayer& layer : layers) samples += layer.image->PixelCount() * size_t(layer.image->Channels());
    MemoryOStream stream(samples * sizeof(float) + 65536);
    {
      UseExrThreads();
      Imf::OutputFile out(stream, header);
      out.setFrameBuffer(frame);
      out.writePixels(h);
    }
    file.Write(stream.Bytes().data(), stream.Bytes().size());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot write EXR: ") + e.what());
  }
}

// The PNG file of 'image' into file's temporary (the caller commits it).
void WritePngInto(OutputFile& file, const Image& image, const PngOptions& options) {
  const std::string& path = file.Path();
  const int w = image.Width(), h = image.Height();
  std::vector<uint8_t> rows(size_t(w) * h * 3);
  const float scale = std::exp2(options.exposure);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3f v = image.Rgb(x, y) * scale;
      for (int c = 0; c < 3; ++c) {
        float lin = v[c];
        if (!std::isfinite(lin)) lin = 0;
        const float s = LinearToSrgb(Clamp(lin, 0, 1));
        rows[(size_t(y) * w + x) * 3 + c] = uint8_t(std::lround(s * 255));
      }
    }
  FILE* fp = std::fopen(file.TempPath().c_str(), "wb");
  if (!fp) throw InputError(path, "cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw InputError(path, "cannot write PNG");
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, &rows[size_t(y) * w * 3]);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(fp) != 0) throw InputError(path, "cannot write PNG");
}

// The file of 'output' by its extension into file's temporary (the caller commits it).
void WriteImageInto(OutputFile& file, const ImageOutput& output) {
  const std::string ext = LowercaseExtension(output.path);
  if (ext == ".exr") WriteExrInto(file, output.layers);
  else if (ext == ".png") WritePngInto(file, *output.layers.at(0).image, output.png);
}

// Throws unless WriteImage knows the extension of 'path'.
void CheckImageExtension(const std::string& path) {
  if (!IsSupportedImageExtension(path))
    throw InputError(path, "unknown image format '" + LowercaseExtension(path) + "' (expected .exr or .png)");
}

}  // namespace

void WriteExr(const std::string& path, const std::vector<ImageLayer>& layers) {
  OutputFile file(path);
  WriteExrInto(file, layers);
  file.Commit();
}

void WritePng(const std::string& path, const Image& image, const PngOptions& options) {
  OutputFile file(path);
  WritePngInto(file, image, options);
  file.Commit();
}

void WriteImage(const std::string& path, const std::vector<ImageLayer>& layers, const PngOptions& options) {
  WriteImages({{path, layers, options}});
}

void WriteImages(const std::vector<ImageOutput>& outputs) {
  for (const ImageOutput& output : outputs) CheckImageExtension(output.path);
  std::vector<std::unique_ptr<OutputFile>> files;
  std::vector<OutputFile*> pointers;
  for (const ImageOutput& output : outputs) {
    files.push_back(std::make_unique<OutputFile>(output.path));
    pointers.push_back(files.back().get());
    WriteImageInto(*files.back(), output);
  }
  CommitAll(pointers);
}

Image ReadExr(const std::string& path) {
  const uint64_t fileBytes = CheckInputFile(path);  // OpenEXR opens it by name: not a FIFO, not over the size cap
  try {
    Imf::StdIFStream stream(path.c_str());
    CheckExrHeader(path, ReadExrHeader(stream), fileBytes);
    stream.seekg(0);
    UseExrThreads();
    Imf::InputFile in(stream);
    const Imath::Box2i dw = in.header().dataWindow();
    const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
    Image img(int(w), int(h), 3);
    // The RGB channels: unprefixed, else the first layer with all three (Blender writes
    // "ViewLayer.Combined.R"), else a luminance channel Y.
    const Imf::ChannelList& channels = in.header().channels();
    std::string prefix;
    bool hasRgb = channels.findChannel("R") && channels.findChannel("G") && channels.findChannel("B");
    for (auto it = channels.begin(); !hasRgb && it != channels.end(); ++it) {
      const std::string name = it.name();
      if (name.size() < 2 || name.compare(name.size() - 2, 2, ".R") != 0) continue;
      const std::string p = name.substr(0, name.size() - 1);
      if (channels.findChannel(p + "G") && channels.findChannel(p + "B")) {
        prefix = p;
        hasRgb = true;
      }
    }
    if (!hasRgb && !channels.findChannel("Y")) throw InputError(path, "has no RGB or Y channels");
    Imf::FrameBuffer frame;
    char* base = (char*)(img.Data() - (size_t(dw.min.y) * w + dw.min.x) * 3);
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      const std::string name = hasRgb ? prefix + names[c] : "Y";
      frame.insert(name, Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(float) * 3, sizeof(float) * 3 * w));
      if (!hasRgb) break;
    }
    in.setFrameBuffer(frame);
    in.readPixels(dw.min.y, dw.max.y);
    if (!hasRgb)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.SetRgb(x, y, Vec3f(img.At(x, y, 0)));
    return img;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read EXR: ") + e.what());
  }
}

}  // namespace penumbra

namespace penumbra {

namespace {

// libpng reports errors through a callback that must not return: keep the message and
// jump back to the setjmp in ReadPng.
struct PngReadState {
  std::string message;
};

void PngError(png_structp png, png_const_charp message) {
  if (auto* state = static_cast<PngReadState*>(png_get_error_ptr(png))) state->message = message;
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}  // ancillary-chunk complaints: not our business

}  // namespace

Image ReadPng(const std::string& path) {
  FILE* fp = nullptr;
  uint64_t fileBytes = 0;
  {
    InputFile file(path);
    fileBytes = file.Size();
    fp = ::fdopen(file.Descriptor(), "rb");
    if (!fp) throw InputError(path, "cannot open for reading");
    file.Release();
  }
  png_byte signature[8] = {};
  if (std::fread(signature, 1, 8, fp) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::fclose(fp);
    throw InputError(path, "not a PNG file");
  }
  PngReadState state;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, PngError, PngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  // Declared before setjmp, so that a jump back leaves them destructible.
  std::vector<uint8_t> pixels;
  std::vector<png_bytep> rows;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    throw InputError(path,
                     "cannot read PNG: " + (state.message.empty() ? std::string("out of memory") : state.message));
  }
  png_init_io(png, fp);
  png_set_sig_bytes(png, 8);
  // The ancillary chunks libpng reads whole into a buffer of their declared length (up to
  // 2 GiB, allocated before reading: fuzz_png's finding, 131 bytes with a zTXt chunk of
  // 1.6 GB) are text and metadata penumbra does not use: skipped unread, as unknown ones are.
  static const png_byte SkippedChunks[] = "tEXt\0zTXt\0iTXt\0iCCP\0sPLT\0eXIf\0pCAL\0sCAL";
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, SkippedChunks, int(sizeof SkippedChunks / 5));
  png_read_info(png, info);
  // A header can declare any size: before allocating, the pixels must fit in the file. Its
  // image data, one filter byte and w samples per row (PNG sec. 7), is deflated, and deflate
  // compresses at most 1032:1 (RFC 1951: a 258-byte match costs at least 2 bits).
  {
    const uint64_t w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const uint64_t bits = uint64_t(png_get_bit_depth(png, info)) * png_get_channels(png, info);
    const uint64_t stored = h * (1 + (w * bits + 7) / 8);
    if (stored > 1032 * fileBytes + 4096) {
      png_destroy_read_struct(&png, &info, nullptr);
      std::fclose(fp);
      throw InputError(path, "declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels, more than its " +
                                 std::to_string(fileBytes) + " bytes can hold");
    }
  }

  // Normalise every colour type to 8- or 16-bit RGB, big-endian samples.
  const png_byte colorType = png_get_color_type(png, info);
  if (colorType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colorType == PNG_COLOR_TYPE_GRAY || colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (png_get_bit_depth(png, info) < 8) png_set_expand(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);

  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  if (uint64_t(w) * uint64_t(h) > MaxImagePixels) {
    png_destroy_read_struct(&png, &info, nullptr);
    std::fclose(fp);
    throw InputError(path, TooManyPixels(w, h));
  }
  const int bitDepth = png_get_bit_depth(png, info);
  const size_t rowBytes = png_get_rowbytes(png, info);
  pixels.resize(rowBytes * h);
  rows.resize(h);
  for (int y = 0; y < h; ++y) rows[y] = pixels.data() + rowBytes * y;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(fp);

  // Decode sRGB to linear (a table for 8-bit files).
  Image img(w, h, 3);
  float table[256];
  for (int i = 0; i < 256; ++i) table[i] = SrgbToLinear(i / 255.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const size_t i = size_t(x) * 3 + c;
        img.At(x, y, c) =
            bitDepth == 16 ? SrgbToLinear((rows[y][2 * i] << 8 | rows[y][2 * i + 1]) / 65535.0f) : table[rows[y][i]];
      }
  return img;
}

Image ReadImage(const std::string& path) {
  const std::string ext = LowercaseExtension(path);
  if (ext == ".exr") return ReadExr(path);
  if (ext == ".png") return ReadPng(path);
  if (!std::filesystem::exists(path)) throw InputError(path, "no such file");
  throw InputError(path, "unknown image format '" + ext + "' (expected .exr or .png)");
}

}  // namespace penumbra
