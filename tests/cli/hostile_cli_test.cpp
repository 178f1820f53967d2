// The CLI against what a careless or hostile user gives it: inputs that are
// FIFOs, folders or oversized files; outputs that alias an input or are special files; a
// full disk; numbers that overflow or are not finite. Each ends in time with one
// "penumbra: error:" line, status 1 (bad input, failed I/O) or 2 (usage), no output and
// the inputs unchanged.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/cli_fixture.h"
#include "../support/test_support.h"
#include "penumbra/image/image_io.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::DataPath;
using test::ReadAll;

class HostileCliTest : public test::CliFixture {
 protected:
  HostileCliTest() : CliFixture("penumbra_hostile") {}
  void SetUp() override {
    CliFixture::SetUp();
    fs::create_directories(inputs());
    // hierarchy.gltf: its buffer is a data URI, its texture the file checker.png.
    for (const char* name : {"hierarchy.gltf", "checker.png", "room.obj", "room.mtl"})
      fs::copy_file(DataPath(std::string("scenes/") + name), inputs() / name);
  }
  fs::path inputs() const { return root_ / "inputs"; }
  std::string input(const std::string& name) const { return (inputs() / name).string(); }
  // A tiny render of 'scene' with 'extra' options.
  std::vector<std::string> Render(const std::string& scene, std::vector<std::string> extra) const {
    std::vector<std::string> args = {"render", scene, "-r", "4x4", "--spp", "1", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
};

TEST_F(HostileCliTest, FifoTextureIsRefusedWithoutHanging) {
  fs::remove(inputs() / "checker.png");
  ASSERT_EQ(::mkfifo(input("checker.png").c_str(), 0644), 0);
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", "out.png"}), {"hierarchy.gltf", "checker.png", "FIFO"});
}

TEST_F(HostileCliTest, FolderTextureIsRefused) {
  fs::remove(inputs() / "checker.png");
  fs::create_directory(inputs() / "checker.png");
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", "out.png"}), {"checker.png", "is a folder"});
}

TEST_F(HostileCliTest, FifoSceneAndMtllibAreRefusedWithoutHanging) {
  ASSERT_EQ(::mkfifo(input("scene.gltf").c_str(), 0644), 0);
  ExpectPenumbraError(Render(input("scene.gltf"), {"-o", "out.png"}), {"scene.gltf", "FIFO"});
  fs::remove(inputs() / "room.mtl");
  ASSERT_EQ(::mkfifo(input("room.mtl").c_str(), 0644), 0);
  ExpectPenumbraError(Render(input("room.obj"), {"-o", "out.png"}), {"room.obj", "room.mtl", "FIFO"});
}

TEST_F(HostileCliTest, FileBeyondTheSizeCapIsRefusedBeforeReading) {
  // A sparse 3 GiB texture: refused by its size, not read.
  fs::resize_file(inputs() / "checker.png", uint64_t(3) << 30);
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", "out.png"}),
                      {"checker.png", "3 GiB", "more than the 2 GiB"});
}

TEST_F(HostileCliTest, OutputsThatAliasAnInputAreRefusedAndTheInputIsUnchanged) {
  const std::string scene = input("hierarchy.gltf"), texture = input("checker.png");
  const std::string sceneBytes = ReadAll(scene), textureBytes = ReadAll(texture);
  ExpectPenumbraError(Render(scene, {"-o", "out.png", "--stats", scene}), {scene, "input of this run"});
  // Another spelling of the same file.
  const std::string other = (inputs() / ".." / "inputs" / "hierarchy.gltf").string();
  ExpectPenumbraError(Render(scene, {"-o", "out.png", "--stats", other}), {other, "input"});
  // A file the scene names: known only once the scene is loaded, still before the render.
  ExpectPenumbraError(Render(scene, {"-o", texture}), {texture, "input"});
  ExpectPenumbraError({"bench", scene, "-r", "4x4", "--lights", "1", "--repeats", "1", "--json", scene},
                      {scene, "input"});
  EXPECT_EQ(ReadAll(scene), sceneBytes);
  EXPECT_EQ(ReadAll(texture), textureBytes);
}

TEST_F(HostileCliTest, CompareOutputsThatAliasAnInputAreRefused) {
  const Image image = test::Constant(8, 8, Vec3f(0.5f));
  const std::string exr = input("a.exr"), png = input("b.png");
  WriteExr(exr, {{"", &image}});
  WritePng(png, image);
  const std::string exrBytes = ReadAll(exr), pngBytes = ReadAll(png);
  ExpectPenumbraError({"compare", png, exr, "--json", exr}, {exr, "input"});
  ExpectPenumbraError({"compare", png, exr, "--error-image", png}, {png, "input"});
  EXPECT_EQ(ReadAll(exr), exrBytes);
  EXPECT_EQ(ReadAll(png), pngBytes);
}

TEST_F(HostileCliTest, SpecialFilesAndFoldersAreNotReplaced) {
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", "out.png", "--stats", "/dev/full"}),
                      {"/dev/full", "special file"});
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/full is no longer a device";
  fs::create_directory(inputs() / "folder.png");
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", input("folder.png")}), {"folder.png", "is a folder"});
  EXPECT_TRUE(fs::is_directory(inputs() / "folder.png"));
  ExpectPenumbraError(Render(input("hierarchy.gltf"), {"-o", "same.png", "--stats", "./same.png"}), {"two outputs"});
}

TEST_F(HostileCliTest, FullDiskFailsAndLeavesNoOutput) {
  // A file size limit of one 512-byte block makes the writes of a noisy image fail (EFBIG), as a full
  // disk does (ENOSPC), and leaves room for the error message in the test's stderr file.
  for (const char* output : {"out.png", "out.exr"})
    ExpectError(1,
                {"render", std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf", "-r", "64x64", "--spp",
                 "1", "-q", "-o", output},
                {output, "cannot write"}, "ulimit -f 1; trap '' XFSZ");
}

// A million shadow rays per pixel: the lighting pass traces them in batches, so its memory
// stays bounded (measured: 16 MB peak on 4x4 pixels; all rays at once would need over 1 GB).
TEST_F(HostileCliTest, HugeSampleCountsRunInBoundedMemory) {
  const test::CliResult r =
      Run({"render", std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf", "-m", "ratio", "-r", "4x4",
           "--spp", "1000000", "-q", "-o", "out.exr"},
          // Under ASan, its resident-memory limit instead of `ulimit -v` (test_support.h).
          test::kAddressSanitizer ? "export ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}hard_rss_limit_mb=600\""
                                  : "ulimit -v 600000");
  ASSERT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(work() / "out.exr"));
}

TEST_F(HostileCliTest, NumbersAreParsedStrictly) {
  const std::string scene = input("hierarchy.gltf");
  ExpectUsageError({"render", scene, "-o", "out.png", "-r", "4294967312x16"}, {"--resolution", "4294967312x16"});
  ExpectUsageError({"render", scene, "-o", "out.png", "-r", "16x16x"}, {"--resolution"});
  for (const char* seed : {"-1", "18446744073709551616", "1e23", "2^64", "0x10", "1.5"})
    ExpectUsageError(Render(scene, {"-o", "out.png", "--seed", seed}), {"--seed", seed});
  for (const char* exposure : {"nan", "inf", "-inf", "1e39", "1x"})
    ExpectUsageError(Render(scene, {"-o", "out.png", "--exposure", exposure}), {"--exposure", exposure});
  ExpectUsageError(Render(scene, {"-o", "out.png", "--threads", "4294967297"}), {"--threads"});
  ExpectUsageError({"render", scene, "-o", "out.png", "--spp", "4294967297"}, {"--spp"});
  ExpectUsageError({"render", scene, "-m", "ratio", "-o", "out.png", "--denoise-depth-weight", "nan"},
                   {"--denoise-depth-weight"});
  // The largest seed is a seed.
  const test::CliResult r = Run(Render(scene, {"-o", "out.png", "--seed", "18446744073709551615"}));
  EXPECT_EQ(r.status, 0) << r.err;
}

// An image and its AOV side files are one set, written all or none. The lighting pass's
// AOVs are known only once it has run, so a folder in the way of one of them
// (out.shadow_ratio.exr) is found after the render: no file of the set may be written then,
// and the files of an earlier render that it would replace stay as they were.
TEST_F(HostileCliTest, AovSideFilesAreWrittenAllOrNone) {
  const std::vector<std::string> earlier = {"out.png", "out.albedo.exr", "out.unshadowed.exr"};
  for (const std::string& name : earlier) std::ofstream(work() / name) << "earlier " << name;
  fs::create_directory(work() / "out.shadow_ratio.exr");
  const std::vector<std::string> args = Render(input("hierarchy.gltf"), {"-m", "ratio", "--aov", "-o", "out.png"});
  const test::CliResult r = Run(args);
  ASSERT_TRUE(r.exited) << r.err;
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.errLines.size(), 1u) << r.err;
  EXPECT_EQ(r.errLines[0].rfind("penumbra: error: ", 0), 0u) << r.errLines[0];
  EXPECT_NE(r.errLines[0].find("out.shadow_ratio.exr: is a folder"), std::string::npos) << r.errLines[0];
  std::vector<std::string> left = WorkFiles(), expected = earlier;
  expected.push_back("out.shadow_ratio.exr");
  std::sort(left.begin(), left.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(left, expected) << "files written or temporaries left";
  for (const std::string& name : earlier)
    EXPECT_EQ(ReadAll(work() / name), "earlier " + name) << name << " was replaced";

  // Without the folder the whole set is written, the earlier files replaced.
  fs::remove(work() / "out.shadow_ratio.exr");
  const test::CliResult ok = Run(args);
  EXPECT_EQ(ok.status, 0) << ok.err;
  for (const std::string& name : earlier) EXPECT_NE(ReadAll(work() / name), "earlier " + name) << name;
  for (const char* name : {"out.normal.exr", "out.depth.exr", "out.shadow_ratio.exr"})
    EXPECT_TRUE(fs::is_regular_file(work() / name)) << name;
}

TEST_F(HostileCliTest, Cli11ParseErrorsHaveOurFormatAndStatus) {
  ExpectUsageError({"render", input("hierarchy.gltf"), "--bogus"}, {"--bogus"});
  ExpectUsageError({"render"}, {"scene"});
  ExpectUsageError({"render", input("hierarchy.gltf"), "--spp", "0"}, {"--spp"});
  const test::CliResult help = Run({"render", "--help"});
  EXPECT_EQ(help.status, 0);
}

}  // namespace
}  // namespace penumbra
