// Whole renders of the reference renderer against closed forms, against itself, and
// across thread counts.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "../support/test_support.h"
#include "penumbra/math/constants.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/scene/mesh_builder.h"
#include "render_helpers.h"

namespace penumbra {
namespace {

const std::string CornellPath = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf";
const std::string GlossyPath = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/glossy/glossy.gltf";

// Irradiance at p (normal n) from a uniform polygon of radiance 1 (Lambert 1760):
// E = 1/2 sum_i acos(u_i . u_i+1) (n . normalize(u_i x u_i+1)), in double precision.
double PolygonIrradiance(const std::vector<Vec3f>& polygon, Vec3f p, Vec3f n) {
  double sum = 0;
  const size_t count = polygon.size();
  for (size_t i = 0; i < count; ++i) {
    double a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = double(polygon[i][k]) - p[k];
      b[k] = double(polygon[(i + 1) % count][k]) - p[k];
    }
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int k = 0; k < 3; ++k) {
      a[k] /= la;
      b[k] /= lb;
    }
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double theta = std::acos(std::clamp(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], -1.0, 1.0));
    sum += theta * (c[0] * n.x + c[1] * n.y + c[2] * n.z) / lc;
  }
  return std::abs(sum) / 2;
}

// A Lambertian floor (y = 0), 8 x 8 about the origin, and nothing else.
Scene LambertFloor(float albedo) {
  Scene scene;
  scene.materials.push_back(test::LambertMaterial(Vec3f(albedo), "floor"));
  PrimitiveData plane;
  plane.positions = {{-4, 0, 4}, {4, 0, 4}, {4, 0, -4}, {-4, 0, -4}};
  plane.indices = {0, 1, 2, 0, 2, 3};
  scene.objectNames.push_back("floor");
  AppendPrimitive(scene, plane, Transform{}, 0, 0, "test", "floor");
  return scene;
}

// A camera at 'position' looking straight down (-y), its image's up along 'up'.
Camera LookingDown(Vec3f position, float yfov, Vec3f up = {0, 0, -1}) {
  Camera camera;
  camera.position = position;
  camera.forward = {0, -1, 0};
  camera.up = up;
  camera.right = Cross(camera.forward, camera.up);
  camera.yfov = yfov;
  return camera;
}

// A Lambertian floor (y = 0) under a parallel, downward square light, seen from above.
Scene PlaneUnderSquareLight(float albedo, Vec3f radiance, std::vector<Vec3f>& lightPolygon) {
  Scene scene = LambertFloor(albedo);

  // The light: side 1 at height 1, counter-clockwise seen from below (emits down).
  lightPolygon = {{-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f}, {-0.5f, 1, 0.5f}};
  scene.lights.emplace_back(lightPolygon, radiance, false, "square");
  // Wide: the light's penumbra-free falloff over the floor.
  const Camera camera = LookingDown({0, 0.9f, 0}, 2.2f);
  scene.cameras.push_back(camera);
  scene.ComputeBounds();
  return scene;
}

TEST(ReferenceClosedForm, LambertPlaneUnderSquareLightMatchesFormFactor) {
  std::vector<Vec3f> light;
  const float albedo = 0.6f;
  const Vec3f radiance{3, 2, 1};
  const Scene scene = PlaneUnderSquareLight(albedo, radiance, light);
  ReferenceOptions options;
  options.spp = 64;
  options.pixelCenter = true;
  const int size = 48;
  const Image img = test::RenderReferenceImage(scene, size, size, options);

  // Outgoing radiance of a Lambertian surface: albedo / pi * E.
  const CameraRays rays(scene.cameras[0], size, size);
  double worst = 0, sumRender = 0, sumExact = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const Ray r = rays.Generate(x + 0.5f, y + 0.5f);
      const float t = -r.origin.y / r.direction.y;
      const Vec3f p = r.origin + r.direction * t;
      const double e = PolygonIrradiance(light, p, {0, 1, 0});
      for (int c = 0; c < 3; ++c) {
        const double exact = albedo * InvPi * radiance[c] * e;
        const double rendered = img.At(x, y, c);
        sumRender += rendered;
        sumExact += exact;
        worst = std::max(worst, std::abs(rendered - exact) / exact);
      }
    }
  EXPECT_NEAR(sumRender / sumExact, 1.0, 2e-3);
  EXPECT_LT(worst, 0.02) << "largest per-pixel relative error";
}

// A thin wall standing on the floor hides the floor behind it from a light on the
// other side: no light may leak under the wall at the contact line.
TEST(ReferenceRobustness, NoLightLeaksUnderAWallStandingOnTheFloor) {
  Scene scene;
  scene.materials.push_back(test::LambertMaterial(Vec3f(0.8f), "white"));
  scene.objectNames = {"floor", "wall"};
  PrimitiveData floor;
  floor.positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -2}, {-2, 0, -2}};
  floor.indices = {0, 1, 2, 0, 2, 3};
  AppendPrimitive(scene, floor, Transform{}, 0, 0, "test", "floor");
  // The wall: the plane x = 0, from the floor up to y = 1, wider than the light.
  PrimitiveData wall;
  wall.positions = {{0, 0, -2}, {0, 0, 2}, {0, 1, 2}, {0, 1, -2}};
  wall.indices = {0, 1, 2, 0, 2, 3};
  AppendPrimitive(scene, wall, Transform{}, 0, 1, "test", "wall");
  // A low light on the x < 0 side, facing +x and slightly down; it reaches the floor at x > 0
  // only under or through the wall.
  scene.lights.emplace_back(
      std::vector<Vec3f>{{-0.5f, 0.05f, -0.3f}, {-0.5f, 0.6f, -0.3f}, {-0.5f, 0.6f, 0.3f}, {-0.5f, 0.05f, 0.3f}},
      Vec3f(50), false, "low");
  ASSERT_GT(scene.lights[0].Normal().x, 0.99f);
  // Above the wall's plane, straight down at the floor on both sides of its foot (x in
  // [-0.19, 0.19]).
  const Camera camera = LookingDown({0, 1.5f, 0}, 0.25f, {-1, 0, 0});
  scene.cameras.push_back(camera);
  scene.ComputeBounds();
  ReferenceOptions options;
  options.spp = 64;
  const Image img = test::RenderReferenceImage(scene, 32, 32, options);
  int lit = 0, darkFloor = 0;
  const CameraRays rays(camera, 32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const Ray r = rays.Generate(x + 0.5f, y + 0.5f);
      const float px = r.origin.x + r.direction.x * (r.origin.y / -r.direction.y);
      const float value = MaxComponent(img.Rgb(x, y));
      if (px > 0.01f) {
        EXPECT_EQ(value, 0.0f) << "light leaked to the floor behind the wall at pixel " << x << "," << y;
        ++darkFloor;
      } else if (px < -0.01f) {
        lit += value > 0;
      }
    }
  EXPECT_GT(darkFloor, 400);
  EXPECT_GT(lit, 400) << "the light side of the wall must be lit";
}

// A floor under nine lights that are scene geometry (so the BSDF strategy traces its closest
// hits), with a single-sided board between them whose back faces the floor: the floor below it
// must be dark. Camera rays cull single-sided back faces; the BSDF's closest-hit rays must not,
// or they would see the lights through the board that the light strategy's occlusion rays
// find blocked.
TEST(ReferenceOcclusion, SingleSidedBoardSeenFromBehindShadowsLightsThatAreGeometry) {
  Scene scene = LambertFloor(0.7f);
  Material board = test::LambertMaterial(Vec3f(0.5f), "board");
  board.doubleSided = false;
  scene.materials.push_back(board);
  // Counter-clockwise seen from above: its front faces up, its back the floor.
  test::AddQuad(scene, {{-2, 0.5f, 2}, {2, 0.5f, 2}, {2, 0.5f, -2}, {-2, 0.5f, -2}}, 1, "board");
  Material emitter = test::LambertMaterial(Vec3f(0), "emitter");
  emitter.emission = Vec3f(4);
  emitter.doubleSided = false;
  scene.materials.push_back(emitter);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const float x = -0.6f + 0.6f * i, z = -0.6f + 0.6f * j, h = 0.2f;
      // Counter-clockwise seen from below: emits down.
      test::AddQuad(scene, {{x - h, 1, z - h}, {x + h, 1, z - h}, {x + h, 1, z + h}, {x - h, 1, z + h}}, 2, "light");
    }
  BuildEmissiveLights(scene, "test");
  ASSERT_EQ(scene.lights.size(), 9u);
  // Between the floor and the board.
  const Camera camera = LookingDown({0, 0.3f, 0}, 1.2f);
  scene.cameras.push_back(camera);
  scene.ComputeBounds();
  ReferenceOptions options;
  options.spp = 16;
  options.pixelCenter = true;
  for (LightSelection selection : {LightSelection::Analytic, LightSelection::Power}) {
    options.lightSelection = selection;
    const Image img = test::RenderReferenceImage(scene, 16, 16, options);
    double sum = 0;
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) sum += img.At(x, y, 0) + img.At(x, y, 1) + img.At(x, y, 2);
    EXPECT_EQ(sum, 0.0) << LightSelectionName(selection) << ": light leaked through the board's back face";
  }
  // Without the board the same floor is lit: the test can fail.
  Scene open = scene;
  for (size_t t = 0; t < open.mesh.TriangleCount(); ++t)
    if (open.mesh.triangleMaterial[t] == 1)
      for (int k = 0; k < 3; ++k) open.mesh.positions[open.mesh.indices[3 * t + k]].y = -5;  // below the floor
  const Image lit = test::RenderReferenceImage(open, 16, 16, options);
  EXPECT_GT(lit.At(8, 8, 0), 0.1f);
}

// Mean of independent renders vs a long render: per-pixel z-scores, and one z-score
// for the whole image (which would reveal a small bias shared by all pixels).
void ExpectUnbiased(const std::string& path, int size) {
  const Scene scene = LoadScene(path);
  ReferenceOptions longRun;
  longRun.spp = 4096;
  longRun.seed = 7;
  longRun.pixelCenter = true;
  const Image truth = test::RenderReferenceImage(scene, size, size, longRun);
  ReferenceOptions shortRun;
  shortRun.spp = 4;
  shortRun.pixelCenter = true;
  const int renders = 64;
  const test::SeedStatistics s = test::RenderSeeds(scene, size, size, shortRun, renders);

  int tested = 0, outliers = 0;
  double diffSum = 0, varSum = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < 3; ++c) {
        // Variance of the mean of the short renders, plus that of the long render (which
        // has 4096 / 8 times fewer per-render variance, estimated from the same data).
        const double var = s.variance.At(x, y, c) / renders * (1.0 + renders * 4.0 / 4096);
        if (!(var > 0)) continue;
        const double d = double(s.mean.At(x, y, c)) - truth.At(x, y, c);
        ++tested;
        if (std::abs(d) / std::sqrt(var) > 4.0) ++outliers;
        diffSum += d;
        varSum += var;
      }
  ASSERT_GT(tested, size * size);
  // |z| > 4 has p = 6e-5 for a Gaussian; we allow more, because penumbra pixels have
  // rare-event samples (a sliver of the light blocked) that 256 samples often miss, so
  // their variance is underestimated. A bias would move many pixels, and the image z.
  EXPECT_LT(double(outliers) / tested, 0.006) << outliers << " of " << tested << " pixels off by more than 4 sigma";
  const double zImage = diffSum / std::sqrt(varSum);
  EXPECT_LT(std::abs(zImage), 4.0) << "image mean z-score";
  std::printf("[ figures  ] %s: %d of %d pixel channels beyond 4 sigma, image z = %.2f\n", path.c_str(), outliers,
              tested, zImage);
}

TEST(ReferenceUnbiased, CornellMeanOfShortRendersMatchesLongRender) { ExpectUnbiased(CornellPath, 32); }
TEST(ReferenceUnbiased, GlossyMeanOfShortRendersMatchesLongRender) { ExpectUnbiased(GlossyPath, 32); }

TEST(ReferenceDeterminism, SameImageOnOneAndTwoThreads) {
  const Scene scene = LoadScene(GlossyPath);
  ReferenceOptions options;
  options.spp = 8;
  options.seed = 3;
  Image one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = test::RenderReferenceImage(scene, 40, 30, options);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = test::RenderReferenceImage(scene, 40, 30, options);
  }
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(one.At(x, y, c), two.At(x, y, c)) << x << "," << y;
  // And a different seed gives a different image.
  options.seed = 4;
  const Image other = test::RenderReferenceImage(scene, 40, 30, options);
  int differing = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) differing += other.At(x, y, 0) != one.At(x, y, 0);
  EXPECT_GT(differing, 100);
}

TEST(ReferenceNoShadows, UnshadowedIsNeverDarkerWithTheSameSamples) {
  const Scene scene = LoadScene(CornellPath);
  ReferenceOptions options;
  options.spp = 4;
  const Image shadowed = test::RenderReferenceImage(scene, 48, 48, options);
  options.shadows = false;
  const Image unshadowed = test::RenderReferenceImage(scene, 48, 48, options);
  int darker = 0, brighter = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x)
      for (int c = 0; c < 3; ++c) {
        darker += unshadowed.At(x, y, c) < shadowed.At(x, y, c) - 1e-6f;
        brighter += unshadowed.At(x, y, c) > shadowed.At(x, y, c) * 1.01f + 1e-6f;
      }
  EXPECT_EQ(darker, 0);
  EXPECT_GT(brighter, 200) << "the blocks' shadows must disappear";
}

// ---- Light selection (light_selection.h) ----

const std::string TwoLightsPath = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/two-lights/two_lights.gltf";
const std::string ManyLights64Path = std::string(PENUMBRA_SOURCE_DIR) + "/scenes/many-lights/many_lights_64.gltf";

// Per-pixel z-scores of the difference of two seed means, from their per-pixel variances.
struct ZTest {
  int tested = 0, outliers = 0;
  double zImage = 0;
};
ZTest CompareMeans(const test::SeedStatistics& a, const test::SeedStatistics& b, int renders) {
  ZTest z;
  double diffSum = 0, varSum = 0;
  for (int y = 0; y < a.mean.Height(); ++y)
    for (int x = 0; x < a.mean.Width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const double var = (double(a.variance.At(x, y, c)) + b.variance.At(x, y, c)) / renders;
        if (!(var > 0)) continue;
        const double d = double(a.mean.At(x, y, c)) - b.mean.At(x, y, c);
        ++z.tested;
        z.outliers += std::abs(d) / std::sqrt(var) > 4.0;
        diffSum += d;
        varSum += var;
      }
  z.zImage = diffSum / std::sqrt(varSum);
  return z;
}

double SumOfVariances(const test::SeedStatistics& s) {
  double sum = 0;
  for (int y = 0; y < s.variance.Height(); ++y)
    for (int x = 0; x < s.variance.Width(); ++x)
      for (int c = 0; c < 3; ++c) sum += s.variance.At(x, y, c);
  return sum;
}

// The analytic selection converges to the same image as the power selection (a per-pixel and
// an image-wide Z-test of their means over many seeds), with less variance.
void ExpectAnalyticSelectionUnbiasedAndBetter(const std::string& path, int width, int height,
                                              int exactLights = DefaultExactLights) {
  const Scene scene = LoadScene(path);
  ReferenceOptions options;
  options.exactLights = exactLights;
  options.spp = 16;
  options.pixelCenter = true;
  const int renders = 32;
  options.lightSelection = LightSelection::Power;
  const test::SeedStatistics power = test::RenderSeeds(scene, width, height, options, renders);
  options.lightSelection = LightSelection::Analytic;
  const test::SeedStatistics analytic = test::RenderSeeds(scene, width, height, options, renders);
  const ZTest z = CompareMeans(analytic, power, renders);
  ASSERT_GT(z.tested, width * height);
  // As in ExpectUnbiased: rare-event pixels underestimate their variance, so a few outliers are
  // allowed; a bias would move many pixels and the image's z.
  EXPECT_LT(double(z.outliers) / z.tested, 0.006) << z.outliers << " of " << z.tested << " beyond 4 sigma";
  EXPECT_LT(std::abs(z.zImage), 4.0) << "image mean z-score";
  const double ratio = SumOfVariances(analytic) / SumOfVariances(power);
  EXPECT_LT(ratio, 1.0) << "the analytic selection must lower the variance";
  std::printf("[ figures  ] %s: %d of %d beyond 4 sigma, image z = %.2f, variance analytic / power = %.3f\n",
              path.c_str(), z.outliers, z.tested, z.zImage, ratio);
}

TEST(ReferenceLightSelection, AnalyticMatchesPowerOnTwoLights) {
  ExpectAnalyticSelectionUnbiasedAndBetter(TwoLightsPath, 48, 27);
}
TEST(ReferenceLightSelection, AnalyticMatchesPowerOn64Lights) {
  ExpectAnalyticSelectionUnbiasedAndBetter(ManyLights64Path, 48, 27);
}
// Tile lists of 4 exact lights: most of the pmf comes from the tail's calibrated estimates.
TEST(ReferenceLightSelection, ShortTileListsMatchPowerOn64Lights) {
  ExpectAnalyticSelectionUnbiasedAndBetter(ManyLights64Path, 48, 27, 4);
}

// A Lambertian floor under nine square lights of different sizes, heights, tilts and colours:
// the image must match the sum of Lambert's form factors (a Z-test per pixel from the seeds'
// variance), with either selection and with a floor share e far below the default (the
// analytic pmf then leans almost wholly on the LTC, here exact: Lambert's formula).
TEST(ReferenceLightSelection, LambertFloorUnderNineLightsMatchesFormFactors) {
  const float albedo = 0.7f;
  Scene scene = LambertFloor(albedo);
  std::vector<std::vector<Vec3f>> polygons;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const float cx = -1.2f + 1.2f * i, cz = -1.2f + 1.2f * j, h = 0.6f + 0.25f * (i + j);
      const float half = 0.05f + 0.1f * ((i * 3 + j) % 4), tilt = 0.3f * (i - 1);
      // Counter-clockwise seen from below (emits down), tilted about the z axis.
      std::vector<Vec3f> quad;
      for (auto [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const float x = half * u, z = half * v;
        quad.push_back({cx + x * std::cos(tilt), h + x * std::sin(tilt), cz + z});
      }
      polygons.push_back(quad);
      const float r = 1.0f + float(i * 3 + j);
      scene.lights.emplace_back(quad, Vec3f(r, 10.0f / r, 2.0f), false, "light");
    }
  const Camera camera = LookingDown({0, 0.5f, 0}, 2.4f);
  scene.cameras.push_back(camera);
  scene.ComputeBounds();

  const int size = 24, renders = 16;
  const CameraRays rays(camera, size, size);
  // Also with tile lists of 2 exact lights (the tail's estimates carry most of the pmf), and with
  // shadows on: the lights are not scene geometry, so the BSDF strategy meets them by their
  // polygons, and nothing shadows the floor.
  struct Case {
    LightSelection selection;
    float floor;
    int exactLights;
    bool shadows;
  };
  for (const Case c : {Case{LightSelection::Power, AnalyticSelectionFloor, DefaultExactLights, false},
                       Case{LightSelection::Analytic, AnalyticSelectionFloor, DefaultExactLights, false},
                       Case{LightSelection::Analytic, 1e-3f, DefaultExactLights, false},
                       Case{LightSelection::Analytic, AnalyticSelectionFloor, 2, false},
                       Case{LightSelection::Analytic, AnalyticSelectionFloor, 2, true}}) {
    const auto [selection, floor, exactLights, shadows] = c;
    ReferenceOptions options;
    options.spp = 8;
    options.pixelCenter = true;
    options.shadows = shadows;
    options.lightSelection = selection;
    options.analyticFloor = floor;
    options.exactLights = exactLights;
    const test::SeedStatistics s = test::RenderSeeds(scene, size, size, options, renders);
    int tested = 0, outliers = 0;
    double diffSum = 0, varSum = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const Ray r = rays.Generate(x + 0.5f, y + 0.5f);
        const Vec3f p = r.origin + r.direction * (-r.origin.y / r.direction.y);
        Vec3f exact{0};
        for (size_t l = 0; l < polygons.size(); ++l)
          exact += scene.lights[l].Radiance() * float(albedo * InvPi * PolygonIrradiance(polygons[l], p, {0, 1, 0}));
        for (int c = 0; c < 3; ++c) {
          const double var = s.variance.At(x, y, c) / renders;
          ASSERT_GT(var, 0);
          const double d = s.mean.At(x, y, c) - exact[c];
          ++tested;
          outliers += std::abs(d) / std::sqrt(var) > 4.0;
          diffSum += d;
          varSum += var;
        }
      }
    EXPECT_LE(outliers, tested / 200) << LightSelectionName(selection) << " e = " << floor << " K " << exactLights
                                      << " shadows " << shadows;
    EXPECT_LT(std::abs(diffSum / std::sqrt(varSum)), 4.0)
        << LightSelectionName(selection) << " e = " << floor << " K " << exactLights << " shadows " << shadows;
  }
}

}  // namespace
}  // namespace penumbra
