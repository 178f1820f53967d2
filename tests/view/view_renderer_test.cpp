// The viewer's frames (view/view_renderer.h, render_thread.h, frame_mailbox.h): an untouched
// view accumulates exactly as the temporal renderer (`penumbra render --frames K`) does, a
// light edit restarts and changes the image, display changes only re-encode, the
// accumulation stops at its limit, and the render thread hands frames over in order.

#include <gtest/gtest.h>

#include <thread>

#include "penumbra/accel/embree_scene.h"
#include "penumbra/render/camera.h"
#include "penumbra/scene/loaders.h"
#include "penumbra/temporal/temporal_renderer.h"
#include "penumbra/view/frame_mailbox.h"
#include "penumbra/view/render_thread.h"
#include "penumbra/view/view_renderer.h"

namespace penumbra {
namespace {

const Scene& Cornell() {
  static const Scene scene = LoadScene(std::string(PENUMBRA_SOURCE_DIR) + "/scenes/cornell/cornell.gltf");
  return scene;
}

ViewState StillView(const Scene& scene, int width, int height) {
  ViewState state;
  const Camera camera = SelectCamera(scene, -1);
  state.camera = ViewCamera(camera, PivotDistance(camera, scene.boundsMin, scene.boundsMax));
  state.lights = IdentityEdits(scene);
  state.width = width;
  state.height = height;
  return state;
}

TEST(ViewRenderer, StillViewIsTheTemporalRenderersFrames) {
  const Scene& scene = Cornell();
  const ViewState state = StillView(scene, 48, 36);
  EmbreeDevice device;
  ViewRenderer viewer(scene, device);
  const EmbreeScene accel(device, scene);
  TemporalRenderer temporal(ViewTemporalOptions(state.settings));
  RenderStats stats;
  ViewFrame frame;
  for (int f = 0; f < 4; ++f) {
    ASSERT_TRUE(viewer.Render(state, frame));
    const Image& expected = temporal.Render(scene, accel, SelectCamera(scene, -1), 48, 36, stats);
    EXPECT_EQ(frame.index, uint64_t(f));
    EXPECT_EQ(frame.accumulated, f + 1);
    ASSERT_EQ(frame.colour.PixelCount(), expected.PixelCount());
    for (size_t k = 0; k < expected.PixelCount() * 3; ++k) ASSERT_EQ(frame.colour.Data()[k], expected.Data()[k]) << f;
  }
  EXPECT_GT(frame.stats.PassMs("gbuffer") + frame.stats.TotalMs(), 0);
}

TEST(ViewRenderer, LightEditRestartsAndMovesTheShadows) {
  const Scene& scene = Cornell();
  ViewState state = StillView(scene, 48, 36);
  EmbreeDevice device;
  ViewRenderer viewer(scene, device);
  ViewFrame before, after;
  for (int f = 0; f < 3; ++f) viewer.Render(state, before);
  state.lights[0].translation = {0.15f, -0.1f, 0};
  ASSERT_TRUE(viewer.Render(state, after));
  EXPECT_EQ(after.accumulated, 1);
  EXPECT_EQ(after.index, 3u);
  double change = 0;
  for (size_t k = 0; k < after.colour.PixelCount() * 3; ++k)
    change += std::abs(after.colour.Data()[k] - before.colour.Data()[k]);
  EXPECT_GT(change / (after.colour.PixelCount() * 3), 1e-3);
  ASSERT_FALSE(viewer.EditedScene().lights.empty());
  EXPECT_NE(viewer.EditedScene().lights[0].Centroid().x, scene.lights[0].Centroid().x);
}

TEST(ViewRenderer, DisplayChangesOnlyReencode) {
  const Scene& scene = Cornell();
  ViewState state = StillView(scene, 32, 24);
  state.settings.maxFrames = 2;
  EmbreeDevice device;
  ViewRenderer viewer(scene, device);
  ViewFrame frame;
  ASSERT_TRUE(viewer.Render(state, frame));
  ASSERT_TRUE(viewer.Render(state, frame));
  EXPECT_FALSE(viewer.Render(state, frame));  // done: maxFrames
  state.settings.aov = ViewAov::Depth;
  ASSERT_TRUE(viewer.Render(state, frame));
  EXPECT_FALSE(frame.rendered);
  EXPECT_EQ(frame.accumulated, 2);
  EXPECT_EQ(frame.linear.Channels(), 1);  // depth
  // Every AOV of the ratio method can be shown.
  state.settings.maxFrames = 100;
  for (int k = 0; k < ViewAovCount; ++k) {
    state.settings.aov = ViewAov(k);
    ASSERT_TRUE(viewer.Render(state, frame)) << ViewAovName(ViewAov(k));
    EXPECT_EQ(frame.display.width, 32);
    EXPECT_EQ(frame.linear.PixelCount(), 32u * 24u) << ViewAovName(ViewAov(k));
    // The buffer itself, not the colour it falls back to.
    if (ViewAov(k) != ViewAov::Colour && ViewAov(k) != ViewAov::Unshadowed) {
      double difference = 0;
      for (size_t p = 0; p < frame.linear.PixelCount(); ++p)
        difference += std::abs(frame.linear.Data()[p * frame.linear.Channels()] - frame.colour.Data()[3 * p]);
      EXPECT_GT(difference, 0) << ViewAovName(ViewAov(k));
    }
  }
}

TEST(ViewRenderer, EveryMethodRenders) {
  const Scene& scene = Cornell();
  ViewState state = StillView(scene, 24, 16);
  EmbreeDevice device;
  ViewRenderer viewer(scene, device);
  for (ViewMethod method : ViewMethods) {
    state.settings.method = method;
    ViewFrame frame;
    ASSERT_TRUE(viewer.Render(state, frame)) << ViewMethodName(method);
    ASSERT_TRUE(viewer.Render(state, frame) || method == ViewMethod::Analytic) << ViewMethodName(method);
    EXPECT_GT(frame.colour.MeanRgb().y, 0) << ViewMethodName(method);
  }
  // Analytic is one frame; the reference keeps going.
  state.settings.method = ViewMethod::Analytic;
  ViewFrame frame;
  viewer.Render(state, frame);
  EXPECT_FALSE(viewer.Render(state, frame));
}

TEST(FrameMailbox, TheLatestFrameWins) {
  FrameMailbox box;
  EXPECT_EQ(box.Take(), nullptr);
  for (uint64_t k = 0; k < 3; ++k) {
    auto f = std::make_unique<ViewFrame>();
    f->index = k;
    box.Post(std::move(f));
  }
  auto taken = box.Take();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(taken->index, 2u);
  EXPECT_EQ(box.Take(), nullptr);
  EXPECT_EQ(box.Posted(), 3u);
}

TEST(FrameMailbox, FramesAreReused) {
  FrameMailbox box;
  auto first = box.Spare();
  ViewFrame* address = first.get();
  box.Post(std::move(first));
  box.Post(box.Spare());  // replaces the first, never taken: it becomes the spare
  EXPECT_EQ(box.Spare().get(), address);
  auto shown = box.Take();
  ViewFrame* shownAddress = shown.get();
  box.Recycle(std::move(shown));  // the UI gives back what it showed
  EXPECT_EQ(box.Spare().get(), shownAddress);
}

TEST(RenderThread, LockStepShowsEveryFrameInOrder) {
  const Scene& scene = Cornell();
  ViewState state = StillView(scene, 24, 16);
  RenderThread thread(scene, state, true);
  for (uint64_t k = 0; k < 5; ++k) {
    std::unique_ptr<ViewFrame> frame;
    for (int wait = 0; wait < 30000 && !frame; ++wait) {
      frame = thread.Mailbox().Take();
      if (!frame) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_NE(frame, nullptr) << thread.Error();
    EXPECT_EQ(frame->index, k);
    EXPECT_EQ(frame->accumulated, int(k) + 1);
    // Nothing more comes until the next step is allowed.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(thread.Mailbox().Posted(), k + 1);
    thread.Advance(state);
  }
  EXPECT_EQ(thread.Error(), "");
}

TEST(RenderThread, FreeRunningFollowsTheNewestState) {
  const Scene& scene = Cornell();
  ViewState state = StillView(scene, 24, 16);
  state.settings.maxFrames = 3;
  RenderThread thread(scene, state, false);
  // It renders three frames, then sleeps.
  for (int wait = 0; wait < 30000 && thread.Mailbox().Posted() < 3; ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(thread.Mailbox().Posted(), 3u);
  auto last = thread.Mailbox().Take();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->accumulated, 3);
  // A camera move restarts it.
  state.camera.Orbit(0.2f, 0);
  thread.Update(state);
  std::unique_ptr<ViewFrame> frame;
  for (int wait = 0; wait < 30000 && !frame; ++wait) {
    frame = thread.Mailbox().Take();
    if (!frame) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_NE(frame, nullptr);
  EXPECT_LE(frame->accumulated, 3);
  EXPECT_GE(frame->index, 3u);
}

}  // namespace
}  // namespace penumbra
