#include "penumbra/lights/area_light.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "penumbra/math/sampling.h"

namespace penumbra {

namespace {

Vec3f SampleUniformTriangle(Vec3f a, Vec3f b, Vec3f c, Vec2f u) {
  const float su = std::sqrt(u.x);
  return a * (1 - su) + b * (su * (1 - u.y)) + c * (su * u.y);
}

// The unit directions from the origin to a regular DiskPolygonVertices-gon around the unit axis
// w, at tan(beta) = k tan(alpha) from it (cos and sin of alpha given), counter-clockwise about -w.
void RegularPolygonAround(Vec3f w, float cosAlpha, float sinAlpha, float k, Vec3f* out) {
  const Frame f = Frame::FromZ(w);
  const float inverse = 1 / std::sqrt(cosAlpha * cosAlpha + k * k * sinAlpha * sinAlpha);
  const float along = cosAlpha * inverse, across = k * sinAlpha * inverse;
  const RegularPolygonAngles& angles = DiskPolygonAngles();
  for (int i = 0; i < DiskPolygonVertices; ++i)
    out[i] = w * along + (f.x * angles.cos[i] + f.y * angles.sin[i]) * across;
}

void CheckRadiance(Vec3f radiance) {
  if (!IsFinite(radiance) || radiance.x < 0 || radiance.y < 0 || radiance.z < 0)
    throw std::invalid_argument("light radiance must be finite and non-negative");
}

void CheckRadius(float radius) {
  if (!std::isfinite(radius) || !(radius > 0)) throw std::invalid_argument("light radius must be positive and finite");
}

}  // namespace

const RegularPolygonAngles& DiskPolygonAngles() {
  static const RegularPolygonAngles angles = [] {
    RegularPolygonAngles a;
    for (int i = 0; i < DiskPolygonVertices; ++i) {
      const double phi = -2 * 3.14159265358979323846 * i / DiskPolygonVertices;
      a.cos[i] = float(std::cos(phi));
      a.sin[i] = float(std::sin(phi));
    }
    return a;
  }();
  return angles;
}

AreaLight::AreaLight(std::vector<Vec3f> vertices, Vec3f radiance, bool twoSided, std::string name)
    : vertices_(std::move(vertices)), radiance_(radiance), twoSided_(twoSided), name_(std::move(name)) {
  const size_t n = vertices_.size();
  if (n < 3 || n > size_t(MaxPolygonVertices))
    throw std::invalid_argument("a polygon light needs 3 to " + std::to_string(MaxPolygonVertices) + " vertices");
  for (const Vec3f& v : vertices_)
    if (!IsFinite(v)) throw std::invalid_argument("light vertex is not finite");
  CheckRadiance(radiance_);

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
    // inner side of every edge (tests/lights/area_light_test.cpp, RejectsInvalidPolygons).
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

AreaLight AreaLight::Disk(Vec3f center, Vec3f normal, float radius, Vec3f radiance, bool twoSided, std::string name) {
  if (!IsFinite(center)) throw std::invalid_argument("light center is not finite");
  if (!IsFinite(normal) || !(Length(normal) > 0))
    throw std::invalid_argument("light normal must be finite and non-zero");
  CheckRadius(radius);
  CheckRadiance(radiance);
  AreaLight light;
  light.shape_ = LightShape::Disk;
  light.normal_ = Normalize(normal);
  light.centroid_ = center;
  light.radius_ = radius;
  light.radiance_ = radiance;
  light.twoSided_ = twoSided;
  light.name_ = std::move(name);
  light.area_ = Pi * radius * radius;
  light.planeTolerance_ = 1e-6f * (2 * radius + Length(center));
  // The regular polygon of equal area in the disk's plane, counter-clockwise about its normal.
  Vec3f directions[DiskPolygonVertices];
  RegularPolygonAround(-light.normal_, 0, 1, 1, directions);
  for (const Vec3f& d : directions) light.vertices_.push_back(center + d * (EqualAreaScale * radius));
  if (!(light.area_ > 0) || !std::isfinite(light.area_)) throw std::invalid_argument("light radius is out of range");
  return light;
}

AreaLight AreaLight::Sphere(Vec3f center, float radius, Vec3f radiance, std::string name) {
  if (!IsFinite(center)) throw std::invalid_argument("light center is not finite");
  CheckRadius(radius);
  CheckRadiance(radiance);
  AreaLight light;
  light.shape_ = LightShape::Sphere;
  light.centroid_ = center;
  light.radius_ = radius;
  light.radiance_ = radiance;
  light.name_ = std::move(name);
  light.area_ = 4 * Pi * radius * radius;
  light.planeTolerance_ = 1e-5f * radius + 1e-6f * Length(center);
  if (!std::isfinite(light.area_)) throw std::invalid_argument("light radius is out of range");
  return light;
}

int AreaLight::PolygonSeenFrom(Vec3f p, Vec3f* out) const {
  if (shape_ != LightShape::Sphere) {
    for (size_t i = 0; i < vertices_.size(); ++i) out[i] = vertices_[i] - p;
    return int(vertices_.size());
  }
  if (!Faces(p)) return 0;
  // The silhouette is a circle at alpha from the axis, sin(alpha) = r / d (SpherePolygonScale).
  const Vec3f d = centroid_ - p;
  const float distance = Length(d);
  const float sinAlpha = std::min(radius_ / distance, 1.0f);
  const float cosAlpha = SafeSqrt((1 - sinAlpha) * (1 + sinAlpha));
  RegularPolygonAround(d / distance, cosAlpha, sinAlpha, SpherePolygonScale(sinAlpha * sinAlpha), out);
  for (int i = 0; i < DiskPolygonVertices; ++i) out[i] = out[i] * distance;
  return DiskPolygonVertices;
}

bool AreaLight::Faces(Vec3f p) const {
  if (shape_ == LightShape::Sphere) return Length(p - centroid_) > radius_ + planeTolerance_;
  const float d = Dot(normal_, p - vertices_[0]);
  return twoSided_ ? std::abs(d) > planeTolerance_ : d > planeTolerance_;
}

bool AreaLight::ReachesAbove(Vec3f p, Vec3f n) const {
  switch (shape_) {
    case LightShape::Sphere: return Dot(centroid_ - p, n) + radius_ > 0;
    case LightShape::Disk: return Dot(centroid_ - p, n) + radius_ * SafeSqrt(1 - Sqr(Dot(n, normal_))) > 0;
    case LightShape::Polygon: break;
  }
  for (const Vec3f& v : vertices_)
    if (Dot(v - p, n) > 0) return true;
  return false;
}

Vec3f AreaLight::PointSeenFrom(Vec3f p) const {
  if (shape_ != LightShape::Sphere) return centroid_;
  return centroid_ + Normalize(p - centroid_) * radius_;
}

float AreaLight::SphereCapOneMinusCos(Vec3f p, Vec3f* axis) const {
  const Vec3f d = centroid_ - p;
  const float distance2 = LengthSquared(d);
  if (axis) *axis = d / std::sqrt(distance2);
  // 1 - cos(alpha) = sin^2 / (1 + cos), without the cancellation of 1 - sqrt(1 - sin^2).
  const float sin2 = std::min(radius_ * radius_ / distance2, 1.0f);
  return sin2 / (1 + SafeSqrt(1 - sin2));
}

float AreaLight::SolidAngle(Vec3f p) const {
  if (shape_ == LightShape::Sphere) return Faces(p) ? TwoPi * SphereCapOneMinusCos(p) : 0.0f;
  float sum = 0;
  for (size_t i = 1; i + 1 < vertices_.size(); ++i)
    sum += SphericalTriangleArea(p, vertices_[0], vertices_[i], vertices_[i + 1]);
  return sum;
}

bool AreaLight::UseAreaSampling(float solidAngle) const {
  return shape_ == LightShape::Disk || solidAngle < SmallSolidAngle;
}

Vec3f AreaLight::EmittedTowards(Vec3f wi) const {
  return (shape_ == LightShape::Sphere || twoSided_ || Dot(normal_, wi) < 0) ? radiance_ : Vec3f{0};
}

std::optional<float> AreaLight::Intersect(Vec3f p, Vec3f wi) const {
  if (shape_ == LightShape::Sphere) {
    // The nearer root of |p + t wi - c| = r; |d x wi| is the centre's distance from the ray.
    const Vec3f d = centroid_ - p;
    const float along = Dot(d, wi), miss2 = LengthSquared(Cross(d, wi));
    if (!(along > 0) || miss2 > radius_ * radius_) return std::nullopt;
    const float t = along - std::sqrt(radius_ * radius_ - miss2);
    if (!(t > 0)) return std::nullopt;
    return t;
  }
  const float denom = Dot(normal_, wi);
  if (denom == 0) return std::nullopt;
  const float t = Dot(normal_, vertices_[0] - p) / denom;
  if (!(t > 0)) return std::nullopt;
  const Vec3f x = p + wi * t;
  if (shape_ == LightShape::Disk) {
    if (LengthSquared(x - centroid_) > radius_ * radius_) return std::nullopt;
    return t;
  }
  const size_t n = vertices_.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec3f a = vertices_[i], b = vertices_[(i + 1) % n];
    if (Dot(Cross(b - a, x - a), normal_) < 0) return std::nullopt;
  }
  return t;
}

std::optional<LightSample> AreaLight::Sample(Vec3f p, Vec2f u, float omega) const {
  if (!Faces(p)) return std::nullopt;
  if (shape_ == LightShape::Sphere) return SampleSphere(p, u);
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
  if (shape_ == LightShape::Disk) {
    const Vec2f d = SampleUniformDiskConcentric(u);
    const Frame f = Frame::FromZ(normal_);
    point = centroid_ + (f.x * d.x + f.y * d.y) * radius_;
    pdf = -1;
  } else if (UseAreaSampling(omega)) {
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

std::optional<LightSample> AreaLight::SampleTowards(Vec3f p, Vec3f point, float pdf) const {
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

std::optional<LightSample> AreaLight::SampleSphere(Vec3f p, Vec2f u) const {
  // Uniform in the cap: 1 - cos(theta) = u.x (1 - cos(alpha)), pdf = 1 / (2 pi (1 - cos(alpha))).
  Vec3f axis;
  const float capOneMinusCos = SphereCapOneMinusCos(p, &axis);
  if (!(capOneMinusCos > 0)) return std::nullopt;
  const float oneMinusCos = u.x * capOneMinusCos;
  const float cosTheta = 1 - oneMinusCos, sinTheta = SafeSqrt(oneMinusCos * (2 - oneMinusCos));
  const float phi = TwoPi * u.y;
  const Vec3f wi =
      Normalize(Frame::FromZ(axis).FromLocal({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta}));
  // The nearer intersection along wi (grazing the silhouette: the tangent point).
  const Vec3f d = centroid_ - p;
  const float along = Dot(d, wi), miss2 = LengthSquared(Cross(d, wi));
  const float distance = along - SafeSqrt(radius_ * radius_ - miss2);
  if (!(distance > 0)) return std::nullopt;
  return LightSample{p + wi * distance, wi, distance, radiance_, 1 / (TwoPi * capOneMinusCos)};
}

float AreaLight::PDF(Vec3f p, Vec3f wi, float omega) const {
  if (!Faces(p)) return 0;
  if (shape_ == LightShape::Sphere) return Intersect(p, wi) ? 1 / (TwoPi * SphereCapOneMinusCos(p)) : 0.0f;
  const auto t = Intersect(p, wi);
  if (!t) return 0;
  if (!(omega > 0)) return 0;
  if (UseAreaSampling(omega)) {
    const float cosLight = std::abs(Dot(normal_, wi));
    return cosLight > 0 ? (*t * *t) / (area_ * cosLight) : 0;
  }
  return 1 / omega;
}

LightFromPoint::LightFromPoint(const AreaLight& light, Vec3f p) : light_(light), p_(p) {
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
