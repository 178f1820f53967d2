// `penumbra compare` from the command line: the table, --json fields, --threshold exit
// codes, --error-image, and one "penumbra: error:" line with no output written for bad
// input. (The fixture follows cli_errors_test.cpp's CliTest.)

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_fixture.h"
#include "../support/test_support.h"
#include "penumbra/image/error_image.h"
#include "penumbra/image/image_io.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::ReadAll;

using test::Constant;

class CompareCliTest : public test::CliFixture {
 protected:
  CompareCliTest() : CliFixture("penumbra_compare", "compare") {}
  void SetUp() override {
    CliFixture::SetUp();
    fs::create_directories(inputs());
    // Inputs: a 24x16 reference, a candidate 0.1 brighter, one of another size, one with a NaN.
    const Image reference = Constant(24, 16, Vec3f(0.5f));
    Image candidate = Constant(24, 16, Vec3f(0.6f));
    WriteExr(input("reference.exr"), {{"", &reference}});
    WriteExr(input("candidate.exr"), {{"", &candidate}});
    WritePng(input("reference.png"), reference);
    WritePng(input("candidate.png"), candidate);
    const Image small = Constant(8, 8, Vec3f(0.5f));
    WriteExr(input("small.exr"), {{"", &small}});
    Image nan = reference;
    nan.At(3, 5, 0) = std::numeric_limits<float>::quiet_NaN();
    WriteExr(input("nan.exr"), {{"", &nan}});
  }
  fs::path inputs() const { return root_ / "inputs"; }
  std::string input(const std::string& name) const { return (inputs() / name).string(); }
};

TEST_F(CompareCliTest, JsonHasEveryMetric) {
  const CliResult r = Run({input("candidate.exr"), input("reference.exr"), "--json", "m.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* row : {"RMSE", "MSE", "relMSE", "MRAE", "SSIM", "HDR-FLIP", "mean candidate"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << " missing from:\n" << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(work() / "m.json"));
  EXPECT_EQ(j["candidate"], input("candidate.exr"));
  EXPECT_EQ(j["width"], 24);
  EXPECT_EQ(j["height"], 16);
  EXPECT_EQ(j["pixels"], 24 * 16);
  for (const char* metric : {"rmse", "mse", "relmse", "mrae", "ssim"})
    for (const char* channel : {"R", "G", "B", "overall"})
      EXPECT_TRUE(j[metric][channel].is_number()) << metric << "." << channel;
  EXPECT_NEAR(j["rmse"]["overall"].get<double>(), 0.1, 1e-6);
  EXPECT_NEAR(j["mse"]["R"].get<double>(), 0.01, 1e-7);
  EXPECT_NEAR(j["relmse"]["B"].get<double>(), 0.01 / 0.26, 1e-6);
  EXPECT_NEAR(j["mrae"]["G"].get<double>(), 0.1 / 0.51, 1e-6);
  EXPECT_NEAR(j["mean_reference"]["R"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(j["flip"]["variant"], "hdr");
  EXPECT_EQ(j["flip"]["exposures"].get<int>(), 1);  // a constant reference: max = median, one exposure
  EXPECT_GT(j["flip"]["mean"].get<double>(), 0.0);
  EXPECT_LT(j["flip"]["mean"].get<double>(), 1.0);
  EXPECT_TRUE(j["flip"]["weighted_median"].is_number());
  EXPECT_FALSE(j.contains("threshold"));

  // PNG inputs: LDR-FLIP by default.
  const CliResult png = Run({input("candidate.png"), input("reference.png"), "--json", "p.json"});
  ASSERT_EQ(png.status, 0) << png.err;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(work() / "p.json"))["flip"]["variant"], "ldr");
}

TEST_F(CompareCliTest, ThresholdDecidesTheExitStatus) {
  const std::string c = input("candidate.exr"), ref = input("reference.exr");
  EXPECT_EQ(Run({c, ref, "--threshold", "1"}).status, 0);                        // flip <= 1 always
  EXPECT_EQ(Run({c, ref, "--metric", "rmse", "--threshold", "0.2"}).status, 0);  // 0.1 <= 0.2
  const CliResult fail = Run({c, ref, "--metric", "rmse", "--threshold", "0.05", "--json", "t.json"});
  EXPECT_EQ(fail.status, 3) << fail.err;  // 3: the threshold failed (2 is a usage error)
  EXPECT_NE(fail.out.find("FAIL"), std::string::npos) << fail.out;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(work() / "t.json"));
  EXPECT_EQ(j["threshold"]["metric"], "rmse");
  EXPECT_EQ(j["threshold"]["pass"], false);
  EXPECT_NEAR(j["threshold"]["value"].get<double>(), 0.1, 1e-6);
  EXPECT_EQ(Run({ref, ref, "--metric", "ssim", "--threshold", "0.999"}).status, 0);  // ssim passes when >=
  EXPECT_EQ(Run({c, ref, "--metric", "ssim", "--threshold", "1"}).status, 3);
  EXPECT_EQ(Run({ref, ref, "--metric", "flip", "--threshold", "0"}).status, 0);
}

TEST_F(CompareCliTest, ErrorImageIsAPngOfTheRightSize) {
  const CliResult r = Run({input("candidate.exr"), input("reference.exr"), "--error-image", "err.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Image picture = ReadPng((work() / "err.png").string());
  EXPECT_EQ(picture.Width(), 24);
  EXPECT_EQ(picture.Height(), 16 + ErrorImageLegendHeight(24));
  EXPECT_EQ(WorkFiles(), std::vector<std::string>{"err.png"});  // no temporaries left
}

TEST_F(CompareCliTest, BadInputIsOneErrorAndNoOutput) {
  const std::string c = input("candidate.exr"), ref = input("reference.exr");
  const std::vector<std::string> outputs = {"--json", "m.json", "--error-image", "e.png"};
  auto with = [&](std::vector<std::string> args) {
    args.insert(args.end(), outputs.begin(), outputs.end());
    return args;
  };
  ExpectPenumbraError(with({input("small.exr"), ref}), {input("small.exr"), "8x8", ref, "24x16", "different sizes"});
  ExpectPenumbraError(with({input("missing.exr"), ref}), {input("missing.exr"), "no such file"});
  ExpectPenumbraError(with({c, input("missing.png")}), {input("missing.png"), "no such file"});
  ExpectPenumbraError(with({c, input("nan.exr")}), {input("nan.exr"), "pixel (3, 5)", "NaN"});
  ExpectUsageError(with({c, ref, "--metric", "psnr", "--threshold", "1"}), {"--metric", "unknown metric 'psnr'"});
  ExpectUsageError(with({c, ref, "--metric", "flip", "--threshold", "2"}), {"--threshold", "impossible", "[0, 1]"});
  ExpectUsageError(with({c, ref, "--metric", "rmse", "--threshold", "-1"}), {"--threshold", "never negative"});
  ExpectUsageError(with({c, ref, "--threshold", "nan"}), {"--threshold", "NaN"});
  ExpectUsageError(with({c, ref, "--metric", "rmse"}), {"--metric", "--threshold"});
  ExpectUsageError(with({c, ref, "--flip", "maybe"}), {"--flip", "maybe"});
  ExpectPenumbraError(with({c, ref, "--mask-emission", input("small.exr")}), {input("small.exr"), "differs in size"});
  ExpectUsageError({c, ref, "--error-image", "e.jpg"}, {"e.jpg", ".png"});
  ExpectPenumbraError({c, ref, "--json", "nowhere/m.json"}, {"nowhere/m.json", "does not exist"});
}

}  // namespace
}  // namespace penumbra
