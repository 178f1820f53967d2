// Camera paths (JSON keys interpolated over a sequence) and the output names of sequences.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "penumbra/temporal/camera_path.h"
#include "penumbra/temporal/frame_pattern.h"
#include "penumbra/util/error.h"

namespace penumbra {
namespace {

std::string WriteFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(CameraPath, InterpolatesKeysOverTheFrames) {
  const std::string file = WriteFile("penumbra_path_ok.json", R"({"keys": [
      {"eye": [0, 1, 4], "target": [0, 1, 0], "yfov_degrees": 40},
      {"eye": [2, 1, 4], "target": [2, 1, 0], "yfov_degrees": 60},
      {"eye": [4, 1, 4], "target": [4, 1, 0]}]})");
  const CameraPath path = CameraPath::Load(file, 0.5f);
  ASSERT_EQ(path.Keys().size(), 3u);
  // 5 frames over 3 keys: t = 0, 0.5, 1, 1.5, 2.
  EXPECT_NEAR(path.At(0, 5).position.x, 0, 1e-6);
  EXPECT_NEAR(path.At(1, 5).position.x, 1, 1e-6);
  EXPECT_NEAR(path.At(2, 5).position.x, 2, 1e-6);
  EXPECT_NEAR(path.At(4, 5).position.x, 4, 1e-6);
  EXPECT_NEAR(path.At(1, 5).yfov, 50 * M_PI / 180, 1e-5);
  EXPECT_NEAR(path.At(4, 5).yfov, 0.5f, 1e-6);  // the scene camera's field of view
  const Camera c = path.At(3, 5);
  EXPECT_NEAR(c.forward.z, -1, 1e-6);
  EXPECT_NEAR(Dot(c.forward, c.up), 0, 1e-6);
  EXPECT_NEAR(Dot(c.right, c.up), 0, 1e-6);
  EXPECT_NEAR(Length(Cross(c.right, c.up) - (c.forward * -1.0f)), 0, 1e-5);  // right-handed, looking down -z
  std::filesystem::remove(file);
}

TEST(CameraPath, BadFilesNameTheFileAndTheProblem) {
  const std::pair<const char*, const char*> cases[] = {
      {"{", "not valid JSON"},
      {"[]", "\"keys\""},
      {R"({"keys": []})", "empty"},
      {R"({"keys": [{"target": [0, 0, 0]}]})", "'eye' is missing"},
      {R"({"keys": [{"eye": [0, 0], "target": [0, 0, 0]}]})", "3 numbers"},
      {R"({"keys": [{"eye": [0, 0, "a"], "target": [0, 0, 0]}]})", "3 numbers"},
      {R"({"keys": [{"eye": [0, 0, 1e999], "target": [0, 0, 0]}]})", "overflow"},
      {R"({"keys": [{"eye": [1, 1, 1], "target": [1, 1, 1]}]})", "same point"},
      {R"({"keys": [{"eye": [0, 0, 1], "target": [0, 1, 1], "up": [0, 1, 0]}]})", "along the view"},
      {R"({"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0], "yfov_degrees": 180}]})", "(0, 180)"},
      {R"({"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0], "fov": 1}]})", "unknown field 'fov'"},
      {R"({"keys": [{"eye": [0, 0, 1], "target": [0, 0, 0]}], "loop": true})", "unknown field 'loop'"},
  };
  for (const auto& [text, hint] : cases) {
    const std::string file = WriteFile("penumbra_path_bad.json", text);
    try {
      CameraPath::Load(file, 0.5f);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file), std::string::npos) << message;
      EXPECT_NE(message.find(hint), std::string::npos) << "no '" << hint << "' in: " << message;
    }
  }
  EXPECT_THROW(CameraPath::Load("/nonexistent/path.json", 0.5f), InputError);
}

TEST(FramePattern, NumbersFrames) {
  EXPECT_TRUE(IsFramePattern("frame_%04d.exr"));
  EXPECT_FALSE(IsFramePattern("frame.exr"));
  EXPECT_EQ(FramePath("frame_%04d.exr", 7), "frame_0007.exr");
  EXPECT_EQ(FramePath("f%d.png", 12345), "f12345.png");
  EXPECT_EQ(FramePath("100%%_%02d.exr", 3), "100%_03.exr");
  EXPECT_EQ(FramePath("a_%02d.exr", 123), "a_123.exr");
  for (const char* bad : {"f.exr", "%d_%d.exr", "%s.exr", "%4d.exr", "%0d.exr", "f%.exr", "f%%.exr", "%010d.exr"})
    EXPECT_THROW(CheckFramePattern(bad), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace penumbra
