#include "penumbra/view/view_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "penumbra/math/constants.h"
#include "penumbra/temporal/camera_path.h"

namespace penumbra {

namespace {

constexpr Vec3f WorldUp{0, 1, 0};
// The highest elevation above or below the horizon an orbit or look may reach, so that
// the view never lines up with world up (LookAt would have no right axis).
constexpr float MaxElevation = 0.49f * Pi;

// 'offset' turned by 'azimuth' about world up and by 'elevation' towards it, with its
// elevation kept within MaxElevation.
Vec3f Turn(Vec3f offset, float azimuth, float elevation) {
  const float r = Length(offset);
  const float currentAzimuth = std::atan2(offset.x, offset.z);
  const float currentElevation = std::asin(Clamp(offset.y / r, -1, 1));
  const float a = currentAzimuth + azimuth;
  const float e = Clamp(currentElevation + elevation, -MaxElevation, MaxElevation);
  return Vec3f{std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)} * r;
}

}  // namespace

ViewCamera::ViewCamera(const Camera& camera, float pivotDistance)
    : exact_(camera), eye_(camera.position), target_(camera.position + camera.forward * pivotDistance), up_(camera.up),
      yfov_(camera.yfov) {}

Camera ViewCamera::Get() const {
  if (exact_) return *exact_;
  Camera c = LookAt(eye_, target_, up_, yfov_);
  c.name = "view";
  return c;
}

float ViewCamera::Distance() const { return Length(target_ - eye_); }

void ViewCamera::Touch() {
  if (!exact_) return;
  // From here on the camera is rebuilt from eye and target with world up: no roll.
  if (std::abs(Dot(Normalize(target_ - eye_), WorldUp)) < std::sin(MaxElevation)) up_ = WorldUp;
  exact_.reset();
}

void ViewCamera::Orbit(float azimuth, float elevation) {
  Touch();
  // The eye's offset from the target turns: towards the camera's right is a positive
  // azimuth of the offset about +y (atan2(x, z)), raising it a positive elevation.
  eye_ = target_ + Turn(eye_ - target_, azimuth, elevation);
}

void ViewCamera::Look(float azimuth, float elevation) {
  Touch();
  // The view direction turns: to the right is a negative azimuth about +y.
  target_ = eye_ + Turn(target_ - eye_, -azimuth, elevation);
}

void ViewCamera::Pan(float dx, float dy, int viewportHeight) {
  const Camera c = Get();
  Touch();
  // One pixel spans 2 d tan(yfov / 2) / H world units at the target's depth d.
  const float perPixel = 2 * Distance() * std::tan(0.5f * yfov_) / float(std::max(viewportHeight, 1));
  const Vec3f move = (c.right * -dx + c.up * dy) * perPixel;
  eye_ += move;
  target_ += move;
}

void ViewCamera::Dolly(float steps, float factor) {
  Touch();
  const float d = std::max(Distance() * std::pow(factor, steps), 1e-4f);
  eye_ = target_ - Normalize(target_ - eye_) * d;
}

void ViewCamera::Fly(float forward, float right, float up) {
  const Camera c = Get();
  Touch();
  const Vec3f move = c.forward * forward + c.right * right + WorldUp * up;
  eye_ += move;
  target_ += move;
}

void ViewCamera::Frame(Vec3f lo, Vec3f hi, float aspect) {
  const Camera c = Get();
  Touch();
  const Vec3f centre = (lo + hi) * 0.5f;
  const float radius = std::max(0.5f * Length(hi - lo), 1e-4f);
  // The narrower of the two fields of view decides: tan(hfov / 2) = aspect tan(yfov / 2).
  const float halfFov = std::atan(std::tan(0.5f * yfov_) * std::min(aspect, 1.0f));
  const float d = radius / std::sin(halfFov);
  target_ = centre;
  eye_ = centre - c.forward * d;
}

bool ViewCamera::operator==(const ViewCamera& o) const {
  auto same = [](Vec3f a, Vec3f b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  return exact_.has_value() == o.exact_.has_value() && same(eye_, o.eye_) && same(target_, o.target_) &&
         same(up_, o.up_) && yfov_ == o.yfov_;
}

float PivotDistance(const Camera& camera, Vec3f lo, Vec3f hi) {
  const Vec3f centre = (lo + hi) * 0.5f;
  const float along = Dot(centre - camera.position, camera.forward);
  return std::max(along, std::max(0.1f * Length(hi - lo), 1e-3f));
}

std::string CameraPathJson(const ViewCamera& camera) {
  auto array = [](Vec3f v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  nlohmann::json key;
  key["eye"] = array(camera.Eye());
  key["target"] = array(camera.Target());
  key["up"] = array(camera.Up());
  // In double, as CameraPath::Load converts back, so that the float field of view survives.
  key["yfov_degrees"] = double(camera.Yfov()) * 180 / std::numbers::pi;
  nlohmann::json path;
  path["keys"] = nlohmann::json::array({key});
  return path.dump(2) + "\n";
}

}  // namespace penumbra
