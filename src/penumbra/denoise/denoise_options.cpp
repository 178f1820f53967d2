#include "penumbra/denoise/denoise_options.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "penumbra/util/error.h"

namespace penumbra {

namespace {

void CheckRange(const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument(std::string("denoise ") + name + " must be between " + std::to_string(lo) + " and " +
                                std::to_string(hi) + ", got " + std::to_string(value));
}

void CheckWeight(const char* name, float value) {
  if (!std::isfinite(value) || value < 0)
    throw std::invalid_argument(std::string("denoise ") + name + " must be a finite number >= 0, got " +
                                std::to_string(value));
}

}  // namespace

void DenoiseOptions::Validate() const {
  CheckRange("radius", radius, 1, MaxDenoiseRadius);
  CheckRange("noise_radius", noiseRadius, 2, MaxNoiseRadius);
  if (!(noiseScale > 0 && noiseScale <= 16))
    throw std::invalid_argument("denoise noise_scale must be in (0, 16], got " + std::to_string(noiseScale));
  if (!(accumulatedNoiseScale > 0 && accumulatedNoiseScale <= 16))
    throw std::invalid_argument("denoise accumulated_noise_scale must be in (0, 16], got " +
                                std::to_string(accumulatedNoiseScale));
  CheckRange("lines", lineCount, 1, MaxNoiseLines);
  CheckWeight("depth_weight", depthWeight);
  CheckWeight("normal_weight", normalWeight);
  CheckWeight("plane_weight", planeWeight);
  CheckWeight("analytic_weight", analyticWeight);
}

DenoiseOptions DenoiseOptionsFromJson(const nlohmann::json& object, const std::string& file) {
  const auto fail = [&](const std::string& problem) { throw InputError(file, "denoise: " + problem); };
  if (!object.is_object()) fail("must be an object");
  DenoiseOptions o;
  const auto readInt = [&](const std::string& key, int& value) {
    const nlohmann::json& v = object[key];
    if (!v.is_number_integer()) fail("\"" + key + "\" must be an integer");
    const int64_t n = v.get<int64_t>();
    // Range-checked here so that a huge value is not wrapped into a small one.
    if (n < -1000000 || n > 1000000) fail("\"" + key + "\" is out of range");
    value = int(n);
  };
  const auto readFloat = [&](const std::string& key, float& value) {
    const nlohmann::json& v = object[key];
    if (!v.is_number()) fail("\"" + key + "\" must be a number");
    value = v.get<float>();
  };
  for (const auto& [key, value] : object.items()) {
    if (key == "radius") readInt(key, o.radius);
    else if (key == "noise_radius") readInt(key, o.noiseRadius);
    else if (key == "noise_scale") readFloat(key, o.noiseScale);
    else if (key == "accumulated_noise_scale") readFloat(key, o.accumulatedNoiseScale);
    else if (key == "lines") readInt(key, o.lineCount);
    else if (key == "depth_weight") readFloat(key, o.depthWeight);
    else if (key == "normal_weight") readFloat(key, o.normalWeight);
    else if (key == "plane_weight") readFloat(key, o.planeWeight);
    else if (key == "analytic_weight") readFloat(key, o.analyticWeight);
    else
      fail("unknown key '" + key +
           "' (radius, noise_scale, accumulated_noise_scale, noise_radius, lines, depth_weight, normal_weight, "
           "plane_weight, "
           "analytic_weight)");
  }
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(file, e.what());
  }
  return o;
}

nlohmann::json DenoiseOptionsToJson(const DenoiseOptions& o) {
  return {{"radius", o.radius},
          {"noise_scale", o.noiseScale},
          {"accumulated_noise_scale", o.accumulatedNoiseScale},
          {"noise_radius", o.noiseRadius},
          {"lines", o.lineCount},
          {"depth_weight", o.depthWeight},
          {"normal_weight", o.normalWeight},
          {"plane_weight", o.planeWeight},
          {"analytic_weight", o.analyticWeight}};
}

}  // namespace penumbra
