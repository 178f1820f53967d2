// The viewer's camera controls (view/view_camera.h): an untouched view is the scene camera
// bit for bit, orbit keeps the target and distance, pan moves by pixels, dolly by its
// factor, frame fits the bounds, and the printed camera reads back as the same camera.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "penumbra/math/constants.h"
#include "penumbra/temporal/camera_path.h"
#include "penumbra/util/output_file.h"
#include "penumbra/view/view_camera.h"

namespace penumbra {
namespace {

void ExpectSame(Vec3f a, Vec3f b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

void ExpectNear(Vec3f a, Vec3f b, float tolerance = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

Camera SceneCamera() { return LookAt({0.3f, 1.2f, 4}, {0, 0.5f, 0}, {0, 1, 0}, 0.7f); }

TEST(ViewCamera, UntouchedIsTheSceneCamera) {
  const Camera scene = SceneCamera();
  const ViewCamera view(scene, 3);
  EXPECT_TRUE(view.Untouched());
  const Camera c = view.Get();
  ExpectSame(c.position, scene.position);
  ExpectSame(c.forward, scene.forward);
  ExpectSame(c.up, scene.up);
  ExpectSame(c.right, scene.right);
  EXPECT_EQ(c.yfov, scene.yfov);
  EXPECT_NEAR(view.Distance(), 3, 1e-6f);
}

TEST(ViewCamera, OrbitKeepsTargetAndDistance) {
  ViewCamera view(SceneCamera(), 3);
  const Vec3f target = view.Target();
  view.Orbit(0.7f, 0.2f);
  EXPECT_FALSE(view.Untouched());
  ExpectSame(view.Target(), target);
  EXPECT_NEAR(view.Distance(), 3, 1e-5f);
  // The camera still looks at the target.
  const Camera c = view.Get();
  ExpectNear(c.position + c.forward * 3, target, 1e-4f);
  // A full turn of azimuth comes back; an orbit and its opposite cancel.
  const Vec3f eye = view.Eye();
  view.Orbit(2 * Pi, 0);
  ExpectNear(view.Eye(), eye, 1e-4f);
  view.Orbit(-0.3f, -0.1f);
  view.Orbit(0.3f, 0.1f);
  ExpectNear(view.Eye(), eye, 1e-4f);
}

TEST(ViewCamera, OrbitTurnsTheEyeToItsRight) {
  ViewCamera view(LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.8f), 5);
  view.Orbit(0.1f, 0);
  EXPECT_GT(view.Eye().x, 0);  // the camera's right is +x
  view.Orbit(0, 0.2f);
  EXPECT_GT(view.Eye().y, 0);
}

TEST(ViewCamera, ElevationStopsShortOfThePoles) {
  ViewCamera view(SceneCamera(), 3);
  view.Orbit(0, 10);
  const Camera c = view.Get();  // LookAt would throw on a view along up
  EXPECT_LT(std::abs(c.forward.y), 0.9999f);
  EXPECT_LT(c.forward.y, -0.99f);  // looking down at the target from above
  view.Look(0, -10);
  EXPECT_LT(view.Get().forward.y, -0.99f);
}

TEST(ViewCamera, PanMovesOnePixelAtTheTargetPerPixel) {
  const Camera scene = LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.8f);
  ViewCamera view(scene, 5);
  const int height = 200;
  view.Pan(10, 0, height);
  const float perPixel = 2 * 5 * std::tan(0.4f) / height;
  ExpectNear(view.Target(), {-10 * perPixel, 0, 0});
  ExpectNear(view.Eye(), {-10 * perPixel, 0, 5});
  view.Pan(0, 10, height);  // dragging down moves the view up: the scene follows the cursor down
  EXPECT_NEAR(view.Target().y, 10 * perPixel, 1e-5f);
}

TEST(ViewCamera, DollyScalesTheDistance) {
  ViewCamera view(SceneCamera(), 3);
  view.Dolly(2, 0.5f);
  EXPECT_NEAR(view.Distance(), 0.75f, 1e-5f);
  view.Dolly(-1, 0.5f);
  EXPECT_NEAR(view.Distance(), 1.5f, 1e-5f);
  view.Dolly(1000);
  EXPECT_GT(view.Distance(), 0);
}

TEST(ViewCamera, FlyMovesEyeAndTargetTogether) {
  ViewCamera view(LookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.8f), 5);
  view.Fly(1, 2, 3);
  ExpectNear(view.Eye(), {2, 3, 4});
  ExpectNear(view.Target(), {2, 3, -1});
}

TEST(ViewCamera, FrameFitsTheBounds) {
  ViewCamera view(SceneCamera(), 3);
  const Vec3f lo{-1, 0, -2}, hi{3, 2, 1};
  const float aspect = 1.5f;
  view.Frame(lo, hi, aspect);
  const Camera c = view.Get();
  ExpectNear(view.Target(), (lo + hi) * 0.5f);
  // Every corner projects inside the image.
  const float t = std::tan(0.5f * c.yfov);
  for (int k = 0; k < 8; ++k) {
    const Vec3f p{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
    const Vec3f d = p - c.position;
    const float z = Dot(d, c.forward);
    ASSERT_GT(z, 0);
    EXPECT_LE(std::abs(Dot(d, c.right) / z), t * aspect);
    EXPECT_LE(std::abs(Dot(d, c.up) / z), t);
  }
}

TEST(ViewCamera, PrintedCameraReadsBackAsTheSameCamera) {
  ViewCamera view(SceneCamera(), 3);
  view.Orbit(0.4f, -0.15f);
  view.Pan(3, 7, 240);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "penumbra_view_camera_test.json";
  WriteTextFileAtomically(file.string(), CameraPathJson(view));
  const CameraPath path = CameraPath::Load(file.string(), 1.0f);
  std::filesystem::remove(file);
  const Camera read = path.At(0, 1), c = view.Get();
  ExpectSame(read.position, c.position);
  ExpectSame(read.forward, c.forward);
  ExpectSame(read.up, c.up);
  ExpectSame(read.right, c.right);
  EXPECT_EQ(read.yfov, c.yfov);
}

}  // namespace
}  // namespace penumbra
