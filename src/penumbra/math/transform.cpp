#include "penumbra/math/transform.h"

#include <cmath>

namespace penumbra {

Transform Transform::FromColumnMajor(const double* c) {
  Transform t;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) t.m[row * 4 + col] = c[col * 4 + row];
  return t;
}

Transform Transform::FromTRS(const double tr[3], const double q[4], const double s[3]) {
  // Rotation matrix of the unit quaternion (x, y, z, w), then scale columns, then translate.
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
                       2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                       2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  Transform t;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) t.m[row * 4 + col] = r[row * 3 + col] * s[col];
    t.m[row * 4 + 3] = tr[row];
  }
  return t;
}

Transform Transform::operator*(const Transform& b) const {
  Transform out;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += m[i * 4 + k] * b.m[k * 4 + j];
      out.m[i * 4 + j] = sum;
    }
  return out;
}

Vec3f Transform::Point(Vec3f p) const {
  double out[3];
  for (int i = 0; i < 3; ++i) out[i] = m[i * 4] * p.x + m[i * 4 + 1] * p.y + m[i * 4 + 2] * p.z + m[i * 4 + 3];
  return {float(out[0]), float(out[1]), float(out[2])};
}

Vec3f Transform::Vector(Vec3f v) const {
  double out[3];
  for (int i = 0; i < 3; ++i) out[i] = m[i * 4] * v.x + m[i * 4 + 1] * v.y + m[i * 4 + 2] * v.z;
  return {float(out[0]), float(out[1]), float(out[2])};
}

Vec3f Transform::Normal(Vec3f n) const {
  // Cofactor matrix of the linear part = det * inverse transpose; the scale drops out on normalising.
  auto a = [&](int r, int c) { return m[r * 4 + c]; };
  double cof[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof[r][c] = a(r1, c1) * a(r2, c2) - a(r1, c2) * a(r2, c1);
    }
  const double sign = Determinant3() < 0 ? -1.0 : 1.0;
  double out[3];
  for (int i = 0; i < 3; ++i) out[i] = sign * (cof[i][0] * n.x + cof[i][1] * n.y + cof[i][2] * n.z);
  return Normalize(Vec3f{float(out[0]), float(out[1]), float(out[2])});
}

double Transform::Determinant3() const {
  auto a = [&](int r, int c) { return m[r * 4 + c]; };
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

bool Transform::IsFinite() const {
  for (double v : m)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace penumbra
