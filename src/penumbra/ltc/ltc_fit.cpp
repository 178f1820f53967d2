#include "penumbra/ltc/ltc_fit.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "penumbra/ltc/nelder_mead.h"
#include "penumbra/math/constants.h"

namespace penumbra {
namespace {

BsdfParams LobeParams(float roughness) {
  BsdfParams p;
  p.diffuse = Vec3f(0);
  p.f0 = Vec3f(1);
  p.f90 = Vec3f(1);
  p.alpha = std::max(roughness * roughness, MinGgxAlpha);  // as BsdfParams::FromMetallicRoughness
  return p;
}

// The centre of stratum (i, j) of an n x n grid: the fit's objective is a fixed quadrature,
// so Nelder-Mead sees a deterministic function of the parameters (as in LTC 2016's code).
Vec2f StratumCentre(int i, int j, int n) { return {(float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n)}; }

double Cube(double v) { return v * v * v; }

}  // namespace

GgxCosLobe::GgxCosLobe(float roughness, float cosThetaO) : bsdf_(LobeParams(roughness)) {
  const float c = Clamp(cosThetaO, LtcMinFitCosTheta, 1);
  wo_ = {SafeSqrt(1 - c * c), 0, c};
}

float GgxCosLobe::Evaluate(Vec3f wi) const { return bsdf_.EvalSpecular(wo_, wi).x * std::max(wi.z, 0.0f); }

float GgxCosLobe::PDF(Vec3f wi) const { return bsdf_.SpecularPDF(wo_, wi); }

std::optional<Vec3f> GgxCosLobe::Sample(Vec2f u) const {
  // The specular branch of Bsdf::Sample: reflect wo about a visible normal.
  const Vec3f h = Ggx{Alpha()}.SampleVisibleNormal(wo_, u);
  const Vec3f wi = h * (2 * Dot(wo_, h)) - wo_;
  if (wi.z <= 0) return std::nullopt;
  return Normalize(wi);
}

LobeAlbedo ComputeLobeAlbedo(const GgxCosLobe& lobe, int n) {
  const Vec3f wo = lobe.Wo();
  double magnitude = 0, fresnel = 0;
  double average[3] = {0, 0, 0};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::optional<Vec3f> wi = lobe.Sample(StratumCentre(i, j, n));
      if (!wi) continue;
      const float pdf = lobe.PDF(*wi);
      if (!(pdf > 0)) continue;
      const double weight = double(lobe.Evaluate(*wi)) / double(pdf);
      // The Schlick weight (1 - wo.h)^5 of the LTC fitting code's Fresnel term.
      const float woh = Clamp(Dot(wo, Normalize(wo + *wi)), 0, 1);
      magnitude += weight;
      fresnel += weight * std::pow(1.0 - double(woh), 5.0);
      for (int k = 0; k < 3; ++k) average[k] += weight * (*wi)[k];
    }
  const double count = double(n) * double(n);
  const double len = std::sqrt(average[0] * average[0] + average[1] * average[1] + average[2] * average[2]);
  const Vec3f averageDirection =
      len > 0 ? Vec3f(float(average[0] / len), float(average[1] / len), float(average[2] / len)) : Vec3f(0, 0, 1);
  return {magnitude / count, fresnel / count, averageDirection};
}

LtcFitError::LtcFitError(const GgxCosLobe& lobe, double magnitude, int n) : lobe_(lobe), magnitude_(magnitude), n_(n) {
  brdfSamples_.reserve(size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (const std::optional<Vec3f> wi = lobe.Sample(StratumCentre(i, j, n)))
        brdfSamples_.push_back({*wi, lobe.Evaluate(*wi), lobe.PDF(*wi)});
}

double LtcFitError::operator()(const Ltc& ltc) const {
  // LTC 2016, Sec. 4: E = integral of |f cos - A D|^3, estimated with both sampling strategies
  // and the balance heuristic: the sum over both sample sets of g / (pdf_ltc + pdf_brdf).
  double error = 0;
  auto add = [&](Vec3f wi, double f, double pdfBrdf) {
    const double d = ltc.Evaluate(wi);
    const double denominator = d + pdfBrdf;
    if (denominator > 0) error += Cube(std::abs(f - magnitude_ * d)) / denominator;
  };
  // Sample the LTC (same strata as the BRDF's samples).
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i) {
      const Vec3f wi = ltc.Sample(StratumCentre(i, j, n_)).w;
      add(wi, lobe_.Evaluate(wi), lobe_.PDF(wi));
    }
  // Sample the BRDF (samples below the horizon contribute nothing and were dropped).
  for (const BrdfSample& s : brdfSamples_) add(s.wi, s.f, s.pdf);
  return error / (double(n_) * double(n_));
}

std::vector<std::array<Vec3f, 4>> LtcFitPolygons(Vec3f peak, float width) {
  std::vector<std::array<Vec3f, 4>> lights;
  // A square of half-size 'half' at distance 1 in direction d, facing the origin and
  // counter-clockwise seen from it.
  auto square = [&](Vec3f d, float half) {
    const Frame f = Frame::FromZ(-d);
    const Vec3f u = f.x * half, v = f.y * half;
    lights.push_back({d - u - v, d + u - v, d + u + v, d - u + v});
  };
  // Around the lobe's peak, at its own scale: squares centred on it, and a 5 x 5 grid of
  // squares in its tangent plane (x towards the normal's side, y across).
  {
    const Vec3f x = Normalize(Cross(Vec3f{0, 1, 0}, peak)), y{0, 1, 0};
    for (float half : {0.5f, 1.0f, 2.0f, 4.0f}) square(peak, half * width);
    for (int a = -2; a <= 2; ++a)
      for (int b = 0; b <= 2; ++b)  // the lobe is symmetric in y
        if (a != 0 || b != 0) square(Normalize(peak + x * (float(a) * width) + y * (float(b) * width)), 0.5f * width);
  }
  for (float half : {0.1f, 0.3f, 0.7f}) {
    square({0, 0, 1}, half);
    for (float elevation : {0.0f, 15.0f, 30.0f, 45.0f, 60.0f, 75.0f})  // degrees above the horizon
      for (int k = 0; k <= 6; ++k) {
        const float theta = (90 - std::max(elevation, 2.0f)) * Pi / 180, phi = float(k) * Pi / 6;
        square({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)}, half);
      }
  }
  // The whole sky (a ceiling 10 times wider than high), counter-clockwise seen from below.
  lights.push_back({Vec3f{-10, -10, 1}, Vec3f{-10, 10, 1}, Vec3f{10, 10, 1}, Vec3f{10, -10, 1}});
  return lights;
}

namespace {

// Whether direction w passes through the convex polygon that winds counter-clockwise seen
// from the origin: on the inner side of every edge's plane through the origin.
bool InsideCone(const std::array<Vec3f, 4>& edgeNormals, Vec3f w) {
  for (const Vec3f& e : edgeNormals)
    if (Dot(e, w) < 0) return false;
  return true;
}

}  // namespace

LtcPolygonFitError::LtcPolygonFitError(const GgxCosLobe& lobe, const LobeAlbedo& albedo, int n, bool cosineMixture)
    : cosineMixture_(cosineMixture) {
  const double magnitude = albedo.magnitude;
  // The lobe's width: about alpha (radians) for a narrow lobe.
  const float width = Clamp(0.7f * lobe.Alpha(), 0.01f, 0.3f);
  const std::vector<std::array<Vec3f, 4>> polygons = LtcFitPolygons(albedo.averageDirection, width);
  std::vector<std::array<Vec3f, 4>> edges(polygons.size());
  for (size_t k = 0; k < polygons.size(); ++k)
    for (int e = 0; e < 4; ++e) edges[k][e] = Cross(polygons[k][(e + 1) % 4], polygons[k][e]);  // inward
  // The true integrals: stratified visible-normal samples (at stratum centres, deterministic).
  std::vector<double> sums(polygons.size(), 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::optional<Vec3f> wi = lobe.Sample(StratumCentre(i, j, n));
      if (!wi) continue;
      const float pdf = lobe.PDF(*wi);
      if (!(pdf > 0)) continue;
      const double value = double(lobe.Evaluate(*wi)) / double(pdf);
      for (size_t k = 0; k < polygons.size(); ++k)
        if (InsideCone(edges[k], *wi)) sums[k] += value;
    }
  const double scale = 1 / (double(n) * double(n) * std::max(magnitude, 1e-12));
  for (size_t k = 0; k < polygons.size(); ++k) {
    const double truth = sums[k] * scale;
    const double cosine = ClampedCosineIntegral(polygons[k].data(), 4, false, EdgeForm::Exact);
    lights_.push_back({polygons[k], truth, cosine, 1 / ((truth + 0.005) * (truth + 0.005))});
  }
}

double LtcPolygonFitError::operator()(const Ltc& ltc, double* cosineWeight) const {
  // U_k = a_k + w b_k with a_k = I_ltc / H - T_k (the error without the cosine) and
  // b_k = I_cos - I_ltc / H; the weighted least-squares w is -sum(c a b) / sum(c b^2).
  const double inverseH = 1 / std::max(double(ltc.HorizonFraction()), 1e-6);
  double aa = 0, ab = 0, bb = 0;
  for (const Light& l : lights_) {
    const double u = ltc.PolygonIntegral(l.vertices.data(), 4, false, EdgeForm::Exact) * inverseH;
    const double a = u - l.truth, b = l.cosine - u;
    aa += l.weight * a * a, ab += l.weight * a * b, bb += l.weight * b * b;
  }
  double w = 0;
  if (cosineMixture_ && bb > 0) w = std::clamp(-ab / bb, 0.0, 1.0);
  if (cosineWeight) *cosineWeight = w;
  return (aa + 2 * w * ab + w * w * bb) / double(lights_.size());
}

const char* LtcObjectiveName(LtcObjective objective) {
  switch (objective) {
    case LtcObjective::Paper: return "paper";
    case LtcObjective::Polygons: return "polygons";
    case LtcObjective::PolygonsLtcOnly: return "polygons-ltc";
  }
  return "?";
}

const char* LtcFrameName(LtcFrame frame) {
  switch (frame) {
    case LtcFrame::Fitted: return "fitted";
    case LtcFrame::Average: return "average";
    case LtcFrame::Normal: return "normal";
  }
  return "?";
}

LtcMatrix LtcParameters::Matrix() const {
  // M = [X T2 Z] S with Z = (sin phi, 0, cos phi), X = (cos phi, 0, -sin phi) and
  // S = [[m11, 0, m13], [0, m22, 0], [0, 0, 1]]: M x = m11 X, M y = m22 T2, M z = m13 X + Z.
  const double c = std::cos(phi), s = std::sin(phi);
  LtcMatrix m;
  m.m11 = float(m11 * c);
  m.m13 = float(m13 * c + s);
  m.m22 = float(m22);
  m.m31 = float(-m11 * s);
  m.m33 = float(-m13 * s + c);
  return m;
}

namespace {

// Nelder-Mead with restarts from the best point (a collapsed simplex is rebuilt with the
// initial steps); stops when a restart no longer improves by the relative tolerance.
template <int N, typename F>
std::array<double, N> MinimizeWithRestarts(F&& f, std::array<double, N> x, const std::array<double, N>& step,
                                           const LtcFitOptions& options, double& best, int& evaluations) {
  best = HUGE_VAL;
  for (int run = 0; run <= options.restarts; ++run) {
    const NelderMeadResult<N> r =
        MinimizeNelderMead<N>(f, x, step, options.maxEvaluations, options.tolerance, 0, options.parameterTolerance);
    evaluations += r.evaluations;
    const bool improved = r.value < best * (1 - options.tolerance);
    if (r.value < best) best = r.value, x = r.x;
    if (!improved) break;
  }
  return x;
}

// Rounds to float: the table stores floats, and the next entry starts from this one.
LtcParameters RoundToFloat(LtcParameters p) {
  p.m11 = float(p.m11), p.m22 = float(p.m22), p.m13 = float(p.m13), p.phi = float(p.phi);
  return p;
}

}  // namespace

namespace {

// Minimises error(LtcParameters) from 'start' over the parameters the frame leaves free (see
// ltc_fit.h): ln m11, ln m22 (positive, and relative steps suit scales from 1e-3 at roughness
// 0 to 1), m13 and phi; only ln m11 = ln m22 where 'isotropic'.
template <typename E>
LtcParameters MinimizeOverParameters(const E& error, const LtcParameters& start, bool isotropic,
                                     const LtcFitOptions& options, double& best, int& evaluations) {
  const double step13 = 0.05 * std::max(std::abs(start.m13), std::sqrt(start.m11 * start.m22));
  constexpr double stepLog = 0.05, stepPhi = 0.02;
  LtcParameters p = start;
  if (isotropic) {
    // theta_o = 0: the lobe is rotationally symmetric about N.
    p.m13 = 0, p.phi = 0;
    auto f = [&](const std::array<double, 1>& x) {
      LtcParameters q = p;
      q.m11 = q.m22 = std::exp(x[0]);
      return error(q);
    };
    const auto x = MinimizeWithRestarts<1>(f, {std::log(start.m11)}, {stepLog}, options, best, evaluations);
    p.m11 = p.m22 = std::exp(x[0]);
  } else if (options.frame == LtcFrame::Fitted) {
    auto f = [&](const std::array<double, 4>& x) { return error({std::exp(x[0]), std::exp(x[1]), x[2], x[3]}); };
    const auto x = MinimizeWithRestarts<4>(f, {std::log(start.m11), std::log(start.m22), start.m13, start.phi},
                                           {stepLog, stepLog, step13, stepPhi}, options, best, evaluations);
    p = {std::exp(x[0]), std::exp(x[1]), x[2], x[3]};
  } else {
    auto f = [&](const std::array<double, 3>& x) { return error({std::exp(x[0]), std::exp(x[1]), x[2], start.phi}); };
    const auto x = MinimizeWithRestarts<3>(f, {std::log(start.m11), std::log(start.m22), start.m13},
                                           {stepLog, stepLog, step13}, options, best, evaluations);
    p = {std::exp(x[0]), std::exp(x[1]), x[2], start.phi};
  }
  return RoundToFloat(p);
}

LtcParameters Sanitised(LtcParameters p, const LtcFitOptions& options, const LobeAlbedo& albedo) {
  p = RoundToFloat(p);
  p.m11 = std::max(p.m11, 1e-7);
  p.m22 = std::max(p.m22, 1e-7);
  if (options.frame == LtcFrame::Normal) p.phi = 0;
  if (options.frame == LtcFrame::Average)
    p.phi = std::atan2(double(albedo.averageDirection.x), double(albedo.averageDirection.z));
  return p;
}

}  // namespace

LtcFitResult FitLtc(float roughness, float cosThetaO, const LtcParameters& startIn, bool isotropic,
                    const LtcFitOptions& options) {
  const GgxCosLobe lobe(roughness, cosThetaO);
  const LobeAlbedo albedo = ComputeLobeAlbedo(lobe, options.albedoSamples);
  LtcFitResult result;
  result.magnitude = albedo.magnitude;
  result.fresnel = albedo.fresnel;
  const LtcParameters start = Sanitised(startIn, options, albedo);

  // LTC 2016's fit, from the warm start.
  const LtcFitError paperObjective(lobe, albedo.magnitude, options.fitSamples);
  auto paperError = [&](const LtcParameters& p) { return paperObjective(RoundToFloat(p).ToLtc()); };
  double paperBest = 0;
  const LtcParameters paperFit =
      MinimizeOverParameters(paperError, start, isotropic, options, paperBest, result.evaluations);
  if (options.objective == LtcObjective::Paper) {
    result.params = paperFit;
    result.error = paperBest;
    return result;
  }

  // The polygon error, from two starts (the paper's fit and the warm start, i.e. the
  // neighbouring entry's polygon fit): the better result.
  const LtcPolygonFitError polygonObjective(lobe, albedo, options.polygonSamples,
                                            options.objective == LtcObjective::Polygons);
  auto polygonError = [&](const LtcParameters& p) { return polygonObjective(RoundToFloat(p).ToLtc()); };
  result.error = HUGE_VAL;
  for (const LtcParameters& from : {paperFit, start}) {
    double best = 0;
    const LtcParameters p = MinimizeOverParameters(polygonError, from, isotropic, options, best, result.evaluations);
    if (best < result.error) result.error = best, result.params = p;
  }
  polygonObjective(result.params.ToLtc(), &result.cosineWeight);
  result.cosineWeight = float(result.cosineWeight);
  return result;
}

LtcFitResult FitLtcEntry(int i, int j, const LtcParameters& start, const LtcFitOptions& options) {
  return FitLtc(LtcTableRoughness(i, options.size), LtcTableFitCosTheta(j, options.size), start, j == 0, options);
}

std::vector<LtcFitResult> FitLtcTable(const LtcFitOptions& options, const std::function<void()>& progress) {
  const int n = options.size;
  if (n < 2) throw std::invalid_argument("the LTC table needs at least 2 x 2 entries");
  std::vector<LtcFitResult> table(size_t(n) * n);
  auto done = [&] {
    if (progress) progress();
  };
  // Walk theta_o = 0 from roughness 1 down, each entry warm-started from the rougher one
  // (the identity, the clamped cosine, is the start at roughness 1).
  LtcParameters start;
  for (int i = n - 1; i >= 0; --i) {
    table[size_t(i) * n] = FitLtcEntry(i, 0, start, options);
    start = table[size_t(i) * n].params;
    done();
  }
  // Then each roughness row from theta_o = 0 up, warm-started from the previous view angle.
  // Rows are independent: the result does not depend on the thread count.
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& rows) {
    for (int i = rows.begin(); i != rows.end(); ++i)
      for (int j = 1; j < n; ++j) {
        table[size_t(i) * n + j] = FitLtcEntry(i, j, table[size_t(i) * n + j - 1].params, options);
        done();
      }
  });
  return table;
}

LtcTableRecord ToTableRecord(const LtcFitResult& fit) {
  // M^-1 normalised by its middle element (ltc_table.h): the x-z block of M inverted, times
  // m22 (the middle element of M^-1 is 1 / m22). In double, from the float M that was fitted.
  const LtcMatrix m = fit.params.Matrix();
  const double det = double(m.m11) * m.m33 - double(m.m13) * m.m31;
  const double scale = double(m.m22) / det;
  LtcTableRecord r;
  r.inv11 = float(m.m33 * scale);
  r.inv13 = float(-m.m13 * scale);
  r.inv31 = float(-m.m31 * scale);
  r.inv33 = float(m.m11 * scale);
  r.magnitude = float(fit.magnitude);
  r.fresnel = float(fit.fresnel);
  r.m11 = float(fit.params.m11), r.m22 = float(fit.params.m22), r.m13 = float(fit.params.m13);
  r.phi = float(fit.params.phi);
  r.cosineWeight = float(fit.cosineWeight);
  return r;
}

double ClippedSphereIntegral(double omega, double sigma) {
  if (sigma <= 0) return 0;
  const double cosO = std::cos(omega), sinO = std::sin(omega);
  const double sin2S = std::sin(sigma) * std::sin(sigma);
  // The cap lies wholly above (or below) the horizon when |cos omega| >= sin sigma: then the
  // integral is that of an unclipped cap, cos(omega) sin^2(sigma) (or 0).
  if (cosO * cosO >= sin2S) return std::max(cosO, 0.0) * sin2S;
  // Snyder 1996: with x = cot(sigma) and y = -cot(sigma) cot(omega),
  //   pi I = (cos(omega) acos(y) - x sin(omega) sqrt(1 - y^2)) sin^2(sigma) + atan(sin(omega) sqrt(1 - y^2) / x).
  const double x = std::sqrt(std::max(1 / sin2S - 1, 0.0));
  const double y = std::clamp(-x * cosO / sinO, -1.0, 1.0);
  const double s = sinO * std::sqrt(1 - y * y);
  return ((cosO * std::acos(y) - x * s) * sin2S + std::atan2(s, x)) / 3.14159265358979323846;
}

std::vector<float> ComputeSphereTable(int n) {
  std::vector<float> table(size_t(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double z = SphereTableZ(i, n), len = SphereTableLength(j, n);
      double s;
      if (len <= 0) {
        s = std::max(z, 0.0);  // a point: the limit of I / len
      } else {
        const double sigma = std::asin(std::sqrt(std::min(len, 1.0)));
        s = ClippedSphereIntegral(std::acos(std::clamp(z, -1.0, 1.0)), sigma) / len;
      }
      table[size_t(i) * n + j] = float(s);
    }
  return table;
}

namespace {

// A float literal that reads back to exactly v (9 significant digits round-trip a float).
std::string FloatLiteral(float v) {
  if (!std::isfinite(v)) throw std::runtime_error("LTC table: non-finite value");
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", double(v));
  std::string s = buffer;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + "f";
}

}  // namespace

std::string LtcTableSource(const std::vector<LtcFitResult>& ggx, const std::vector<float>& sphere,
                           const LtcFitOptions& options, const std::string& command) {
  const int n = options.size;
  const int ns = int(std::lround(std::sqrt(double(sphere.size()))));
  if (ggx.size() != size_t(n) * n || sphere.size() != size_t(ns) * ns)
    throw std::invalid_argument("LTC table: wrong number of entries");
  std::string out;
  char line[512];
  out += "// Generated by ltc-fit (apps/ltc_fit.cpp): do not edit. Regenerate, from the repository root, with\n";
  out += "//   " + command + "\n";
  out += "// (ltc-fit is built in the build folder, beside penumbra.) The result does not depend on the\n";
  out += "// thread count.\n";
  std::snprintf(
      line, sizeof line,
      "// Options in full: --size %d --fit-samples %d --albedo-samples %d --max-evaluations %d "
      "--restarts %d --tolerance %g --parameter-tolerance %g --frame %s --objective %s --polygon-samples %d\n",
      options.size, options.fitSamples, options.albedoSamples, options.maxEvaluations, options.restarts,
      options.tolerance, options.parameterTolerance, LtcFrameName(options.frame), LtcObjectiveName(options.objective),
      options.polygonSamples);
  out += line;
  out += "//\n";
  out += "// penumbra's GGX.cos lobe (F = 1) fitted with LTCs as in Heitz et al. 2016; the parameterisation\n";
  out += "// and the meaning of every field are documented in src/penumbra/ltc/ltc_table.h.\n";
  out += "//   GgxTable[i * GgxTableSize + j]: roughness = i / (N - 1), sqrt(1 - cos theta_o) = j / (N - 1);\n";
  out += "//     fields {inv11, inv13, inv31, inv33, magnitude, fresnel, m11, m22, m13, phi, cosineWeight}.\n";
  out += "//   SphereTable[i * SphereTableSize + j]: z = 2 i / (N - 1) - 1, len = j / (N - 1).\n";
  out += "\nnamespace penumbra::ltc_data {\n\n";
  out += "inline constexpr int GgxTableSize = " + std::to_string(n) + ";\n";
  out += "inline constexpr LtcTableRecord GgxTable[] = {\n";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const LtcTableRecord r = ToTableRecord(ggx[size_t(i) * n + j]);
      const float fields[] = {r.inv11, r.inv13, r.inv31, r.inv33, r.magnitude,   r.fresnel,
                              r.m11,   r.m22,   r.m13,   r.phi,   r.cosineWeight};
      out += "    {";
      for (size_t k = 0; k < std::size(fields); ++k) {
        if (k > 0) out += ", ";
        out += FloatLiteral(fields[k]);
      }
      std::snprintf(line, sizeof line, "},  // %d, %d\n", i, j);
      out += line;
    }
  out += "};\n\n";
  out += "inline constexpr int SphereTableSize = " + std::to_string(ns) + ";\n";
  out += "inline constexpr float SphereTable[] = {\n";
  for (int i = 0; i < ns; ++i)
    for (int j = 0; j < ns; j += 8) {
      out += "   ";
      for (int k = j; k < std::min(j + 8, ns); ++k) {
        out += ' ';
        out += FloatLiteral(sphere[size_t(i) * ns + k]);
        out += ',';
      }
      out += "\n";
    }
  out += "};\n\n}  // namespace penumbra::ltc_data\n";
  return out;
}

}  // namespace penumbra
