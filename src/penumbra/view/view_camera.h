#pragma once
// The viewer's camera and its mouse and keyboard controls (`penumbra view`, docs/viewer.md):
// an eye looking at a target (the orbit pivot), with world +y up (glTF's convention,
// docs/design.md section 3). Until a control moves it, it is exactly the scene camera it
// started from, so that an untouched view renders what `penumbra render` renders.
//
//   orbit: the eye turns about the target (azimuth about +y, elevation clamped below the poles)
//   look:  the target turns about the eye (the fly camera's right drag)
//   pan:   eye and target move in the image plane, a pixel of drag moving the target's depth
//          plane by one pixel
//   dolly: the eye moves towards the target by a factor per wheel step
//   fly:   eye and target move along the view, right and up axes
//   frame: the target becomes the centre of the scene's bounds, the eye backs off along the
//          view until the bounding sphere fits the narrower field of view

#include <optional>
#include <string>

#include "penumbra/scene/scene.h"

namespace penumbra {

class ViewCamera {
 public:
  ViewCamera() = default;
  // The scene camera 'camera', its pivot 'pivotDistance' ahead of it (> 0).
  ViewCamera(const Camera& camera, float pivotDistance);

  // The camera to render: the scene camera while untouched, else LookAt(eye, target, up, yfov).
  Camera Get() const;
  Vec3f Eye() const { return eye_; }
  Vec3f Target() const { return target_; }
  Vec3f Up() const { return up_; }
  float Yfov() const { return yfov_; }
  float Distance() const;
  bool Untouched() const { return exact_.has_value(); }

  // Angles in radians; positive azimuth turns the eye to its right around the target,
  // positive elevation raises it.
  void Orbit(float azimuth, float elevation);
  void Look(float azimuth, float elevation);
  // dx, dy in pixels of a viewport 'viewportHeight' pixels high (x right, y down).
  void Pan(float dx, float dy, int viewportHeight);
  // Moves the eye to distance * factor^steps from the target (steps > 0: closer).
  void Dolly(float steps, float factor = 0.85f);
  // Moves eye and target by 'forward', 'right' and 'up' world units along the view's axes.
  void Fly(float forward, float right, float up);
  // Frames the bounds [lo, hi] for an image of aspect width / height.
  void Frame(Vec3f lo, Vec3f hi, float aspect);

  bool operator==(const ViewCamera& other) const;

 private:
  void Touch();
  std::optional<Camera> exact_;
  Vec3f eye_{0, 0, 1}, target_{0, 0, 0}, up_{0, 1, 0};
  float yfov_ = 0.8f;
};

// The view's pivot distance for a scene camera: to the bounds' centre along the view, at
// least a tenth of the bounds' diagonal.
float PivotDistance(const Camera& camera, Vec3f lo, Vec3f hi);

// The camera as a camera-path file of one key (temporal/camera_path.h), which
// `penumbra render --camera-path` reads back to the same camera:
//   {"keys": [{"eye": [..], "target": [..], "up": [..], "yfov_degrees": ..}]}
std::string CameraPathJson(const ViewCamera& camera);

}  // namespace penumbra
