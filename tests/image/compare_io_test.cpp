// Reading PNGs for `penumbra compare`: 8-bit RGB written by WritePng, 16-bit grey with
// alpha written here with libpng, and the errors for files that are not PNGs.

#include <gtest/gtest.h>

#include <png.h>
#include <unistd.h>
#include "../support/test_support.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "penumbra/image/image_io.h"
#include "penumbra/image/srgb.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;

class CompareImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("penumbra_png_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(CompareImageIo, EightBitRoundTripThroughWritePng) {
  Image img(5, 3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) img.SetRgb(x, y, {0.05f * x, 0.3f * y, 0.7f});
  img.SetRgb(4, 2, Vec3f(5));  // clamped to 1 by WritePng
  WritePng(Path("a.png"), img);
  const Image back = ReadImage(Path("a.png"));
  ASSERT_EQ(back.Width(), 5);
  ASSERT_EQ(back.Height(), 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      for (int c = 0; c < 3; ++c) {
        const float written = LinearToSrgb(Clamp(img.At(x, y, c), 0, 1)), read = LinearToSrgb(back.At(x, y, c));
        EXPECT_NEAR(read, written, 0.5f / 255 + 1e-5f) << x << ", " << y << ", " << c;
      }
  EXPECT_FLOAT_EQ(back.At(4, 2, 0), 1.0f);
}

TEST_F(CompareImageIo, SixteenBitGreyWithAlpha) {
  // 2x1 pixels, grey + alpha, 16 bits: grey 0 and 65535 (alpha ignored).
  const std::string path = Path("g16.png");
  FILE* fp = std::fopen(path.c_str(), "wb");
  ASSERT_NE(fp, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, fp);
  png_set_IHDR(png, info, 2, 1, 16, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_byte row[8] = {0x00, 0x00, 0xff, 0xff, 0x80, 0x00, 0x00, 0x10};  // (0, opaque), (0x8000, nearly clear)
  png_write_row(png, row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(fp);
  const Image img = ReadPng(path);
  ASSERT_EQ(img.Width(), 2);
  EXPECT_EQ(img.At(0, 0, 0), 0.0f);
  EXPECT_NEAR(img.At(1, 0, 1), SrgbToLinear(32768.0f / 65535), 1e-6f);
  EXPECT_EQ(img.At(1, 0, 0), img.At(1, 0, 2));
}

// The message of the InputError that reading 'path' throws, or "no error".
std::string ReadError(const std::string& path) {
  try {
    ReadImage(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(CompareImageIo, ErrorsNameTheFile) {
  const auto message = ReadError;
  EXPECT_EQ(message(Path("missing.png")), Path("missing.png") + ": no such file");
  EXPECT_EQ(message(Path("missing.exr")), Path("missing.exr") + ": no such file");
  std::ofstream(Path("text.png")) << "hello, not a picture";
  EXPECT_EQ(message(Path("text.png")), Path("text.png") + ": not a PNG file");
  // A valid signature and then nothing.
  std::ofstream(Path("cut.png"), std::ios::binary) << std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
  EXPECT_NE(message(Path("cut.png")).find("cannot read PNG"), std::string::npos) << message(Path("cut.png"));
  std::ofstream(Path("x.jpg")) << "x";
  EXPECT_NE(message(Path("x.jpg")).find("unknown image format '.jpg'"), std::string::npos);
  // 69 bytes that declare 16000x16000 RGB (768 MB): refused before anything is allocated (the
  // fuzz target's finding, docs/fuzzing.md), with the sizes named.
  const std::string huge = test::DataPath("broken/huge_dimensions.png");
  EXPECT_EQ(message(huge), huge + ": declares 16000x16000 pixels, more than its 69 bytes can hold");
  // 131 bytes, a 4x1 image with a zTXt chunk that declares 1.6 GB, which libpng would allocate
  // before finding the file ends were the chunk not skipped (fuzz_png's finding under
  // fuzz/run.sh 30).
  const std::string chunk = test::DataPath("broken/huge_chunk.png");
  EXPECT_EQ(message(chunk).rfind(chunk + ": cannot read PNG: ", 0), 0u) << message(chunk);
}

// EXR headers without pixels (tests/data/make_test_scenes.py): refused before OpenEXR or
// ReadExr allocates anything for them, with the sizes named.
TEST_F(CompareImageIo, ExrHeadersThatCannotFitInTheFileAreRefused) {
  // 16000x16000 half RGB, ZIP: 1.5 GB of samples in 8313 bytes (deflate packs at most
  // 1032:1). Its offset table is whole, so OpenEXR opens it: without the check ReadExr would
  // allocate the 3 GB image here, and OpenEXR then find no pixels.
  const std::string huge = test::DataPath("broken/huge_dimensions.exr");
  EXPECT_EQ(ReadError(huge), huge + ": declares 16000x16000 pixels, more than its 8313 bytes can hold");
  // 2^32 x 2^32: its pixel count is 2^64, 0 in 64-bit arithmetic.
  const std::string overflow = test::DataPath("broken/overflow_dimensions.exr");
  EXPECT_EQ(ReadError(overflow),
            overflow + ": is 4294967296x4294967296 pixels, more than the 16384x16384 penumbra reads");
}

// The compression ratios ReadExr assumes are upper bounds: an image of zeros, which every
// method packs as tightly as it can, still reads with each of them.
TEST_F(CompareImageIo, ConstantExrReadsWithEveryCompression) {
  const int w = 2048, h = 512;
  const std::vector<half> zeros(size_t(w) * h, half(0.0f));
  for (const Imf::Compression compression :
       {Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION, Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION,
        Imf::PXR24_COMPRESSION, Imf::B44_COMPRESSION, Imf::B44A_COMPRESSION, Imf::DWAA_COMPRESSION,
        Imf::DWAB_COMPRESSION}) {
    const std::string path = Path("zeros" + std::to_string(int(compression)) + ".exr");
    {
      Imf::Header header(w, h);
      header.compression() = compression;
      Imf::FrameBuffer frame;
      for (const char* c : {"R", "G", "B"}) {
        header.channels().insert(c, Imf::Channel(Imf::HALF));
        frame.insert(c, Imf::Slice(Imf::HALF, (char*)zeros.data(), sizeof(half), sizeof(half) * w));
      }
      Imf::OutputFile out(path.c_str(), header);
      out.setFrameBuffer(frame);
      out.writePixels(h);
    }
    const double ratio = double(w) * h * 6 / double(fs::file_size(path));
    try {
      const Image img = ReadExr(path);
      EXPECT_EQ(img.Width(), w);
      EXPECT_EQ(img.At(w - 1, h - 1, 2), 0.0f);
    } catch (const InputError& e) {
      ADD_FAILURE() << "compression " << int(compression) << " (" << ratio << ":1): " << e.what();
    }
  }
}

}  // namespace
}  // namespace penumbra
