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

void TubeSilhouette(Vec3f q0, Vec3f q1, float radius, Vec3f* out) {
  const Vec3f axis = q1 - q0;
  const float length2 = LengthSquared(axis), r2 = radius * radius;
  // The point (the origin) relative to the axis: the offset v from the line, and where it lies.
  const float t = -Dot(q0, axis) / length2;
  const Vec3f v = -(q0 + axis * t);
  const float rho2 = LengthSquared(v);
  if (rho2 <= r2) {
    const Vec3f q = t < 0 ? q0 : q1;
    const float distance = Length(q);
    const float sinAlpha = std::min(radius / distance, 1.0f), cosAlpha = SafeSqrt((1 - sinAlpha) * (1 + sinAlpha));
    RegularPolygonAround(q / distance, cosAlpha, sinAlpha, SpherePolygonScale(sinAlpha * sinAlpha), out);
    for (int i = 0; i < DiskPolygonVertices; ++i) out[i] = out[i] * distance;
    return;
  }
  // The cylinder's tangent lines through the point touch it at r (cos(phi) v + sin(phi) s) / |v|
  // from the axis, cos(phi) = r / |v|, s = axis x v.
  const float rho = std::sqrt(rho2);
  const Vec3f unit = axis * (1 / std::sqrt(length2)), vUnit = v * (1 / rho);
  const Vec3f side = Cross(unit, vUnit);
  const float cosPhi = radius / rho, sinPhi = SafeSqrt((1 - cosPhi) * (1 + cosPhi));
  const Vec3f tangent = (vUnit * cosPhi + side * sinPhi) * radius;
  const Vec3f q[2] = {q0, q1};
  struct Arc {
    Vec3f m, u, w;
    float circle, beta;
  } arcs[2];
  for (int i = 0; i < 2; ++i) {
    // End i's silhouette circle: centre m, radius R, in the plane orthogonal to q; its outer arc
    // runs through u (away from the other end) between the two tangent points, at -beta, +beta.
    const float distance = Length(q[i]);
    const Vec3f qUnit = q[i] * (1 / distance);
    const float sinAlpha = std::min(radius / distance, 1.0f), cosAlpha = SafeSqrt((1 - sinAlpha) * (1 + sinAlpha));
    Arc& a = arcs[i];
    a.m = qUnit * (distance - radius * sinAlpha);
    a.circle = radius * cosAlpha;
    const Vec3f away = i == 0 ? -unit : unit;
    a.u = Normalize(away - qUnit * Dot(away, qUnit));
    a.w = Cross(qUnit, a.u);
    a.beta = TubeAcos(Dot(q[i] + tangent - a.m, a.u) / a.circle);
  }
  constexpr int ArcPoints = DiskPolygonVertices - 2;
  const int first = 2 + int(std::floor(10 * arcs[0].beta / (arcs[0].beta + arcs[1].beta) + 0.5f));
  const int count[2] = {first, ArcPoints - first};
  auto arcPoint = [&](int i, int j) {
    const Arc& a = arcs[i];
    const float n = float(count[i]);
    const float delta = 2 * a.beta / (n - 1), psi = -a.beta + delta * float(j);
    const float scale = j == 0 || float(j) == n - 1 ? a.circle : a.circle * ArcPush(delta, n);
    return a.m + (a.u * TubeCos(psi) + a.w * TubeSin(psi)) * scale;
  };
  // Arc 0, the middle of the line to arc 1, arc 1, the middle of the line back; counter-clockwise
  // about q (w = q x u), so the whole loop is: the points go in backwards.
  auto nearest = [](Vec3f a, Vec3f b) {  // the point of the segment a b nearest to the origin
    const Vec3f ab = b - a;
    return a + ab * Clamp(-Dot(a, ab) / LengthSquared(ab), 0, 1);
  };
  Vec3f loop[DiskPolygonVertices];
  int k = 0;
  for (int j = 0; j < count[0]; ++j) loop[k++] = arcPoint(0, j);
  loop[k++] = nearest(arcPoint(0, count[0] - 1), arcPoint(1, 0));
  for (int j = 0; j < count[1]; ++j) loop[k++] = arcPoint(1, j);
  loop[k++] = nearest(arcPoint(1, count[1] - 1), arcPoint(0, 0));
  for (k = 0; k < DiskPolygonVertices; ++k) out[k] = loop[DiskPolygonVertices - 1 - k];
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
  facingArea_ = area_;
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
  light.facingArea_ = light.area_;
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
  light.facingArea_ = Pi * radius * radius;
  light.planeTolerance_ = 1e-5f * radius + 1e-6f * Length(center);
  if (!std::isfinite(light.area_)) throw std::invalid_argument("light radius is out of range");
  return light;
}

AreaLight AreaLight::Tube(Vec3f p0, Vec3f p1, float radius, Vec3f radiance, std::string name) {
  if (!IsFinite(p0) || !IsFinite(p1)) throw std::invalid_argument("light end is not finite");
  CheckRadius(radius);
  CheckRadiance(radiance);
  const float length = Length(p1 - p0);
  if (!(length > 1e-6f * radius) || !std::isfinite(length))
    throw std::invalid_argument("a tube light's ends must differ (a tube of no length is a sphere)");
  AreaLight light;
  light.shape_ = LightShape::Tube;
  light.end_[0] = p0;
  light.end_[1] = p1;
  light.centroid_ = (p0 + p1) * 0.5f;
  light.radius_ = radius;
  light.radiance_ = radiance;
  light.name_ = std::move(name);
  light.area_ = TwoPi * radius * length + 4 * Pi * radius * radius;
  light.facingArea_ = 2 * radius * length + Pi * radius * radius;
  light.planeTolerance_ = 1e-5f * radius + 1e-6f * (Length(light.centroid_) + length);
  if (!std::isfinite(light.area_)) throw std::invalid_argument("light radius is out of range");
  return light;
}

Vec3f AreaLight::NearestOnSegment(Vec3f x) const {
  const Vec3f axis = end_[1] - end_[0];
  const float t = Clamp(Dot(x - end_[0], axis) / LengthSquared(axis), 0, 1);
  return end_[0] + axis * t;
}

int AreaLight::PolygonSeenFrom(Vec3f p, Vec3f* out) const {
  if (shape_ == LightShape::Tube) {
    if (!Faces(p)) return 0;
    TubeSilhouette(end_[0] - p, end_[1] - p, radius_, out);
    return DiskPolygonVertices;
  }
  if (Planar()) {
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
  if (shape_ == LightShape::Tube) return Length(p - NearestOnSegment(p)) > radius_ + planeTolerance_;
  const float d = Dot(normal_, p - vertices_[0]);
  return twoSided_ ? std::abs(d) > planeTolerance_ : d > planeTolerance_;
}

bool AreaLight::ReachesAbove(Vec3f p, Vec3f n) const {
  switch (shape_) {
    case LightShape::Sphere: return Dot(centroid_ - p, n) + radius_ > 0;
    case LightShape::Tube: return std::max(Dot(end_[0] - p, n), Dot(end_[1] - p, n)) + radius_ > 0;
    case LightShape::Disk: return Dot(centroid_ - p, n) + radius_ * SafeSqrt(1 - Sqr(Dot(n, normal_))) > 0;
    case LightShape::Polygon: break;
  }
  for (const Vec3f& v : vertices_)
    if (Dot(v - p, n) > 0) return true;
  return false;
}

Vec3f AreaLight::PointSeenFrom(Vec3f p) const {
  if (Planar()) return cells_ ? brightestCell_ : centroid_;
  const Vec3f centre = shape_ == LightShape::Tube ? NearestOnSegment(p) : centroid_;
  return centre + Normalize(p - centre) * radius_;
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
  if (shape_ == LightShape::Tube) {
    // Its silhouette's (a heuristic's weight: tubes are sampled by area).
    Vec3f v[DiskPolygonVertices];
    if (PolygonSeenFrom(p, v) == 0) return 0;
    float sum = 0;
    for (int i = 1; i + 1 < DiskPolygonVertices; ++i) sum += SphericalTriangleArea({0, 0, 0}, v[0], v[i], v[i + 1]);
    return sum;
  }
  float sum = 0;
  for (size_t i = 1; i + 1 < vertices_.size(); ++i)
    sum += SphericalTriangleArea(p, vertices_[0], vertices_[i], vertices_[i + 1]);
  return sum;
}

bool AreaLight::UseAreaSampling(float solidAngle) const {
  return shape_ == LightShape::Disk || shape_ == LightShape::Tube || solidAngle < SmallSolidAngle;
}

Vec3f AreaLight::EmittedFrom(Vec3f point, Vec3f wi) const {
  // A ray from outside meets a sphere or tube first on its emitting outside.
  if (!(!Planar() || twoSided_ || Dot(normal_, wi) < 0)) return Vec3f{0};
  return texture_ ? radiance_ * texture_->Radiance(UvAt(point)) : radiance_;
}

void AreaLight::SetTexture(std::shared_ptr<const LightTexture> texture) {
  if (texture && !rectangle_) throw std::invalid_argument("only a rectangle light can have a texture");
  texture_ = std::move(texture);
  cells_.reset();
  if (!texture_) return;
  const int nu = texture_->CellsU(), nv = texture_->CellsV();
  const Vec3f eu = (vertices_[1] - vertices_[0]) / float(nu), ev = (vertices_[3] - vertices_[0]) / float(nv);
  auto cells = std::make_shared<std::vector<AreaLight>>();
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const Vec3f c = vertices_[0] + eu * float(i) + ev * float(j);
      cells->push_back(
          AreaLight({c, c + eu, c + eu + ev, c + ev}, radiance_ * texture_->CellMean(i, j), twoSided_, name_));
    }
  float brightest = -1;
  for (const AreaLight& cell : *cells)
    if (Luminance(cell.Radiance()) > brightest) {
      brightest = Luminance(cell.Radiance());
      brightestCell_ = cell.Centroid();
    }
  cells_ = std::move(cells);
}

const std::vector<AreaLight>& AreaLight::TextureCells() const {
  static const std::vector<AreaLight> none;
  return cells_ ? *cells_ : none;
}

Vec2f AreaLight::UvAt(Vec3f point) const {
  const Vec3f d = point - vertices_[0], eu = vertices_[1] - vertices_[0], ev = vertices_[3] - vertices_[0];
  return {Dot(d, eu) / LengthSquared(eu), Dot(d, ev) / LengthSquared(ev)};
}

namespace {

// Ray-capsule intersection in double: near the silhouette the roots are nearly double, and the
// normal there sets the pdf d^2 / (A cos).
struct Vec3d {
  double x, y, z;
  explicit Vec3d(Vec3f v) : x(v.x), y(v.y), z(v.z) {}
  Vec3d(double a, double b, double c) : x(a), y(b), z(c) {}
  Vec3d operator+(Vec3d o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3d operator-(Vec3d o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
  double Dot(Vec3d o) const { return x * o.x + y * o.y + z * o.z; }
};

// The nearest positive root of |o + t w - c| = r (w unit), if the ray meets the sphere.
std::optional<double> IntersectSphere(Vec3d o, Vec3d w, Vec3d c, double r) {
  const Vec3d d = c - o;
  const double along = d.Dot(w), miss2 = d.Dot(d) - along * along;
  if (miss2 > r * r) return std::nullopt;
  const double h = std::sqrt(r * r - miss2);
  if (along - h > 0) return along - h;
  if (along + h > 0) return along + h;
  return std::nullopt;
}

// The nearest positive t where the ray o + t w (w unit) meets the capsule around a b.
std::optional<float> IntersectCapsule(Vec3f origin, Vec3f direction, Vec3f end0, Vec3f end1, float radius) {
  const Vec3d o(origin), w(direction), a(end0), b(end1);
  const double r = radius;
  std::optional<double> best;
  auto keep = [&](std::optional<double> t) {
    if (t && (!best || *t < *best)) best = t;
  };
  keep(IntersectSphere(o, w, a, r));
  keep(IntersectSphere(o, w, b, r));
  // The side: |(o + t w - a) x u| = r with u the unit axis, between the ends.
  const Vec3d axis = b - a;
  const double length = std::sqrt(axis.Dot(axis));
  const Vec3d u = axis * (1 / length);
  const Vec3d oa = o - a;
  const Vec3d wp = w - u * w.Dot(u), op = oa - u * oa.Dot(u);
  const double qa = wp.Dot(wp), qb = wp.Dot(op), qc = op.Dot(op) - r * r;
  const double disc = qb * qb - qa * qc;
  if (qa > 0 && disc >= 0) {
    const double root = std::sqrt(disc);
    for (const double t : {(-qb - root) / qa, (-qb + root) / qa}) {
      const double s = (oa + w * t).Dot(u);
      if (t > 0 && s >= 0 && s <= length) {
        keep(t);
        break;
      }
    }
  }
  if (!best) return std::nullopt;
  return float(*best);
}

}  // namespace

std::optional<float> AreaLight::Intersect(Vec3f p, Vec3f wi) const {
  if (shape_ == LightShape::Tube) {
    if (!Faces(p)) return std::nullopt;
    return IntersectCapsule(p, wi, end_[0], end_[1], radius_);
  }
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
  if (shape_ == LightShape::Tube) return SampleTube(p, u);
  if (!(omega > 0)) return std::nullopt;
  if (texture_) return SampleTextured(p, u, omega, nullptr);
  float pdf;
  const auto point = SamplePlanarPoint(p, u, omega, pdf);
  if (!point) return std::nullopt;
  return SampleTowards(p, *point, pdf);
}

std::optional<LightSample> AreaLight::SampleTextured(Vec3f p, Vec2f u, float omega,
                                                     const SphericalRectangle* rectangle) const {
  // The mixture: u.x < 1/2 picks the rectangle's own strategy, the rest the texture's.
  const bool byTexture = u.x >= 0.5f;
  const Vec2f v{std::min(byTexture ? 2 * u.x - 1 : 2 * u.x, OneMinusEpsilon), u.y};
  std::optional<Vec3f> point;
  if (byTexture) {
    float density;
    const Vec2f uv = texture_->Sample(v, density);
    if (density > 0) point = vertices_[0] + (vertices_[1] - vertices_[0]) * uv.x + (vertices_[3] - vertices_[0]) * uv.y;
  } else if (rectangle) {
    point = rectangle->Sample(v);
  } else {
    float pdf;
    point = SamplePlanarPoint(p, v, omega, pdf);
  }
  if (!point) return std::nullopt;
  auto s = SampleTowards(p, *point, 1);
  if (!s) return std::nullopt;
  s->pdf = TexturedPDF(s->wi, s->distance, *point, omega);
  if (!(s->pdf > 0)) return std::nullopt;
  return s;
}

float AreaLight::TexturedPDF(Vec3f wi, float distance, Vec3f point, float omega) const {
  const float cosLight = std::abs(Dot(normal_, wi));
  if (!(cosLight > 0)) return 0;
  const float perArea = distance * distance / (area_ * cosLight);  // area density 1 / A in solid angle
  const float own = UseAreaSampling(omega) ? perArea : 1 / omega;
  return 0.5f * own + 0.5f * texture_->Pdf(UvAt(point)) * perArea;
}

std::optional<Vec3f> AreaLight::SamplePlanarPoint(Vec3f p, Vec2f u, float omega, float& pdf) const {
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
  return point;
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
  return LightSample{point, wi, dist, EmittedFrom(point, wi), pdf};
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

std::optional<LightSample> AreaLight::SampleTube(Vec3f p, Vec2f u) const {
  // Uniform by area: the side with probability 2 pi r L / A, else a point of the sphere at
  // either end on that end's outer half. The density converts to solid angle by d^2 / cos.
  const Vec3f axis = end_[1] - end_[0];
  const float length = Length(axis);
  const Vec3f unit = axis * (1 / length);
  const Frame f = Frame::FromZ(unit);
  const float side = TwoPi * radius_ * length / area_;
  Vec3f point, normal;
  if (u.x < side) {
    const float t = u.x / side, phi = TwoPi * u.y;
    normal = f.x * std::cos(phi) + f.y * std::sin(phi);
    point = end_[0] + axis * t + normal * radius_;
  } else {
    normal = SampleUniformSphere({std::min((u.x - side) / (1 - side), OneMinusEpsilon), u.y});
    normal = f.FromLocal(normal);
    point = (Dot(normal, unit) > 0 ? end_[1] : end_[0]) + normal * radius_;
  }
  const Vec3f d = point - p;
  const float dist2 = LengthSquared(d);
  if (!(dist2 > 0)) return std::nullopt;
  const float dist = std::sqrt(dist2);
  const Vec3f wi = d / dist;
  const float cosLight = -Dot(normal, wi);
  // The far half faces away (and lies behind the near one): no sample.
  if (!(cosLight > 0)) return std::nullopt;
  return LightSample{point, wi, dist, radiance_, dist2 / (area_ * cosLight)};
}

float AreaLight::PDF(Vec3f p, Vec3f wi, float omega) const {
  if (!Faces(p)) return 0;
  if (shape_ == LightShape::Tube) {
    const auto t = Intersect(p, wi);
    if (!t) return 0;
    // The normal at the hit, in double (as the intersection).
    const Vec3d x = Vec3d(p) + Vec3d(wi) * double(*t), e0(end_[0]), axis = Vec3d(end_[1]) - e0;
    const double along = std::clamp((x - e0).Dot(axis) / axis.Dot(axis), 0.0, 1.0);
    const Vec3d radial = x - (e0 + axis * along);
    const float cosLight = float(std::abs(radial.Dot(Vec3d(wi))) / std::sqrt(radial.Dot(radial)));
    return cosLight > 0 ? (*t * *t) / (area_ * cosLight) : 0.0f;
  }
  if (shape_ == LightShape::Sphere) return Intersect(p, wi) ? 1 / (TwoPi * SphereCapOneMinusCos(p)) : 0.0f;
  const auto t = Intersect(p, wi);
  if (!t) return 0;
  if (!(omega > 0)) return 0;
  if (texture_) return TexturedPDF(wi, *t, p + wi * *t, omega);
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
  } else if (light.Shape() == LightShape::Disk || light.Shape() == LightShape::Tube) {
    solidAngle_ = 1;  // sampled by area: only its sign counts (SolidAngle())
  } else {
    solidAngle_ = light.SolidAngle(p);
  }
}

std::optional<LightSample> LightFromPoint::Sample(Vec2f u) const {
  if (!rectangle_) return light_.Sample(p_, u, solidAngle_);
  if (light_.Texture())
    return light_.Faces(p_) ? light_.SampleTextured(p_, u, solidAngle_, &*rectangle_) : std::nullopt;
  return light_.SampleTowards(p_, rectangle_->Sample(u), 1 / solidAngle_);
}

float LightFromPoint::PDF(Vec3f wi) const { return light_.PDF(p_, wi, solidAngle_); }

}  // namespace penumbra
