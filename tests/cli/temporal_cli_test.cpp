// `penumbra render --frames K`: the progressive still and camera-path sequences, their
// --stats, and one clear error (no output) for impossible frame counts and options (usage
// errors, status 2) and bad camera paths (bad input, status 1).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/cli_fixture.h"
#include "../support/test_support.h"
#include "penumbra/image/image_io.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::ReadAll;

class TemporalCliTest : public test::CliFixture {
 protected:
  TemporalCliTest() : CliFixture("penumbra_temporal_cli", "render") {}
  std::string WritePath(const std::string& text) const {
    const fs::path file = root_ / "path.json";
    std::ofstream(file) << text;
    return file.string();
  }
};

const std::string kScene = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf";
const std::string kPath =
    R"({"keys": [{"eye": [0, 1, 3.5], "target": [0, 1, 0]}, {"eye": [0.3, 1, 3.5], "target": [0.3, 1, 0]}]})";

TEST_F(TemporalCliTest, FramesWriteTheLastFrameAndSumTheStats) {
  const CliResult r =
      Run({kScene, "-m", "ratio", "--frames", "4", "-r", "24x16", "-o", "still.exr", "--stats", "s.json", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> files = WorkFiles();
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"s.json", "still.exr"}));
  const nlohmann::json stats = nlohmann::json::parse(ReadAll(work() / "s.json"));
  EXPECT_EQ(stats["frames"], 4);
  EXPECT_EQ(stats["rays"]["camera"].get<uint64_t>(), 4u * 24u * 16u);
  EXPECT_GT(stats["passes"]["temporal_accumulate_ms"].get<double>(), 0.0);
  EXPECT_EQ(ReadExr((work() / "still.exr").string()).Width(), 24);
}

TEST_F(TemporalCliTest, CameraPathWritesEveryFrame) {
  const std::string path = WritePath(kPath);
  for (const std::string method : {"ratio", "stochastic", "average-visibility", "hard-shadow"}) {
    const CliResult r = Run({kScene, "-m", method, "--frames", "3", "--camera-path", path, "--history-limit", "8", "-r",
                             "16x16", "-o", method + "_%02d.png", "-q"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (int f = 0; f < 3; ++f)
      EXPECT_TRUE(fs::is_regular_file(work() / (method + "_0" + std::to_string(f) + ".png"))) << method << " " << f;
  }
  EXPECT_EQ(WorkFiles().size(), 12u);
}

TEST_F(TemporalCliTest, ImpossibleFrameCounts) {
  for (const std::string frames : {"0", "-1", "65537", "99999999999", "two", "1.5"})
    ExpectUsageError({kScene, "-m", "ratio", "--frames", frames, "-o", "out.exr"}, {"--frames"});
}

TEST_F(TemporalCliTest, FramesNeedATemporalMethod) {
  ExpectUsageError({kScene, "--frames", "4", "-o", "out.exr"}, {"--frames", "ratio"});
  ExpectUsageError({kScene, "-m", "analytic", "--frames", "4", "-o", "out.exr"}, {"--frames"});
  ExpectUsageError({kScene, "-m", "ratio", "--light-ratio", "per-light", "--frames", "4", "-o", "out.exr"},
                   {"per-light"});
  ExpectUsageError({kScene, "-m", "ratio", "--history-limit", "4", "-o", "out.exr"}, {"--frames"});
  ExpectUsageError({kScene, "-m", "ratio", "-o", "frame_%04d.exr"}, {"--frames"});
}

TEST_F(TemporalCliTest, BadOutputPatterns) {
  ExpectUsageError({kScene, "-m", "ratio", "--frames", "2", "-o", "f_%d_%d.exr"}, {"exactly one"});
  ExpectUsageError({kScene, "-m", "ratio", "--frames", "2", "-o", "f_%s.exr"}, {"%d"});
  ExpectUsageError({kScene, "-m", "ratio", "--frames", "2", "--camera-path", WritePath(kPath), "-o", "still.exr"},
                   {"--camera-path", "%04d"});
}

TEST_F(TemporalCliTest, BadCameraPaths) {
  const std::pair<std::string, std::string> cases[] = {
      {"{\"keys\": [", "not valid JSON"},
      {R"({"keys": [{"eye": [0, 1, 3]}]})", "'target' is missing"},
      {R"({"keys": [{"eye": [0, 1, 3], "target": [0, 1, 3]}]})", "same point"},
      // Valid keys whose interpolation passes through the target: frame 1 of 3 has eye = target.
      {R"({"keys": [{"eye": [-1, 1, 0], "target": [0, 1, 0]}, {"eye": [1, 1, 0], "target": [0, 1, 0]}]})", "frame 1"},
  };
  for (const auto& [text, hint] : cases) {
    const std::string path = WritePath(text);
    ExpectPenumbraError({kScene, "-m", "ratio", "--frames", "3", "--camera-path", path, "-o", "f_%02d.exr"},
                        {path, hint});
  }
  ExpectPenumbraError({kScene, "-m", "ratio", "--frames", "3", "--camera-path", "missing.json", "-o", "f_%02d.exr"},
                      {"missing.json"});
}

}  // namespace
}  // namespace penumbra
