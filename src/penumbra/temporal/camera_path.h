#pragma once
// A camera path: key cameras in a JSON file, interpolated over the frames of a sequence
// (`penumbra render SCENE --camera-path PATH.json --frames K`; docs/temporal.md):
//
//   {"keys": [{"eye": [0, 1, 4], "target": [0, 1, 0], "up": [0, 1, 0], "yfov_degrees": 40},
//             {"eye": [1, 1, 4], "target": [0, 1, 0]}]}
//
// eye and target are required, up defaults to +y, yfov_degrees to the scene camera's. Frame
// f of K lies at t = f (n - 1) / (K - 1) along the n keys; eye, target, up and yfov are
// interpolated linearly between the two keys around t, and the camera's frame rebuilt from
// them (forward = target - eye, right = forward x up).

#include <string>
#include <vector>

#include "penumbra/scene/scene.h"

namespace penumbra {

struct CameraKey {
  Vec3f eye, target, up{0, 1, 0};
  float yfov = 0;  // radians
};

class CameraPath {
 public:
  // Throws InputError naming the file for a file that cannot be read, is not JSON, has no
  // keys, or a key that is incomplete, not finite, has eye = target, up along the view or a
  // field of view outside (0, 180) degrees. defaultYfov: for keys without yfov_degrees.
  static CameraPath Load(const std::string& file, float defaultYfov);
  explicit CameraPath(std::vector<CameraKey> keys);

  // The camera of frame 'frame' of a 'frames'-long sequence.
  Camera At(int frame, int frames) const;
  const std::vector<CameraKey>& Keys() const { return keys_; }

 private:
  std::vector<CameraKey> keys_;
};

// The camera looking from eye at target (nullopt-like failures throw std::invalid_argument).
Camera LookAt(Vec3f eye, Vec3f target, Vec3f up, float yfov);

}  // namespace penumbra
