#include "penumbra/lights/polygon_light.h"

#include <cmath>
#include <stdexcept>

#include "penumbra/math/sampling.h"

namespace penumbra {

namespace {

Vec3f SampleUniformTriangle(Vec3f a, Vec3f b, Vec3f c, Vec2f u) {
  const float su = std::sqrt(u.x);
  return a * (1 - su) + b * (su * (1 - u.y)) + c * (su * u.y);
}

}  // namespace

PolygonLight::PolygonLight(std::vector<Vec3f> vertices, Vec3f radiance, bool twoSided, std::string name)
    : vertices_(std::move(vertices)), radiance_(radiance), twoSided_(twoSided), name_(std::move(name)) {
  const size_t n = vertices_.size();
  if (n < 3 || n > size_t(MaxPolygonVertices))
    throw std::invalid_argument("a polygon light needs 3 to " + std::to_string(MaxPolygonVertices) + " vertices");
  for (const Vec3f& v : vertices_)
    if (!IsFinite(v)) throw std::invalid_argument("light vertex is not finite");
  if (!IsFinite(radiance_) || radiance_.x < 0 || radiance_.y < 0 || radiance_.z < 0)
    throw std::invalid_argument("light radiance must be finite and non-negative");

  // Newell's method: the area-weighted normal of the (planar) polygon.
  Vec3f sum{0};
  for (size_t i = 0; i < n; ++i) sum += Cross(vertices_[i], vertices_[(i + 1) % n]);
  const float twiceArea = Length(sum);
  float extent = 0;
  for (size_t i = 0; i < n; ++i) extent = std::max(extent, Length(vertices_[i] - vertices_[0]));
  if (!(twiceArea > 1e-12f * std::max(1.0f, extent * extent)))
    throw std::invalid_argument("light polygon has zero area");
  normal_ = sum / twiceArea;
  area_ = twiceArea / 2;
  // Float rounding of positions on the light's plane, relative to its size and place.
  planeTolerance_ = 1e-6f * (extent + Length(vertices_[0]));

  // Planar and convex, counter-clockwise about the normal.
  for (size_t i = 0; i < n; ++i) {
    if (std::abs(Dot(vertices_[i] - vertices_[0], normal_)) > 1e-4f * extent)
      throw std::invalid_argument("light polygon is not planar");
    const Vec3f e0 = vertices_[(i + 1) % n] - vertices_[i], e1 = vertices_[(i + 2) % n] - vertices_[(i + 1) % n];
    if (Dot(Cross(e0, e1), normal_) < -1e-6f * extent * extent)
      throw std::invalid_argument("light polygon is not convex");
    // Turns of one sign do not make a polygon convex. A pentagram (vertices 0 2 4 1 3 of a
    // pentagon) turns the same way at every vertex but winds twice, so its fan triangles overlap
    // and SolidAngle(), Sample() and PDF() would disagree. Convex: every vertex lies on the
    // inner side of every edge (tests/lights/polygon_light_test.cpp, RejectsInvalidPolygons).
    for (size_t j = 0; j < n; ++j)
      if (Dot(Cross(e0, vertices_[j] - vertices_[i]), normal_) < -1e-6f * extent * extent)
        throw std::invalid_argument("light polygon is not convex");
  }
  centroid_ = Vec3f{0};
  for (const Vec3f& v : vertices_) centroid_ += v;
  centroid_ = centroid_ / float(n);

  if (n == 4) {
    rectangle_ = true;
    for (size_t i = 0; i < 4; ++i) {
      const Vec3f e0 = vertices_[(i + 1) % 4] - vertices_[i], e1 = vertices_[(i + 3) % 4] - vertices_[i];
      if (std::abs(Dot(e0, e1)) > 1e-4f * Length(e0) * Length(e1)) rectangle_ = false;
    }
  }
}

bool PolygonLight::Faces(Vec3f p) const {
  const float d = Dot(normal_, p - vertices_[0]);
  return twoSided_ ? std::abs(d) > planeTolerance_ : d > planeTolerance_;
}

float PolygonLight::SolidAngle(Vec3f p) const {
  float sum = 0;
  for (size_t i = 1; i + 1 < vertices_.size(); ++i)
    sum += SphericalTriangleArea(p, vertices_[0], vertices_[i], vertices_[i + 1]);
  return sum;
}

bool PolygonLight::UseAreaSampling(float solidAngle) const { return solidAngle < SmallSolidAngle; }

Vec3f PolygonLight::EmittedTowards(Vec3f wi) const {
  return (twoSided_ || Dot(normal_, wi) < 0) ? radiance_ : Vec3f{0};
}

std::optional<float> PolygonLight::Intersect(Vec3f p, Vec3f wi) const {
  const float denom = Dot(normal_, wi);
  if (denom == 0) return std::nullopt;
  const float t = Dot(normal_, vertices_[0] - p) / denom;
  if (!(t > 0)) return std::nullopt;
  const Vec3f x = p + wi * t;
  const size_t n = vertices_.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3f a = vertices_[i], b = vertices_[(i + 1) % n];
    if (Dot(Cross(b - a, x - a), normal_) < 0) return std::nullopt;
  }
  return t;
}

std::optional<LightSample> PolygonLight::Sample(Vec3f p, Vec2f u, float omega) const {
  if (!Faces(p)) return std::nullopt;
  if (!(omega > 0)) return std::nullopt;
  const size_t triangles = vertices_.size() - 2;

  // Pick a fan triangle in proportion to its weight (area or solid angle), reusing u.x.
  auto pickTriangle = [&](auto weight, float total, float& ux) {
    float acc = 0;
    for (size_t i = 0; i < triangles; ++i) {
      const float w = weight(i);
      if (ux * total < acc + w || i + 1 == triangles) {
        ux = w > 0 ? Clamp((ux * total - acc) / w, 0, OneMinusEpsilon) : 0;
        return i;
      }
      acc += w;
    }
    return triangles - 1;
  };

  Vec3f point;
  float pdf;
  if (UseAreaSampling(omega)) {
    // Uniform by area; convert the area density to solid angle below.
    float ux = u.x;
    auto area = [&](size_t i) {
      return Length(Cross(vertices_[i + 1] - vertices_[0], vertices_[i + 2] - vertices_[0])) / 2;
    };
    const size_t i = pickTriangle(area, area_, ux);
    point = SampleUniformTriangle(vertices_[0], vertices_[i + 1], vertices_[i + 2], {ux, u.y});
    pdf = -1;
  } else if (rectangle_) {
    const SphericalRectangle rect(p, vertices_[0], vertices_[1] - vertices_[0], vertices_[3] - vertices_[0]);
    point = rect.Sample(u);
    pdf = 1 / omega;
  } else {
    float ux = u.x;
    auto solidAngle = [&](size_t i) {
      return SphericalTriangleArea(p, vertices_[0], vertices_[i + 1], vertices_[i + 2]);
    };
    const size_t i = pickTriangle(solidAngle, omega, ux);
    const auto s = SampleSphericalTriangle(p, vertices_[0], vertices_[i + 1], vertices_[i + 2], {ux, u.y});
    if (!s) return std::nullopt;
    point = s->point;
    pdf = 1 / omega;
  }

  return SampleTowards(p, point, pdf);
}

std::optional<LightSample> PolygonLight::SampleTowards(Vec3f p, Vec3f point, float pdf) const {
  const Vec3f d = point - p;
  const float dist2 = LengthSquared(d);
  if (!(dist2 > 0)) return std::nullopt;
  const float dist = std::sqrt(dist2);
  const Vec3f wi = d / dist;
  if (pdf < 0) {
    const float cosLight = std::abs(Dot(normal_, wi));
    if (!(cosLight > 0)) return std::nullopt;
    pdf = dist2 / (area_ * cosLight);
  }
  return LightSample{point, wi, dist, EmittedTowards(wi), pdf};
}

float PolygonLight::PDF(Vec3f p, Vec3f wi, float omega) const {
  if (!Faces(p)) return 0;
  const auto t = Intersect(p, wi);
  if (!t) return 0;
  if (!(omega > 0)) return 0;
  if (UseAreaSampling(omega)) {
    const float cosLight = std::abs(Dot(normal_, wi));
    return cosLight > 0 ? (*t * *t) / (area_ * cosLight) : 0;
  }
  return 1 / omega;
}

LightFromPoint::LightFromPoint(const PolygonLight& light, Vec3f p) : light_(light), p_(p) {
  if (!light.Faces(p)) return;
  if (light.IsRectangle()) {
    const auto& v = light.Vertices();
    rectangle_.emplace(p, v[0], v[1] - v[0], v[3] - v[0]);
    solidAngle_ = rectangle_->SolidAngle();
    if (light.UseAreaSampling(solidAngle_)) rectangle_.reset();
  } else {
    solidAngle_ = light.SolidAngle(p);
  }
}

std::optional<LightSample> LightFromPoint::Sample(Vec2f u) const {
  if (!rectangle_) return light_.Sample(p_, u, solidAngle_);
  return light_.SampleTowards(p_, rectangle_->Sample(u), 1 / solidAngle_);
}

float LightFromPoint::PDF(Vec3f wi) const { return light_.PDF(p_, wi, solidAngle_); }

}  // namespace penumbra
