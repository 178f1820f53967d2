#pragma once
// Affine 4x4 transforms (column vectors, row-major storage), as glTF node matrices.

#include <array>

#include "penumbra/math/vec.h"

namespace penumbra {

struct Transform {
  std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};  // m[row * 4 + col]

  static Transform FromColumnMajor(const double* c);
  static Transform FromTRS(const double t[3], const double r[4] /* quaternion x,y,z,w */, const double s[3]);
  Transform operator*(const Transform& b) const;

  Vec3f Point(Vec3f p) const;
  Vec3f Vector(Vec3f v) const;
  // Normals transform by the inverse transpose of the linear part.
  Vec3f Normal(Vec3f n) const;
  double Determinant3() const;
  bool IsFinite() const;
};

}  // namespace penumbra
