// The command-line renderer on broken scenes and impossible options: a non-zero exit, one
// "penumbra: error:" line (or CLI11's own message for option errors) that names the
// problem, and no output file. Plus a tiny render that writes a .png and an .exr.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <nlohmann/json.hpp>
#include "../support/cli_fixture.h"
#include "../support/test_support.h"

#include "penumbra/image/image_io.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::DataPath;
using test::ReadAll;

class CliTest : public test::CliFixture {
 protected:
  CliTest() : CliFixture("penumbra_cli") {}
};

const std::string kScene = DataPath("scenes/hierarchy.gltf");  // one camera

// ------------------------------------------------------------------------------ broken scenes

TEST_F(CliTest, TruncatedGltf) {
  const std::string scene = DataPath("broken/truncated.gltf");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "not a valid glTF file"});
}

TEST_F(CliTest, TruncatedGlb) {
  const std::string scene = DataPath("broken/truncated.glb");
  ExpectPenumbraError({"render", scene, "-o", "out.exr"}, {scene, "truncated"});
}

TEST_F(CliTest, MissingMeshInJsonScene) {
  const std::string scene = DataPath("broken/missing_mesh.json");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "no_such_mesh.gltf", "no such file"});
}

TEST_F(CliTest, SelfReferencingJsonSceneDoesNotCrash) {
  const std::string scene = DataPath("broken/self_reference.JSON");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "not another JSON scene"});
}

TEST_F(CliTest, ObjQuadWithBadIndex) {
  const std::string scene = DataPath("broken/bad_quad_face.obj");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "vertex index out of range"});
}

TEST_F(CliTest, NegativeRadiance) {
  const std::string scene = DataPath("broken/negative_radiance.json");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "lights[0]", "non-negative"});
}

TEST_F(CliTest, UnknownSceneFormat) {
  const std::string scene = DataPath("broken/scene.fbx");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "unknown scene format"});
}

TEST_F(CliTest, MissingSceneFile) {
  const std::string scene = DataPath("broken/no_such_scene.gltf");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "no such file"});
}

TEST_F(CliTest, EmptyObj) {
  const std::string scene = DataPath("broken/empty.obj");
  ExpectPenumbraError({"render", scene, "-o", "out.png"}, {scene, "no triangles"});
}

// ------------------------------------------------------------------------------ impossible options

TEST_F(CliTest, ZeroSpp) { ExpectUsageError({"render", kScene, "-o", "out.png", "--spp", "0"}, {"--spp", "0"}); }

TEST_F(CliTest, EdgeSamplesOutOfRangeOrOnTheWrongMethod) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--edge-samples", "-1"}, {"--edge-samples"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--edge-samples", "2000"}, {"--edge-samples"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "reference", "--edge-samples", "4"}, {"--edge-samples"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--frames", "2", "--edge-samples", "4"},
                   {"--edge-samples", "--frames"});
}

TEST_F(CliTest, RayBudgetWithSppOrOnTheWrongMethod) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--ray-budget", "0"}, {"--ray-budget"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--ray-budget", "4", "--spp", "2"},
                   {"--ray-budget", "--spp"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "reference", "--ray-budget", "4"}, {"--ray-budget"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "hard-shadow", "--ray-budget", "4"}, {"hard-shadow"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--light-ratio", "per-light", "--ray-budget",
                    "4"},
                   {"per-light"});
}

TEST_F(CliTest, LightSelectionOptionsBelongToTheReference) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--light-selection", "power"},
                   {"--light-selection"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--lobe-selection", "albedo"},
                   {"--lobe-selection"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-selection", "tree"}, {"--light-selection"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-selection", "power", "--light-floor", "0.2"},
                   {"--light-floor"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-selection", "power", "--lobe-selection", "analytic"},
                   {"--lobe-selection"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-floor", "0"}, {"--light-floor"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-floor", "1.5"}, {"--light-floor"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-floor", "nan"}, {"--light-floor"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "-m", "ratio", "--exact-lights", "8"}, {"--exact-lights"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--light-selection", "power", "--exact-lights", "8"},
                   {"--exact-lights"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--exact-lights", "0"}, {"--exact-lights"});
  ExpectUsageError({"render", kScene, "-o", "out.png", "--exact-lights", "1e3"}, {"--exact-lights"});
}

TEST_F(CliTest, ZeroWidthResolution) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "--resolution", "0x10"}, {"--resolution", "between 1x1"});
}

TEST_F(CliTest, MalformedResolution) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "--resolution", "abc"}, {"--resolution", "'abc'"});
}

TEST_F(CliTest, JpegOutput) {
  ExpectUsageError({"render", kScene, "-o", "x.jpg", "-r", "4x4", "--spp", "1"}, {"--output", ".exr or .png", "x.jpg"});
}

TEST_F(CliTest, CameraIndexOutOfRange) {
  ExpectPenumbraError({"render", kScene, "-o", "out.png", "-r", "4x4", "--spp", "1", "--camera", "7"},
                      {kScene, "camera 7 does not exist", "has 1"});
}

TEST_F(CliTest, NegativeCamera) {
  ExpectUsageError({"render", kScene, "-o", "out.png", "--camera", "-1"}, {"--camera"});
}

TEST_F(CliTest, OutputIntoMissingFolder) {
  ExpectPenumbraError({"render", kScene, "-o", "no_such_folder/out.png", "-r", "4x4", "--spp", "1"},
                      {"no_such_folder/out.png", "output folder does not exist"});
}

TEST_F(CliTest, StatsIntoMissingFolder) {
  // Checked before rendering: the image must not be written either.
  ExpectPenumbraError({"render", kScene, "-o", "out.png", "-r", "4x4", "--spp", "1", "--stats", "nowhere/stats.json"},
                      {"nowhere/stats.json", "does not exist"});
}

TEST_F(CliTest, UnknownOption) { ExpectUsageError({"render", kScene, "-o", "out.png", "--bogus"}, {"--bogus"}); }

TEST_F(CliTest, NoSubcommand) { ExpectUsageError({}, {"subcommand"}); }

// ------------------------------------------------------------------------------ success

TEST_F(CliTest, TinyRenderWritesPngAndExr) {
  const std::string scene = DataPath("scenes/override.json");
  for (const std::string name : {"tiny.png", "tiny.exr"}) {
    const CliResult r = Run({"render", scene, "-o", name, "-r", "16x16", "--spp", "1", "-q", "--threads", "2"});
    ASSERT_TRUE(r.exited);
    EXPECT_EQ(r.status, 0) << r.err;
    for (const std::string& line : r.errLines) EXPECT_EQ(line.rfind("penumbra: error:", 0), std::string::npos) << line;
    ASSERT_TRUE(fs::is_regular_file(work() / name)) << name;
    EXPECT_GT(fs::file_size(work() / name), 0u);
  }
  // Exactly the two images: no temporaries left next to them.
  std::vector<std::string> files = WorkFiles();
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"tiny.exr", "tiny.png"}));

  const std::string png = ReadAll(work() / "tiny.png");
  ASSERT_GE(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR width and height, big-endian.
  auto be32 = [&](size_t at) {
    return uint32_t(uint8_t(png[at])) << 24 | uint32_t(uint8_t(png[at + 1])) << 16 |
           uint32_t(uint8_t(png[at + 2])) << 8 | uint32_t(uint8_t(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 16u);
  EXPECT_EQ(be32(20), 16u);

  const Image exr = ReadExr((work() / "tiny.exr").string());
  ASSERT_EQ(exr.Width(), 16);
  ASSERT_EQ(exr.Height(), 16);
  float sum = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const Vec3f v = exr.Rgb(x, y);
      EXPECT_TRUE(IsFinite(v));
      EXPECT_GE(std::min(v.x, std::min(v.y, v.z)), 0.0f);
      sum += v.x + v.y + v.z;
    }
  EXPECT_GT(sum, 0.0f);  // the lights and lit surfaces are in view
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// --aov: EXR layers albedo/normal/depth in the same file; side files next to a PNG.
// --stats: JSON with per-pass times and ray counts.
TEST_F(CliTest, AovsAndStats) {
  const std::string scene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf";
  CliResult r =
      Run({"render", scene, "-o", "aov.exr", "-r", "16x16", "--spp", "2", "-q", "--aov", "--stats", "s.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  {
    Imf::InputFile in((work() / "aov.exr").c_str());
    for (const char* name :
         {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "normal.X", "normal.Y", "normal.Z", "depth.Z"})
      EXPECT_NE(in.header().channels().findChannel(name), nullptr) << name;
  }
  const nlohmann::json stats = nlohmann::json::parse(ReadAll(work() / "s.json"));
  EXPECT_EQ(stats["method"], "reference");
  EXPECT_EQ(stats["width"], 16);
  EXPECT_EQ(stats["spp"], 2);
  EXPECT_EQ(stats["rays"]["camera"].get<uint64_t>(), 16u * 16u * 2u + 16u * 16u);  // samples + G-buffer
  EXPECT_GT(stats["rays"]["shadow"].get<uint64_t>(), 0u);
  EXPECT_GT(stats["passes"]["reference_ms"].get<double>(), 0.0);

  r = Run({"render", scene, "-o", "aov.png", "-r", "16x16", "--spp", "1", "-q", "--aov"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"aov.png", "aov.albedo.exr", "aov.normal.exr", "aov.depth.exr"})
    EXPECT_TRUE(fs::is_regular_file(work() / name)) << name;
  // The Cornell box's floor, seen at the bottom of the image, faces up.
  const Image normal = ReadExr((work() / "aov.normal.exr").string());
  EXPECT_NEAR(normal.At(8, 15, 1), 1.0f, 1e-4f);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// Every lighting-pass method renders from the CLI, with its AOVs as EXR layers, and the
// method-specific options are checked before any work.
TEST_F(CliTest, LightingPassMethodsAndTheirAovs) {
  const std::string scene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf";
  for (const char* method : {"ratio", "stochastic", "average-visibility", "hard-shadow"}) {
    const std::string out = std::string(method) + ".exr";
    const CliResult r =
        Run({"render", scene, "-m", method, "-o", out, "-r", "24x16", "-q", "--aov", "--stats", "s.json"});
    ASSERT_EQ(r.status, 0) << method << ": " << r.err;
    Imf::InputFile in((work() / out).c_str());
    for (const char* name : {"R", "unshadowed.R", "unshadowed_estimate.G", "shadowed_estimate.B", "shadow_ratio.R",
                             "probabilities.R", "albedo.R", "depth.Z"})
      EXPECT_NE(in.header().channels().findChannel(name), nullptr) << method << ": " << name;
    const nlohmann::json stats = nlohmann::json::parse(ReadAll(work() / "s.json"));
    EXPECT_EQ(stats["method"], method);
    EXPECT_EQ(stats["spp"], 1) << "one shadow ray per light per pixel by default";
    for (const char* pass : {"gbuffer_ms", "analytic_ms", "sampling_ms", "shadow_rays_ms", "composite_ms"})
      EXPECT_TRUE(stats["passes"].contains(pass)) << method << ": " << pass;
  }
  for (const char* sampler : {"white", "sobol"}) {
    const CliResult r = Run({"render", scene, "-m", "ratio", "--sampler", sampler, "-o", "s.png", "-r", "8x8", "-q"});
    EXPECT_EQ(r.status, 0) << sampler << ": " << r.err;
  }
  for (const char* lightRatio : {"summed", "per-light"}) {
    const CliResult r = Run({"render", scene, "-m", "ratio", "--shadow-sampling", "conditioned", "--light-ratio",
                             lightRatio, "-o", "c.png", "-r", "8x8", "-q"});
    EXPECT_EQ(r.status, 0) << lightRatio << ": " << r.err;
  }
  // penumbra bench: a tiny table, as JSON with the fields scripts read.
  {
    const CliResult r = Run({"bench", scene, "-r", "32x16", "--lights", "1,4", "--repeats", "2", "--warmup", "0",
                             "--json", "bench.json", "-q"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("4 lights asked for"), std::string::npos) << r.err;  // glossy has one light
    const nlohmann::json bench = nlohmann::json::parse(ReadAll(work() / "bench.json"));
    ASSERT_EQ(bench["rows"].size(), 1u);
    const nlohmann::json& row = bench["rows"][0];
    EXPECT_EQ(row["lights"], 1);
    EXPECT_EQ(row["resolution"][0], 32);
    EXPECT_GT(row["total_ms"].get<double>(), 0.0);
    EXPECT_GT(row["embree_raw_ms"].get<double>(), 0.0);
    for (const char* pass : {"gbuffer", "analytic", "sampling", "shadow_rays", "composite", "denoise_noise",
                             "denoise_filter_h", "denoise_filter_v", "denoise_composite"})
      EXPECT_TRUE(row["passes"].contains(pass)) << pass;
    EXPECT_EQ(row["ray_budget"], 0);
  }
  // Both strategies in one run: a row per ray budget, the budget's rows casting K rays per pixel.
  {
    const CliResult r = Run({"bench", scene, "-r", "32x16", "--lights", "1", "--ray-budget", "0,3", "--repeats", "1",
                             "--warmup", "0", "--json", "budget.json", "-q"});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json rows = nlohmann::json::parse(ReadAll(work() / "budget.json"))["rows"];
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0]["ray_budget"], 0);
    EXPECT_EQ(rows[1]["ray_budget"], 3);
    EXPECT_GT(rows[1]["rays"]["shadow"].get<double>(), 2 * rows[0]["rays"]["shadow"].get<double>());
  }
  fs::remove_all(work());
  fs::create_directories(work());
  ExpectUsageError({"render", scene, "-m", "ratio", "--no-shadows", "-o", "x.png"}, {"--no-shadows"});
  ExpectUsageError({"render", scene, "-m", "analytic", "--spp", "4", "-o", "x.png"}, {"--spp"});
  ExpectUsageError({"render", scene, "-m", "ratio", "--sampler", "grey", "-o", "x.png"}, {"--sampler"});
  ExpectUsageError({"render", scene, "-m", "ratio", "--light-ratio", "some", "-o", "x.png"}, {"--light-ratio"});
  ExpectUsageError({"bench", scene, "--lights", "1,x"}, {"--lights"});
  ExpectPenumbraError({"bench", scene, "--lights", "3"}, {"glossy.gltf", "fewer than"});
  ExpectUsageError({"bench", scene, "-r", "10"}, {"--resolution"});
  ExpectUsageError({"bench", scene, "--ray-budget", "4,-1"}, {"--ray-budget"});
  ExpectUsageError({"bench", scene, "--ray-budget", "4", "--spp", "2"}, {"--ray-budget", "--spp"});
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// The ratio is denoised by default; --no-denoise keeps it raw, --denoise denoises stochastic;
// the denoiser's parameters come from flags or a JSON file, and impossible ones are refused
// before any work.
TEST_F(CliTest, DenoiserOptionsAndAovs) {
  const std::string scene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf";
  CliResult r = Run({"render", scene, "-m", "ratio", "-o", "d.exr", "-r", "32x24", "-q", "--aov", "--stats", "s.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  {
    Imf::InputFile in((work() / "d.exr").c_str());
    for (const char* name : {"shadow_ratio_denoised.R", "noise.Z", "filter_radius.Z", "shadow_ratio.R"})
      EXPECT_NE(in.header().channels().findChannel(name), nullptr) << name;
  }
  nlohmann::json stats = nlohmann::json::parse(ReadAll(work() / "s.json"));
  EXPECT_TRUE(stats["passes"].contains("denoise_filter_h_ms"));
  const Image denoised = ReadExr((work() / "d.exr").string());

  r = Run({"render", scene, "-m", "ratio", "--no-denoise", "-o", "raw.exr", "-r", "32x24", "-q", "--stats", "s.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  stats = nlohmann::json::parse(ReadAll(work() / "s.json"));
  EXPECT_FALSE(stats["passes"].contains("denoise_filter_h_ms"));
  const Image raw = ReadExr((work() / "raw.exr").string());
  size_t differ = 0;
  for (size_t i = 0; i < raw.PixelCount() * 3; ++i) differ += raw.Data()[i] != denoised.Data()[i];
  EXPECT_GT(differ, 0u) << "the denoiser changed nothing";

  std::ofstream(work() / "dn.json") << R"({"radius": 6, "depth_weight": 8})";
  r = Run({"render", scene, "-m", "stochastic", "--denoise", "--denoise-options", "dn.json", "--denoise-radius", "3",
           "-o", "sd.png", "-r", "16x16", "-q"});
  EXPECT_EQ(r.status, 0) << r.err;

  fs::remove_all(work());
  fs::create_directories(work());
  ExpectUsageError({"render", scene, "-m", "ratio", "--denoise-radius", "0", "-o", "x.png"}, {"radius"});
  ExpectUsageError({"render", scene, "-m", "ratio", "--denoise-depth-weight", "-1", "-o", "x.png"}, {"depth"});
  ExpectUsageError({"render", scene, "-m", "analytic", "--no-denoise", "-o", "x.png"}, {"--no-denoise"});
  ExpectUsageError({"render", scene, "-m", "ratio", "--denoise", "-o", "x.png"}, {"--denoise"});
  ExpectPenumbraError({"render", scene, "-m", "ratio", "--denoise-options", "missing.json", "-o", "x.png"},
                      {"missing.json"});
  std::ofstream(root_ / "bad.json") << R"({"radius": 4, "sharpness": 2})";
  ExpectPenumbraError({"render", scene, "-m", "ratio", "--denoise-options", (root_ / "bad.json").string(), "-o",
                       "x.png"},
                      {"bad.json", "sharpness"});
  std::ofstream(root_ / "broken.json") << R"({"radius": )";
  ExpectPenumbraError({"render", scene, "-m", "ratio", "--denoise-options", (root_ / "broken.json").string(), "-o",
                       "x.png"},
                      {"broken.json"});
}

}  // namespace
}  // namespace penumbra
