#include "penumbra/temporal/camera_path.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "penumbra/util/error.h"
#include "penumbra/util/input_file.h"

namespace penumbra {

namespace {

Vec3f Lerp(Vec3f a, Vec3f b, float t) { return a + (b - a) * t; }

Vec3f ReadVector(const nlohmann::json& key, const char* name, size_t index) {
  const std::string where = "key " + std::to_string(index) + ": '" + name + "'";
  const auto it = key.find(name);
  if (it == key.end()) throw std::invalid_argument(where + " is missing");
  if (!it->is_array() || it->size() != 3) throw std::invalid_argument(where + " must be an array of 3 numbers");
  Vec3f v;
  float* out[3] = {&v.x, &v.y, &v.z};
  for (int c = 0; c < 3; ++c) {
    if (!(*it)[c].is_number()) throw std::invalid_argument(where + " must be an array of 3 numbers");
    *out[c] = (*it)[c].get<float>();
    if (!std::isfinite(*out[c])) throw std::invalid_argument(where + " is not finite");
  }
  return v;
}

}  // namespace

Camera LookAt(Vec3f eye, Vec3f target, Vec3f up, float yfov) {
  const Vec3f view = target - eye;
  if (!(Length(view) > 0)) throw std::invalid_argument("eye and target are the same point");
  Camera c;
  c.name = "path";
  c.position = eye;
  c.forward = Normalize(view);
  const Vec3f side = Cross(c.forward, up);
  if (!(Length(side) > 1e-6f * Length(up))) throw std::invalid_argument("up is zero or along the view direction");
  c.right = Normalize(side);
  c.up = Cross(c.right, c.forward);
  c.yfov = yfov;
  return c;
}

CameraPath::CameraPath(std::vector<CameraKey> keys) : keys_(std::move(keys)) {
  if (keys_.empty()) throw std::invalid_argument("a camera path needs at least one key");
}

CameraPath CameraPath::Load(const std::string& file, float defaultYfov) {
  const std::string text = ReadInputText(file);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, std::string("the camera path is not valid JSON: ") + e.what());
  }
  try {
    if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array())
      throw std::invalid_argument("a camera path is an object with an array \"keys\"");
    for (const auto& item : j.items())
      if (item.key() != "keys") throw std::invalid_argument("unknown field '" + item.key() + "'");
    const auto& list = j["keys"];
    if (list.empty()) throw std::invalid_argument("\"keys\" is empty");
    std::vector<CameraKey> keys;
    for (size_t k = 0; k < list.size(); ++k) {
      const auto& key = list[k];
      const std::string where = "key " + std::to_string(k);
      if (!key.is_object()) throw std::invalid_argument(where + " is not an object");
      for (const auto& item : key.items())
        if (item.key() != "eye" && item.key() != "target" && item.key() != "up" && item.key() != "yfov_degrees")
          throw std::invalid_argument(where + ": unknown field '" + item.key() + "'");
      CameraKey c;
      c.eye = ReadVector(key, "eye", k);
      c.target = ReadVector(key, "target", k);
      if (key.contains("up")) c.up = ReadVector(key, "up", k);
      c.yfov = defaultYfov;
      if (key.contains("yfov_degrees")) {
        if (!key["yfov_degrees"].is_number()) throw std::invalid_argument(where + ": 'yfov_degrees' must be a number");
        const double degrees = key["yfov_degrees"].get<double>();
        if (!(degrees > 0 && degrees < 180))
          throw std::invalid_argument(where + ": 'yfov_degrees' must be in (0, 180)");
        c.yfov = float(degrees * std::numbers::pi / 180);
      }
      try {
        LookAt(c.eye, c.target, c.up, c.yfov);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(where + ": " + e.what());
      }
      keys.push_back(c);
    }
    return CameraPath(std::move(keys));
  } catch (const std::invalid_argument& e) {
    throw InputError(file, e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, e.what());
  }
}

Camera CameraPath::At(int frame, int frames) const {
  if (keys_.size() == 1 || frames <= 1) {
    const CameraKey& k = keys_.front();
    return LookAt(k.eye, k.target, k.up, k.yfov);
  }
  const double t = double(frame) * double(keys_.size() - 1) / double(frames - 1);
  const size_t i = std::min(size_t(t), keys_.size() - 2);
  const float s = float(t - double(i));
  const CameraKey &a = keys_[i], &b = keys_[i + 1];
  // An interpolated up can turn along the view between valid keys: keep the earlier key's.
  const Vec3f eye = Lerp(a.eye, b.eye, s), target = Lerp(a.target, b.target, s);
  const float yfov = a.yfov + (b.yfov - a.yfov) * s;
  try {
    return LookAt(eye, target, Lerp(a.up, b.up, s), yfov);
  } catch (const std::invalid_argument&) {
    return LookAt(eye, target, a.up, yfov);
  }
}

}  // namespace penumbra
