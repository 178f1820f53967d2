// PENUMBRA_ISA (docs/simd.md): the CLI renders on each instruction set this CPU runs, gives
// the same image on every SIMD one and, with the scalar reference, the same within the
// kernels' rounding; an unknown or unavailable ISA falls back with a warning.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include "../support/cli_fixture.h"
#include "penumbra/image/image_io.h"
#include "penumbra/util/simd_isa.h"

namespace penumbra {
namespace {

class IsaCliTest : public test::CliFixture {
 protected:
  IsaCliTest() : CliFixture("penumbra_isa") {}
  void TearDown() override {
    unsetenv("PENUMBRA_ISA");
    CliFixture::TearDown();
  }
  // Renders the two-light scene (ratio, no denoiser: the raw estimate) with PENUMBRA_ISA=isa.
  Image Render(const std::string& isa) {
    setenv("PENUMBRA_ISA", isa.c_str(), 1);
    const std::string scene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf";
    const std::string out = isa + ".exr";
    const test::CliResult r = Run({"render", scene, "-m", "ratio", "-r", "48x32", "--no-denoise", "-o", out, "-q"});
    EXPECT_EQ(r.status, 0) << isa << ": " << r.err;
    return ReadExr((work() / out).string());
  }
};

TEST_F(IsaCliTest, SameImageOnEverySimdIsaAndCloseToScalar) {
  const Image scalar = Render("scalar");
  std::optional<Image> first;
  for (SimdIsa isa : SupportedSimdIsas()) {
    if (isa == SimdIsa::Scalar) continue;
    const Image image = Render(SimdIsaName(isa));
    ASSERT_EQ(image.PixelCount(), scalar.PixelCount());
    size_t far = 0;
    for (size_t i = 0; i < image.PixelCount() * 3; ++i)
      far += std::abs(image.Data()[i] - scalar.Data()[i]) > 1e-4f + 1e-3f * std::abs(scalar.Data()[i]);
    EXPECT_LE(far, image.PixelCount() * 3 / 1000) << SimdIsaName(isa) << " against scalar";
    if (!first) {
      first = image;
      continue;
    }
    for (size_t i = 0; i < image.PixelCount() * 3; ++i)
      ASSERT_EQ(image.Data()[i], first->Data()[i]) << SimdIsaName(isa) << " value " << i;
  }
}

TEST_F(IsaCliTest, BenchReportsTheIsaAndUnknownOnesFallBack) {
  const std::string scene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf";
  auto bench = [&](const std::string& isa) {
    setenv("PENUMBRA_ISA", isa.c_str(), 1);
    const test::CliResult r =
        Run({"bench", scene, "-r", "16x16", "--repeats", "1", "--warmup", "0", "--json", "bench.json", "-q"});
    EXPECT_EQ(r.status, 0) << r.err;
    return std::pair{nlohmann::json::parse(test::ReadAll(work() / "bench.json"))["isa"].get<std::string>(), r.err};
  };
  EXPECT_EQ(bench("scalar").first, "scalar");
  EXPECT_EQ(bench("sse4").first, IsSimdIsaSupported(SimdIsa::Sse4) ? "sse4" : SimdIsaName(SupportedSimdIsas().back()));
  const auto [isa, err] = bench("neon");
  EXPECT_EQ(isa, SimdIsaName(SupportedSimdIsas().back()));
  EXPECT_NE(err.find("PENUMBRA_ISA='neon'"), std::string::npos) << err;
}

}  // namespace
}  // namespace penumbra
