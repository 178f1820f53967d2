// `penumbra study`: the helpers (sample-count and frame-count lists, the equal-error
// speed-up, the log axis ticks, the crop regions, the temporal deviation, the dolly), and
// the command end to end on a tiny Cornell box: every file the report references exists,
// the CSV has a row per method and sample count, the SVG plot is there, the report opens in
// headless Chromium with a non-blank screenshot; the accumulated ratio's error falls with
// the frames and accumulation steadies a moving camera.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../support/test_support.h"
#include "penumbra/accel/embree_scene.h"
#include "penumbra/image/comparison.h"
#include "penumbra/image/image_io.h"
#include "penumbra/render/reference.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/study/light_sweep.h"
#include "penumbra/study/regions.h"
#include "penumbra/study/study.h"
#include "penumbra/study/svg_plot.h"
#include "penumbra/study/temporal_study.h"

namespace penumbra {
namespace {

namespace fs = std::filesystem;
using test::ReadAll;
const auto& Quote = test::ShellQuote;

TEST(Study, ParsesSppLists) {
  EXPECT_EQ(ParseSppList("4,1,2", "--spp"), (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(ParseSppList("16", "--spp"), (std::vector<int>{16}));
  for (const char* bad : {"", "1,,2", "0", "-1", "1,x", "2,2", "1.5", "100000"})
    EXPECT_THROW(ParseSppList(bad, "--spp"), std::invalid_argument) << bad;
}

TEST(Study, ParsesFrameLists) {
  EXPECT_EQ(ParseFrameList("1,2,4,8,16,32,64", "--frames"), (std::vector<int>{1, 2, 4, 8, 16, 32, 64}));
  EXPECT_EQ(ParseFrameList("8,1", "--frames"), (std::vector<int>{1, 8}));
  for (const char* bad : {"", "1,,4", "0", "-2", "4,x", "8,8", "2.5", "5000", "1,"}) {
    try {
      ParseFrameList(bad, "--frames");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--frames"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("frame counts"), std::string::npos) << e.what();
    }
  }
}

TEST(Study, TemporalDeviationIsTheMeanPerPixelStd) {
  // Pixel 0 alternates between 0 and 2 (std 1), pixel 1 is constant (std 0): mean 0.5.
  TemporalDeviation d;
  for (int f = 0; f < 4; ++f) {
    Image frame(2, 1);
    frame.SetRgb(0, 0, Vec3f(f % 2 ? 2.0f : 0.0f));
    frame.SetRgb(1, 0, Vec3f(3.0f));
    d.Add(frame);
  }
  EXPECT_EQ(d.Frames(), 4);
  EXPECT_NEAR(d.MeanStd(), 0.5, 1e-9);  // grey: luminance = the value
  EXPECT_NEAR(d.MeanLuminance(), 2.0, 1e-6);
  EXPECT_THROW(d.Add(Image(3, 1)), std::invalid_argument);
}

TEST(Study, SidewaysDollyTranslatesAlongTheRightAxis) {
  Camera c;
  c.position = {1, 2, 3};
  c.yfov = 0.8f;
  const std::vector<Camera> path = SidewaysDolly(c, 0.5f, 3);
  ASSERT_EQ(path.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    EXPECT_NEAR(Length(path[f].position - (c.position + c.right * (0.5f * f))), 0, 1e-6) << f;
    EXPECT_NEAR(Dot(path[f].forward, c.forward), 1, 1e-6) << f;
    EXPECT_NEAR(Dot(path[f].up, c.up), 1, 1e-6) << f;
    EXPECT_EQ(path[f].yfov, c.yfov);
  }
  // A surface 10 units away in a 100-pixel-high image moves 'pixels' per step.
  const float step = DollyStep(c, 100, 10, 0.25f);
  EXPECT_NEAR(step * (50 / std::tan(0.4f)) / 10, 0.25f, 1e-6);
}

TEST(Study, EqualErrorSpeedupInterpolatesInLogLog) {
  // Monte Carlo error ~ 1/time: error 1 at 1 ms, 0.01 at 100 ms.
  const std::vector<std::pair<double, double>> curve = {{1, 1}, {10, 0.1}, {100, 0.01}};
  Speedup s = EqualErrorSpeedup(curve, 0.03162277660, 2);
  ASSERT_TRUE(s.valid);
  EXPECT_FALSE(s.extrapolated);
  EXPECT_NEAR(s.monteCarloTime, 31.62277660, 1e-6);
  EXPECT_NEAR(s.factor, 15.81138830, 1e-6);
  // Below the curve: extrapolated from its last segment.
  s = EqualErrorSpeedup(curve, 0.001, 10);
  ASSERT_TRUE(s.valid);
  EXPECT_TRUE(s.extrapolated);
  EXPECT_NEAR(s.monteCarloTime, 1000, 1e-6);
  EXPECT_NEAR(s.factor, 100, 1e-6);
  EXPECT_FALSE(EqualErrorSpeedup({{1, 1}}, 0.5, 1).valid);
}

TEST(Study, LogTicks) {
  EXPECT_EQ(LogTicks(1, 1000), (std::vector<double>{1, 10, 100, 1000}));
  const std::vector<double> fine = LogTicks(0.9, 11);
  EXPECT_EQ(fine.size(), 4u);  // 1, 2, 5, 10
  const std::string svg = LogLogPlotSvg({"t", "x", "y", {{"a", "#000", {{1, 2}, {10, 0.5}}, false}}});
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(">a</text>"), std::string::npos);
}

TEST(Study, CropRegionsFindThePenumbra) {
  // A 64x64 image lit everywhere (U = 1), fully lit on the left, shadowed on the right, with
  // a soft edge around x = 40: the penumbra window must contain the edge.
  const int n = 64;
  GBuffer g;
  g.width = g.height = n;
  g.valid.assign(n * n, 1);
  g.emitted.assign(n * n, Vec3f(0));
  g.bsdf.assign(n * n, BsdfParams{});
  Image u(n, n), ref(n, n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      u.SetRgb(x, y, Vec3f(1));
      ref.SetRgb(x, y, Vec3f(std::clamp((44 - x) / 8.0f, 0.0f, 1.0f)));
    }
  const std::vector<CropRegion> regions = ChooseCropRegions(ref, u, g);
  ASSERT_FALSE(regions.empty());
  EXPECT_EQ(regions[0].name, "penumbra");
  EXPECT_LE(regions[0].x, 40);
  EXPECT_GE(regions[0].x + regions[0].size, 40);
  const Image crop = CropAndEnlarge(ref, regions[0], 3);
  EXPECT_EQ(crop.Width(), 3 * regions[0].size);
  EXPECT_EQ(crop.Rgb(2, 2).x, ref.Rgb(regions[0].x, regions[0].y).x);
}

// ------------------------------------------------------------------------------ the command

class StudyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ =
        fs::temp_directory_path() / ("penumbra_study_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "work");
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(root_, ec);
  }
  int Run(const std::vector<std::string>& args, std::string* err = nullptr) const {
    std::string cmd = "cd " + Quote((root_ / "work").string()) + " && " + Quote(PENUMBRA_CLI);
    for (const std::string& a : args) {
      cmd += ' ';  // appended apart: GCC 12's -Wrestrict misreads " " + Quote(a) here
      cmd += Quote(a);
    }
    cmd += " >" + Quote((root_ / "out.log").string()) + " 2>" + Quote((root_ / "err.log").string());
    const int raw = std::system(cmd.c_str());
    if (err) *err = ReadAll(root_ / "err.log");
    return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }
  std::vector<std::string> WorkFiles() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(root_ / "work"))
      names.push_back(e.path().filename().string());
    return names;
  }
  fs::path root_;
};

const std::string kCornell = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf";
const std::string kGlossy = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf";

// The path of Chromium, or "" when it is not installed.
std::string FindChromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return "";
}

TEST_F(StudyCli, TinyCornellReportEndToEnd) {
  std::string err;
  const int status = Run({"study", kCornell, "-o", "study", "-r", "32x32", "--spp", "1,2", "--mc-spp", "1,4",
                          "--frames", "1,4", "--reference-spp", "16", "-q"},
                         &err);
  ASSERT_EQ(status, 0) << err;
  const fs::path dir = root_ / "work/study";
  ASSERT_TRUE(fs::exists(dir / "report.html"));

  // Every src and href of the report names a file in the folder (relative, no URL).
  const std::string html = ReadAll(dir / "report.html");
  const std::regex ref("(?:src|href)=\"([^\"]*)\"");
  int references = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    EXPECT_EQ(target.find("://"), std::string::npos) << target;
    EXPECT_TRUE(fs::is_regular_file(dir / target)) << "report.html references a missing file: " << target;
    ++references;
  }
  EXPECT_GT(references, 30);
  EXPECT_EQ(html.find("<script"), std::string::npos);

  // The CSV: a row per lighting-pass method and sample count, analytic once, Monte Carlo per count.
  std::ifstream csv(dir / "results.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("method,label,spp,frames,time_ms,rmse,relmse", 0), 0u) << line;
  std::map<std::string, std::set<int>> rows;
  const Image reference = ReadExr((dir / "reference.exr").string());
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 13u) << line;
    rows[cells[0]].insert(std::stoi(cells[cells[0] == "ratio-frames" ? 3 : 2]));
    const double time = std::stod(cells[4]), relMse = std::stod(cells[6]), flip = std::stod(cells[9]);
    EXPECT_GT(time, 0) << line;
    EXPECT_TRUE(std::isfinite(relMse) && relMse >= 0) << line;
    // The figures are those `penumbra compare IMAGE.exr reference.exr` gives.
    const ComparisonReport c = CompareImages(ReadExr((dir / cells[11]).string()), reference, {}, {});
    EXPECT_NEAR(c.errors.relMse.overall, relMse, 1e-6 * relMse + 1e-12) << line;
    EXPECT_NEAR(c.flip.mean, flip, 1e-6) << line;
  }
  for (const char* m : {"ratio", "ratio-raw", "stochastic", "stochastic-denoise", "average-visibility", "hard-shadow"})
    EXPECT_EQ(rows[m], (std::set<int>{1, 2})) << m;
  EXPECT_EQ(rows["analytic"], (std::set<int>{0}));
  EXPECT_EQ(rows["monte-carlo"], (std::set<int>{1, 4}));
  EXPECT_EQ(rows["ratio-frames"], (std::set<int>{1, 4}));  // by frames
  EXPECT_NE(html.find("Temporal stability"), std::string::npos);

  const std::string svg = ReadAll(dir / "convergence.svg");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_GE(std::count(svg.begin(), svg.end(), '\n'), 20);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);

  // Headless Chromium opens the report and takes a screenshot that is not blank.
  const std::string chromium = FindChromium();
  ASSERT_FALSE(chromium.empty()) << "Chromium is not installed: run scripts/install-deps.sh (it installs Debian's "
                                    "chromium, which this test needs to open the report)";
  const fs::path shot = root_ / "screenshot.png";
  const std::string cmd =
      "cd " + Quote(root_.string()) + " && HOME=" + Quote(root_.string()) + " timeout 120 " + chromium +
      " --headless --no-sandbox --disable-gpu --hide-scrollbars --enable-logging=stderr --v=0 --screenshot=" +
      Quote(shot.string()) + " --window-size=1200,2000 " + Quote("file://" + (dir / "report.html").string()) + " >" +
      Quote((root_ / "chromium.log").string()) + " 2>&1";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) == 0)
      << "chromium failed: " << ReadAll(root_ / "chromium.log");
  ASSERT_TRUE(fs::exists(shot)) << ReadAll(root_ / "chromium.log");
  // The page's console stays empty (Chromium logs every console message as "CONSOLE").
  const std::string log = ReadAll(root_ / "chromium.log");
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << log;
  const Image screenshot = ReadPng(shot.string());
  EXPECT_EQ(screenshot.Width(), 1200);
  double sum = 0, sum2 = 0;
  const size_t n = screenshot.PixelCount();
  for (int y = 0; y < screenshot.Height(); ++y)
    for (int x = 0; x < screenshot.Width(); ++x) {
      const double v = screenshot.Rgb(x, y).y;
      sum += v, sum2 += v * v;
    }
  const double mean = sum / n, variance = sum2 / n - mean * mean;
  EXPECT_GT(variance, 1e-3) << "the screenshot is blank (mean " << mean << ")";
}

// Reads DIR/FILE.csv into rows of cells, the header left out.
std::vector<std::vector<std::string>> ReadCsv(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST_F(StudyCli, AccumulatedRatioConverges) {
  // Against a box-filtered reference, 16 accumulated frames (anti-aliased edges, 16 times
  // the shadow rays) must beat one frame by both measures.
  std::string err;
  ASSERT_EQ(Run({"study", kCornell, "-o", "s", "-r", "32x32", "--spp", "1", "--mc-spp", "1,4", "--frames", "1,16",
                 "--reference-spp", "256", "-q"},
                &err),
            0)
      << err;
  std::map<int, std::pair<double, double>> errors;  // frames -> (relMSE, FLIP)
  for (const auto& cells : ReadCsv(root_ / "work/s/results.csv"))
    if (cells[0] == "ratio-frames") errors[std::stoi(cells[3])] = {std::stod(cells[6]), std::stod(cells[9])};
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_LT(errors[16].first, errors[1].first);
  EXPECT_LT(errors[16].second, errors[1].second);
}

TEST_F(StudyCli, StabilityFigureIsFiniteAndAccumulationSteadiesTheStill) {
  // The glossy scene, whose 1-spp denoised penumbrae flicker: on the still camera,
  // accumulation must flicker less than every frame on its own. (On a moving camera the
  // image's motion dominates; the figures are only checked to be finite there.)
  std::string err;
  ASSERT_EQ(Run({"study", kGlossy, "-o", "s", "-r", "48x32", "--spp", "1", "--mc-spp", "1,2", "--frames", "1",
                 "--reference-spp", "4", "-q"},
                &err),
            0)
      << err;
  std::map<std::string, std::pair<double, double>> deviation;  // configuration -> (still, dolly)
  for (const auto& cells : ReadCsv(root_ / "work/s/stability.csv")) {
    ASSERT_EQ(cells.size(), 5u);
    const double still = std::stod(cells[2]), dolly = std::stod(cells[3]), luminance = std::stod(cells[4]);
    EXPECT_TRUE(std::isfinite(still) && still >= 0) << cells[0];
    EXPECT_TRUE(std::isfinite(dolly) && dolly > 0) << cells[0];
    EXPECT_TRUE(std::isfinite(luminance) && luminance > 0) << cells[0];
    deviation[cells[0]] = {still, dolly};
  }
  ASSERT_EQ(deviation.size(), 5u);
  EXPECT_LT(deviation["ratio-accumulated"].first, deviation["ratio-single-frame"].first);
  EXPECT_GT(deviation["ratio-single-frame"].first, 0);
  EXPECT_LT(deviation["ratio-accumulated"].first, deviation["ratio-single-frame-jittered"].first);
  EXPECT_EQ(deviation["analytic"].first, 0);  // noise-free and still
}

TEST_F(StudyCli, TakesAReferenceFile) {
  // A first study's reference serves the second: measured against it, not re-rendered.
  const std::vector<std::string> common = {"-r", "24x16", "--spp", "1", "--mc-spp", "1,2", "-q"};
  std::vector<std::string> first = {"study", kCornell, "-o", "a", "--reference-spp", "4"};
  first.insert(first.end(), common.begin(), common.end());
  std::string err;
  ASSERT_EQ(Run(first, &err), 0) << err;
  const std::string ref = (root_ / "work/a/reference.exr").string();
  std::vector<std::string> second = {"study", kCornell, "-o", "b", "--reference", ref};
  second.insert(second.end(), common.begin(), common.end());
  ASSERT_EQ(Run(second, &err), 0) << err;
  EXPECT_NE(ReadAll(root_ / "work/b/report.html").find("the file " + ref), std::string::npos);
  // The study copies the reference it was given.
  const Image a = ReadExr((root_ / "work/a/reference.exr").string()),
              b = ReadExr((root_ / "work/b/reference.exr").string());
  ASSERT_EQ(a.Width(), b.Width());
  for (size_t i = 0; i < a.PixelCount() * 3; ++i) ASSERT_EQ(a.Data()[i], b.Data()[i]);
}

// The sweep's scene keeps the first k lights: the others neither emit nor light anything, and
// the lit image is what the first k lights give (the two lights' images add up to both's).
TEST(LightSweep, FirstLightsLightAndEmitAloneAndAddUp) {
  const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf");
  ASSERT_EQ(scene.lights.size(), 2u);
  const Scene first = WithFirstLights(scene, 1);
  ASSERT_EQ(first.lights.size(), 1u);
  EXPECT_EQ(first.lights[0].Name(), scene.lights[0].Name());
  size_t before = 0, after = 0;
  for (size_t t = 0; t < scene.mesh.TriangleCount(); ++t) {
    before += scene.mesh.triangleLight[t] == 1;
    EXPECT_LT(first.mesh.triangleLight[t], 1) << t;
    after += first.mesh.triangleLight[t] == 0;
  }
  EXPECT_GT(before, 0u);
  EXPECT_GT(after, 0u);
  EXPECT_THROW(WithFirstLights(scene, 0), std::invalid_argument);
  EXPECT_THROW(WithFirstLights(scene, 3), std::invalid_argument);

  // Light 1 alone: the full scene minus the first light's image (unshadowed, so that no light's
  // geometry occludes the other's differently: the references add exactly in expectation).
  std::vector<AreaLight> second = {scene.lights[1]};
  Scene onlySecond = scene;
  onlySecond.lights = second;
  for (int32_t& l : onlySecond.mesh.triangleLight) l = l == 1 ? 0 : -1;
  EmbreeDevice device;
  const EmbreeScene accel(device, scene);
  ReferenceOptions options;
  options.spp = 64;
  options.pixelCenter = true;
  options.progressBar = false;
  RenderStats stats;
  const Camera camera = scene.cameras.at(0);
  const Image all = RenderReference(scene, accel, camera, 24, 16, options, stats);
  const Image one = RenderReference(first, accel, camera, 24, 16, options, stats);
  const Image two = RenderReference(onlySecond, accel, camera, 24, 16, options, stats);
  double sumAll = 0, sumParts = 0, sumOne = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 3; ++c)
        sumAll += all.At(x, y, c), sumParts += one.At(x, y, c) + two.At(x, y, c), sumOne += one.At(x, y, c);
  EXPECT_NEAR(sumParts / sumAll, 1.0, 0.02);
  EXPECT_LT(sumOne, 0.95 * sumAll) << "the second light must be gone from the first-light scene";
}

TEST_F(StudyCli, LightSweepWritesItsTableAndPlot) {
  std::string err;
  const std::string twoLights = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf";
  ASSERT_EQ(Run({"study", twoLights, "-o", "study", "-r", "24x16", "--spp", "1", "--mc-spp", "1,4", "--frames", "1",
                 "--reference-spp", "16", "--lights", "1,2", "--ray-budget", "2,4", "-q"},
                &err),
            0)
      << err;
  const fs::path dir = root_ / "work/study";
  std::istringstream csv(ReadAll(dir / "lights.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "lights,method,label,rays,time_ms,relmse,flip_mean");
  std::map<std::string, int> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string item; std::getline(ls, item, ',');) f.push_back(item);
    ASSERT_EQ(f.size(), 7u) << line;
    std::ostringstream key;
    key << f[0] << ' ' << f[1] << ' ' << f[3];
    ++rows[key.str()];
    EXPECT_GT(std::stod(f[4]), 0) << line;
    EXPECT_TRUE(std::isfinite(std::stod(f[5])) && std::stod(f[5]) > 0) << line;
  }
  // Per count: the ratio (k rays), each budget and each Monte Carlo count.
  for (const char* row :
       {"1 ratio 1", "2 ratio 2", "1 ratio-budget 2", "2 ratio-budget 4", "1 monte-carlo 1", "2 monte-carlo 4"})
    EXPECT_EQ(rows[row], 1) << row;
  EXPECT_EQ(rows.size(), 2u * (1 + 2 + 2));
  EXPECT_TRUE(fs::is_regular_file(dir / "lights.svg"));
  EXPECT_NE(ReadAll(dir / "report.html").find("Light-count sweep"), std::string::npos);
}

TEST_F(StudyCli, BadInputFailsWithOneMessageAndWritesNothing) {
  struct Case {
    std::vector<std::string> args;
    std::string hint;
  };
  const std::string missing = (root_ / "nope.gltf").string();
  fs::create_directories(root_ / "data");
  const std::string smallRef = (root_ / "data/ref.exr").string();
  const Image tiny(8, 8);
  WriteExr(smallRef, {{"", &tiny}});
  const std::vector<Case> cases = {
      {{"study", missing, "-o", "s"}, missing},
      {{"study", kCornell, "-o", "s", "--spp", "1,zero"}, "--spp"},
      {{"study", kCornell, "-o", "s", "--spp", "0"}, "--spp"},
      {{"study", kCornell, "-o", "s", "-r", "32x32", "--reference", smallRef}, smallRef},
      {{"study", kCornell, "-o", "s", "--reference", (root_ / "missing.exr").string()}, "missing.exr"},
      {{"study", kCornell, "-o", "s", "--mc-spp", "4,4"}, "--mc-spp"},
      {{"study", kCornell, "-o", "s", "--frames", "0,4"}, "--frames"},
      {{"study", kCornell, "-o", "s", "--frames", "1,1"}, "--frames"},
      {{"study", kCornell, "-o", "s", "--frames", "4,"}, "--frames"},
      {{"study", kCornell, "-o", "s", "--lights", "0"}, "--lights"},
      {{"study", kCornell, "-o", "s", "--lights", "2"}, "--lights"},
      {{"study", kCornell, "-o", "s", "--lights", "1", "--ray-budget", "0"}, "--ray-budget"},
  };
  for (const Case& c : cases) {
    std::string err;
    EXPECT_NE(Run(c.args, &err), 0) << c.hint;
    EXPECT_EQ(err.rfind("penumbra: error:", 0), 0u) << err;
    EXPECT_NE(err.find(c.hint), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(WorkFiles().empty()) << c.hint;
  }
}

}  // namespace
}  // namespace penumbra
