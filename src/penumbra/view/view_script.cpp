#include "penumbra/view/view_script.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "penumbra/math/constants.h"
#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"

namespace penumbra {

std::optional<ViewMethod> ParseViewMethod(const std::string& name) {
  for (ViewMethod m : ViewMethods)
    if (name == ViewMethodName(m)) return m;
  return std::nullopt;
}

std::optional<ViewAov> ParseViewAov(const std::string& name) {
  static const char* const names[ViewAovCount] = {"colour",         "u",       "ratio-raw",
                                                  "ratio-denoised", "noise",   "filter-radius",
                                                  "probabilities",  "history", "albedo",
                                                  "normal",         "depth"};
  for (int k = 0; k < ViewAovCount; ++k)
    if (name == names[k]) return ViewAov(k);
  return std::nullopt;
}

namespace {

using nlohmann::json;

float Number(const json& j, const std::string& what) {
  if (!j.is_number()) throw std::invalid_argument("'" + what + "' must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::abs(v) > 1e30) throw std::invalid_argument("'" + what + "' must be finite");
  return float(v);
}

std::vector<float> Numbers(const json& j, const std::string& what, size_t count) {
  if (!j.is_array() || j.size() != count)
    throw std::invalid_argument("'" + what + "' must be an array of " + std::to_string(count) + " numbers");
  std::vector<float> v;
  for (const json& x : j) v.push_back(Number(x, what));
  return v;
}

Vec2f Pair(const json& j, const std::string& what) {
  const auto v = Numbers(j, what, 2);
  return {v[0], v[1]};
}

Vec3f Triple(const json& j, const std::string& what) {
  const auto v = Numbers(j, what, 3);
  return {v[0], v[1], v[2]};
}

int Integer(const json& j, const std::string& what, int lo, int hi) {
  if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi)
    throw std::invalid_argument("'" + what + "' must be an integer from " + std::to_string(lo) + " to " +
                                std::to_string(hi));
  return int(j.get<long long>());
}

bool Boolean(const json& j, const std::string& what) {
  if (!j.is_boolean()) throw std::invalid_argument("'" + what + "' must be true or false");
  return j.get<bool>();
}

void ParseSettings(const json& set, ScriptEvent& e) {
  if (!set.is_object()) throw std::invalid_argument("'set' must be an object");
  for (const auto& [key, value] : set.items()) {
    if (key == "method") {
      e.method = value.is_string() ? ParseViewMethod(value.get<std::string>()) : std::nullopt;
      if (!e.method)
        throw std::invalid_argument(
            "'method' must be ratio, stochastic, average-visibility, hard-shadow, "
            "analytic or reference");
    } else if (key == "aov") {
      e.aov = value.is_string() ? ParseViewAov(value.get<std::string>()) : std::nullopt;
      if (!e.aov) throw std::invalid_argument("'aov' is not a known AOV (docs/viewer.md)");
    } else if (key == "spp") e.spp = Integer(value, key, 1, 1024);
    else if (key == "denoise") e.denoise = Boolean(value, key);
    else if (key == "accumulate") e.accumulate = Boolean(value, key);
    else if (key == "exposure") e.exposure = Number(value, key);
    else throw std::invalid_argument("unknown setting '" + key + "'");
  }
}

ScriptEvent ParseEvent(const json& j, const Scene& scene) {
  if (!j.is_object()) throw std::invalid_argument("is not an object");
  if (!j.contains("frame")) throw std::invalid_argument("has no 'frame'");
  ScriptEvent e;
  e.frame = Integer(j["frame"], "frame", 0, 1 << 30);
  for (const auto& [key, value] : j.items()) {
    if (key == "frame") continue;
    else if (key == "orbit") e.orbit = Pair(value, key);
    else if (key == "pan") e.pan = Pair(value, key);
    else if (key == "look") e.look = Pair(value, key);
    else if (key == "dolly") e.dolly = Number(value, key);
    else if (key == "fly") e.fly = Triple(value, key);
    else if (key == "frame_scene") e.frameScene = Boolean(value, key);
    else if (key == "camera") {
      if (scene.cameras.empty()) throw std::invalid_argument("'camera': the scene has no cameras");
      e.camera = Integer(value, key, 0, int(scene.cameras.size()) - 1);
    } else if (key == "light") {
      if (scene.lights.empty()) throw std::invalid_argument("'light': the scene has no lights");
      e.light = Integer(value, key, 0, int(scene.lights.size()) - 1);
    } else if (key == "move") e.move = Triple(value, key);
    else if (key == "rotate") e.rotate = Pair(value, key);
    else if (key == "scale") {
      e.scale = Number(value, key);
      if (!(*e.scale > 0)) throw std::invalid_argument("'scale' must be positive");
    } else if (key == "colour") e.colour = Triple(value, key);
    else if (key == "intensity") e.intensity = Number(value, key);
    else if (key == "set") ParseSettings(value, e);
    else if (key == "key") {
      const std::string k = value.is_string() ? value.get<std::string>() : "";
      if (k != "P" && k != "E" && k != "H") throw std::invalid_argument("'key' must be \"P\", \"E\" or \"H\"");
      e.key = k[0];
    } else throw std::invalid_argument("unknown field '" + key + "'");
  }
  const bool lightEdit = e.move || e.rotate || e.scale || e.colour || e.intensity;
  if (lightEdit && !e.light) throw std::invalid_argument("a light edit needs 'light'");
  if (e.colour && std::min({e.colour->x, e.colour->y, e.colour->z}) < 0)
    throw std::invalid_argument("'colour' must not be negative");
  if (e.intensity && *e.intensity < 0) throw std::invalid_argument("'intensity' must not be negative");
  return e;
}

}  // namespace

ViewScript ViewScript::Load(const std::string& file, const Scene& scene) {
  return Parse(ReadInputText(file), file, scene);
}

ViewScript ViewScript::Parse(const std::string& text, const std::string& file, const Scene& scene) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file, std::string("the script is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("events") || !j["events"].is_array() || j.size() != 1)
    throw InputError(file, "a script is an object with one field, \"events\": an array");
  ViewScript script;
  for (size_t k = 0; k < j["events"].size(); ++k) try {
      script.events.push_back(ParseEvent(j["events"][k], scene));
    } catch (const std::invalid_argument& e) {
      throw InputError(file, "event " + std::to_string(k) + ": " + e.what());
    }
  return script;
}

void ApplyScriptEvent(const ScriptEvent& e, const Scene& scene, ViewState& state) {
  constexpr float Degrees = Pi / 180;
  if (e.camera) {
    const Camera& c = scene.cameras[*e.camera];
    state.camera = ViewCamera(c, PivotDistance(c, scene.boundsMin, scene.boundsMax));
  }
  if (e.orbit) state.camera.Orbit(e.orbit->x * Degrees, e.orbit->y * Degrees);
  if (e.look) state.camera.Look(e.look->x * Degrees, e.look->y * Degrees);
  if (e.pan) state.camera.Pan(e.pan->x, e.pan->y, state.height);
  if (e.dolly) state.camera.Dolly(*e.dolly);
  if (e.fly) state.camera.Fly(e.fly->x, e.fly->y, e.fly->z);
  if (e.frameScene) state.camera.Frame(scene.boundsMin, scene.boundsMax, float(state.width) / float(state.height));
  if (e.light) {
    LightEdit& edit = state.lights[*e.light];
    if (e.move) edit.translation += *e.move;
    if (e.rotate) {
      edit.yawDegrees += e.rotate->x;
      edit.pitchDegrees += e.rotate->y;
    }
    if (e.scale) edit.scale *= *e.scale;
    if (e.colour) edit.colour = *e.colour;
    if (e.intensity) edit.intensity = *e.intensity;
  }
  ViewSettings& s = state.settings;
  if (e.method) s.method = *e.method;
  if (e.spp) s.spp = *e.spp;
  if (e.denoise) s.denoise = *e.denoise;
  if (e.accumulate) s.accumulate = *e.accumulate;
  if (e.aov) s.aov = *e.aov;
  if (e.exposure) s.exposure = *e.exposure;
}

}  // namespace penumbra
