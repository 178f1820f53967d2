#pragma once
// Small value types for 2-D and 3-D vectors, and orthonormal frames.

#include <algorithm>
#include <cmath>

namespace penumbra {

struct Vec2f {
  float x = 0, y = 0;
  constexpr Vec2f() = default;
  constexpr Vec2f(float x_, float y_) : x(x_), y(y_) {}
  constexpr float operator[](int i) const { return i == 0 ? x : y; }
};
constexpr Vec2f operator+(Vec2f a, Vec2f b) { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2f operator-(Vec2f a, Vec2f b) { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2f operator*(Vec2f a, float s) { return {a.x * s, a.y * s}; }
constexpr Vec2f operator*(float s, Vec2f a) { return {a.x * s, a.y * s}; }

struct Vec3f {
  float x = 0, y = 0, z = 0;
  constexpr Vec3f() = default;
  constexpr Vec3f(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
  constexpr explicit Vec3f(float s) : x(s), y(s), z(s) {}
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  // clang-format off
  constexpr Vec3f& operator+=(Vec3f b) { x += b.x; y += b.y; z += b.z; return *this; }
  constexpr Vec3f& operator-=(Vec3f b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
  constexpr Vec3f& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
  constexpr Vec3f& operator*=(Vec3f b) { x *= b.x; y *= b.y; z *= b.z; return *this; }
  // clang-format on
};
constexpr Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3f operator*(Vec3f a, Vec3f b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
constexpr Vec3f operator*(Vec3f a, float s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3f operator*(float s, Vec3f a) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3f operator/(Vec3f a, float s) { return a * (1.0f / s); }
constexpr Vec3f operator/(Vec3f a, Vec3f b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }

constexpr float Dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3f Cross(Vec3f a, Vec3f b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float Length(Vec3f a) { return std::sqrt(Dot(a, a)); }
constexpr float LengthSquared(Vec3f a) { return Dot(a, a); }
inline Vec3f Normalize(Vec3f a) { return a / Length(a); }
inline Vec3f Min(Vec3f a, Vec3f b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3f Max(Vec3f a, Vec3f b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
constexpr float MaxComponent(Vec3f a) { return std::max(a.x, std::max(a.y, a.z)); }
inline bool IsFinite(Vec3f a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
constexpr Vec3f Lerp(float t, Vec3f a, Vec3f b) { return a * (1 - t) + b * t; }
// Rec.709 luminance of a linear RGB triple.
constexpr float Luminance(Vec3f rgb) { return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z; }

inline float Clamp(float v, float lo, float hi) { return std::min(std::max(v, lo), hi); }
inline float SafeSqrt(float v) { return std::sqrt(std::max(v, 0.0f)); }
inline float SafeAcos(float v) { return std::acos(Clamp(v, -1.0f, 1.0f)); }
inline float Sqr(float v) { return v * v; }

// Angle between two unit vectors, accurate also for nearly parallel ones.
inline float AngleBetween(Vec3f a, Vec3f b) {
  if (Dot(a, b) < 0) return 3.14159265358979323846f - 2 * std::asin(Clamp(Length(a + b) / 2, -1, 1));
  return 2 * std::asin(Clamp(Length(b - a) / 2, -1, 1));
}

// Orthonormal frame (x, y, z). ToLocal maps world vectors into the frame, FromLocal back.
struct Frame {
  Vec3f x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};

  // A frame around the unit vector n (Duff et al. 2017, "Building an orthonormal basis, revisited").
  static Frame FromZ(Vec3f n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    Frame f;
    f.x = {1 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    f.y = {b, sign + n.y * n.y * a, -n.y};
    f.z = n;
    return f;
  }
  // A frame with z = n and x along the part of t orthogonal to n (t must not be parallel to n).
  static Frame FromZX(Vec3f n, Vec3f t) {
    Frame f;
    f.z = n;
    f.x = Normalize(t - n * Dot(n, t));
    f.y = Cross(n, f.x);
    return f;
  }
  Vec3f ToLocal(Vec3f v) const { return {Dot(v, x), Dot(v, y), Dot(v, z)}; }
  Vec3f FromLocal(Vec3f v) const { return x * v.x + y * v.y + z * v.z; }
};

}  // namespace penumbra
