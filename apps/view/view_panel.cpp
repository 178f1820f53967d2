#include "view_panel.h"

#include <imgui.h>

#include <cstdio>

namespace penumbra {

namespace {

template <typename T, typename Name>
bool EnumCombo(const char* label, T& value, const T* values, int count, Name name) {
  bool changed = false;
  if (ImGui::BeginCombo(label, name(value))) {
    for (int k = 0; k < count; ++k) {
      const bool selected = values[k] == value;
      if (ImGui::Selectable(name(values[k]), selected)) {
        changed = !selected;
        value = values[k];
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

void MethodSection(ViewState& state) {
  ViewSettings& s = state.settings;
  EnumCombo("method", s.method, ViewMethods, int(std::size(ViewMethods)), ViewMethodName);
  const bool lightingPass = s.method != ViewMethod::Analytic && s.method != ViewMethod::Reference;
  if (lightingPass) {
    ImGui::SliderInt("spp", &s.spp, 1, 16);
    if (s.method == ViewMethod::Ratio || s.method == ViewMethod::Stochastic) ImGui::Checkbox("denoise", &s.denoise);
    ImGui::SameLine();
    ImGui::Checkbox("accumulate", &s.accumulate);
    static const SamplerKind samplers[] = {SamplerKind::BlueNoise, SamplerKind::Sobol, SamplerKind::White};
    EnumCombo("sampler", s.sampler, samplers, 3, SamplerKindName);
  }
  ImGui::SliderFloat("resolution scale", &s.resolutionScale, 0.25f, 1.0f, "%.2f");
  ViewAov aovs[ViewAovCount];
  int count = 0;
  for (int k = 0; k < ViewAovCount; ++k)
    if (HasAov(s.method, ViewAov(k))) aovs[count++] = ViewAov(k);
  EnumCombo("AOV", s.aov, aovs, count, ViewAovName);
  ImGui::SliderFloat("exposure", &s.exposure, -8, 8, "%.1f stops");
  if (lightingPass && ImGui::CollapsingHeader("denoiser")) {
    DenoiseOptions& d = s.denoiser;
    ImGui::SliderInt("radius", &d.radius, 0, MaxDenoiseRadius);
    ImGui::SliderFloat("noise scale", &d.noiseScale, 0, 4);
    ImGui::SliderFloat("accumulated noise scale", &d.accumulatedNoiseScale, 0, 4);
    ImGui::SliderInt("noise radius", &d.noiseRadius, 1, MaxNoiseRadius);
    ImGui::SliderInt("lines", &d.lineCount, 1, MaxNoiseLines);
    ImGui::SliderFloat("depth weight", &d.depthWeight, 0, 64);
    ImGui::SliderFloat("normal weight", &d.normalWeight, 0, 64);
    ImGui::SliderFloat("plane weight", &d.planeWeight, 0, 64);
    ImGui::SliderFloat("analytic weight", &d.analyticWeight, 0, 8);
  }
}

void CameraSection(const Scene& scene, ViewState& state, PanelActions& actions) {
  if (!ImGui::CollapsingHeader("camera", ImGuiTreeNodeFlags_DefaultOpen)) return;
  for (size_t k = 0; k < scene.cameras.size(); ++k) {
    if (k > 0) ImGui::SameLine();
    char label[64];
    std::snprintf(label, sizeof label, "%s##camera%zu", scene.cameras[k].name.c_str(), k);
    if (ImGui::Button(label)) actions.sceneCamera = int(k);
  }
  const Vec3f e = state.camera.Eye(), t = state.camera.Target();
  ImGui::Text("eye %.3f %.3f %.3f  target %.3f %.3f %.3f", e.x, e.y, e.z, t.x, t.y, t.z);
  actions.frameScene = ImGui::Button("frame scene (F)");
  ImGui::SameLine();
  actions.printCamera = ImGui::Button("print camera (C)");
  ImGui::SameLine();
  actions.saveCamera = ImGui::Button("save camera");
}

void LightSection(const Scene& scene, ViewState& state, int& selected) {
  if (scene.lights.empty() || !ImGui::CollapsingHeader("lights", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::BeginListBox("##lights", ImVec2(-1, 4.5f * ImGui::GetTextLineHeightWithSpacing()))) {
    for (size_t k = 0; k < scene.lights.size(); ++k) {
      char label[96];
      std::snprintf(label, sizeof label, "%zu: %s", k, scene.lights[k].Name().c_str());
      if (ImGui::Selectable(label, selected == int(k))) selected = int(k);
    }
    ImGui::EndListBox();
  }
  if (selected < 0 || selected >= int(state.lights.size())) return;
  LightEdit& edit = state.lights[selected];
  ImGui::DragFloat3("move", &edit.translation.x, 0.01f);
  ImGui::DragFloat("yaw", &edit.yawDegrees, 0.5f, -360, 360, "%.1f deg");
  ImGui::DragFloat("pitch", &edit.pitchDegrees, 0.5f, -360, 360, "%.1f deg");
  ImGui::DragFloat("size", &edit.scale, 0.01f, 0.01f, 100, "%.2fx", ImGuiSliderFlags_AlwaysClamp);
  ImGui::ColorEdit3("colour", &edit.colour.x);
  ImGui::DragFloat("intensity", &edit.intensity, 0.1f, 0, 1e6f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::Button("reset light")) edit = IdentityEdit(scene.lights[selected]);
  ImGui::TextDisabled("ctrl + left drag moves it in the view plane");
}

void StatsSection(const PanelInfo& info) {
  ImGui::Text("%.1f frames/s rendered, %.0f UI/s", info.renderFps, info.uiFps);
  if (!info.frame) return;
  const ViewFrame& f = *info.frame;
  ImGui::Text("%dx%d, frame %llu, %d accumulated, %.1f ms", f.display.width, f.display.height,
              static_cast<unsigned long long>(f.index), f.accumulated, f.milliseconds);
  if (!ImGui::CollapsingHeader("passes (ms)")) return;
  for (const PassTiming& pass : f.stats.passes) ImGui::Text("%-22s %8.2f", pass.name.c_str(), pass.milliseconds);
}

}  // namespace

PanelActions DrawPanel(const Scene& scene, const PanelInfo& info, ViewState& state, int& selectedLight) {
  PanelActions actions;
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("penumbra view", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  StatsSection(info);
  ImGui::Separator();
  MethodSection(state);
  CameraSection(scene, state, actions);
  LightSection(scene, state, selectedLight);
  ImGui::Separator();
  actions.savePng = ImGui::Button("save PNG (P)");
  ImGui::SameLine();
  actions.saveExr = ImGui::Button("save EXR (E)");
  ImGui::TextDisabled("H hides this panel, Esc quits");
  if (!info.message.empty()) ImGui::TextWrapped("%s", info.message.c_str());
  ImGui::End();
  return actions;
}

}  // namespace penumbra
