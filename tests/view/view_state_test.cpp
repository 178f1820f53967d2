// What a change of the viewer's state costs (view/view_state.h): display-only changes
// redraw, camera and light changes restart the accumulation, renderer options rebuild.

#include <gtest/gtest.h>

#include "penumbra/temporal/camera_path.h"
#include "penumbra/view/view_state.h"

namespace penumbra {
namespace {

ViewState State() {
  ViewState s;
  s.camera = ViewCamera(LookAt({0, 1, 4}, {0, 0, 0}, {0, 1, 0}, 0.8f), 4);
  s.lights = {LightEdit{}, LightEdit{}};
  s.width = 320;
  s.height = 240;
  return s;
}

TEST(ViewState, NothingChanged) { EXPECT_EQ(ClassifyChange(State(), State()), ViewChange::None); }

TEST(ViewState, ExposureAndAovOnlyRedraw) {
  ViewState b = State();
  b.settings.exposure = 1;
  EXPECT_EQ(ClassifyChange(State(), b), ViewChange::Display);
  b = State();
  b.settings.aov = ViewAov::Albedo;
  EXPECT_EQ(ClassifyChange(State(), b), ViewChange::Display);
}

TEST(ViewState, CameraAndLightsRestartTheAccumulation) {
  ViewState b = State();
  b.camera.Orbit(0.01f, 0);
  EXPECT_EQ(ClassifyChange(State(), b), ViewChange::Restart);
  b = State();
  b.lights[1].translation.x = 0.1f;
  EXPECT_EQ(ClassifyChange(State(), b), ViewChange::Restart);
  EXPECT_TRUE(LightsChanged(State(), b));
  b = State();
  b.lights[0].intensity = 2;
  EXPECT_EQ(ClassifyChange(State(), b), ViewChange::Restart);
}

TEST(ViewState, RendererOptionsAndSizeRebuild) {
  auto rebuilds = [](auto edit) {
    ViewState b = State();
    edit(b);
    return ClassifyChange(State(), b) == ViewChange::Rebuild;
  };
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.method = ViewMethod::Stochastic; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.spp = 2; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.denoise = false; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.accumulate = false; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.sampler = SamplerKind::White; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.denoiser.radius = 2; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.resolutionScale = 0.5f; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.width = 640; }));
  // The denoiser's AOVs and the sampling probabilities are kept only when shown.
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.aov = ViewAov::Noise; }));
  EXPECT_TRUE(rebuilds([](ViewState& s) { s.settings.aov = ViewAov::Probabilities; }));
  // A rebuild wins over a restart.
  EXPECT_TRUE(rebuilds([](ViewState& s) {
    s.settings.spp = 4;
    s.camera.Dolly(1);
  }));
}

TEST(ViewState, ScaledSizeRoundsAndStaysPositive) {
  EXPECT_EQ(ScaledSize(320, 240, 0.5f), std::make_pair(160, 120));
  EXPECT_EQ(ScaledSize(3, 3, 0.01f), std::make_pair(1, 1));
}

TEST(ViewState, EveryAovHasANameAndTheMethodsTheirs) {
  for (int k = 0; k < ViewAovCount; ++k) EXPECT_STRNE(ViewAovName(ViewAov(k)), "?");
  EXPECT_TRUE(HasAov(ViewMethod::Reference, ViewAov::Depth));
  EXPECT_FALSE(HasAov(ViewMethod::Reference, ViewAov::RatioRaw));
  EXPECT_TRUE(HasAov(ViewMethod::Analytic, ViewAov::Unshadowed));
  EXPECT_TRUE(HasAov(ViewMethod::Ratio, ViewAov::RatioDenoised));
}

}  // namespace
}  // namespace penumbra
