#pragma once
// Fitting LTCs to penumbra's own GGX lobe: the library half of the `ltc-fit` tool
// (apps/ltc_fit.cpp). Follows Heitz, Dupuy, Hill & Neubelt 2016 ("LTC 2016"), Sec. 4 and the
// description of its fitting code:
//   - the target is the GGX.cos lobe of penumbra's BSDF with Fresnel = 1 (F0 = F90 = 1):
//       f(wo, wi) cos_i = D(h) G2(wo, wi) / (4 cos_o),   evaluated by Bsdf::EvalSpecular;
//   - per (roughness, theta_o) the LTC matrix is
//       M = R(phi) [[m11, 0, m13], [0, m22, 0], [0, 0, 1]]
//     in the local frame (T1, T2, N) (ltc.h), where R(phi) turns N by phi towards T1 about T2,
//     i.e. [[m11, 0, m13], [0, m22, 0], [0, 0, 1]] is M in the frame (X, T2, Z) whose Z is the
//     lobe's axis (sin phi, 0, cos phi). It minimises
//       E = sum over samples w_k of |f cos(w_k) - A D(w_k)|^3 / (pdf_ltc(w_k) + pdf_brdf(w_k))
//     with the samples drawn from BOTH the BRDF (visible-normal sampling) and the LTC, n x n
//     stratified each (a multiple-importance estimate of the integral of |f cos - A D|^3);
//     A is the lobe's magnitude, computed beforehand. Nelder-Mead searches (m11, m22, m13) and,
//     by default, phi too (LtcFrame::Fitted: the paper's 4-parameter family
//     [[a, 0, b], [0, c, 0], [d, 0, 1]]); LtcFrame::Average fixes Z to the lobe's average
//     direction as LTC 2016's code does, LtcFrame::Normal fixes Z = N (phi = 0: M itself is
//     [[m11, 0, m13], [0, m22, 0], [0, 0, 1]]). Measured over polygon lights, Fitted has the
//     lowest mean error at every roughness and Normal the highest;
//   - warm start from the neighbouring entry: the table is walked from roughness 1 down at
//     theta_o = 0 (where M is isotropic: m22 = m11, m13 = 0, phi = 0, one parameter), and from
//     theta_o = 0 up within each roughness row (rows are independent, and fitted in parallel).
// The table grid is that of ltc_table.h.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/bsdf/bsdf.h"
#include "penumbra/ltc/ltc.h"
#include "penumbra/ltc/ltc_table.h"

namespace penumbra {

// The lobe being fitted: f cos for F = 1, at one roughness and view (wo in the x-z plane).
class GgxCosLobe {
 public:
  GgxCosLobe(float roughness, float cosThetaO);
  Vec3f Wo() const { return wo_; }
  float Alpha() const { return bsdf_.Params().alpha; }
  // f(wo, wi) cos_i = D G2 / (4 cos_o) for a unit wi in the local frame.
  float Evaluate(Vec3f wi) const;
  // The pdf of Sample() (visible-normal sampling, Heitz 2018), solid angle.
  float PDF(Vec3f wi) const;
  // The reflection of wo about a visible normal; nothing below the horizon.
  std::optional<Vec3f> Sample(Vec2f u) const;

 private:
  Bsdf bsdf_;
  Vec3f wo_;
};

// The magnitude A (directional albedo, F = 1) and Fresnel term B (weighted by (1 - wo.h)^5)
// of the lobe (see ltc_table.h), by stratified visible-normal sampling (n x n samples):
// f cos / pdf = G2 / G1(wo) has little variance.
struct LobeAlbedo {
  double magnitude = 0, fresnel = 0;
  Vec3f averageDirection{0, 0, 1};  // of f cos (weighted by f cos, normalised)
};
LobeAlbedo ComputeLobeAlbedo(const GgxCosLobe& lobe, int samplesPerAxis);

// LTC 2016's fitting error of 'magnitude' times an LTC against the lobe, with n x n samples of
// each strategy (see above), divided by n^2. The BRDF's samples (and f, pdf_brdf at them) do not
// depend on the LTC: they are drawn once, when the objective is made.
class LtcFitError {
 public:
  LtcFitError(const GgxCosLobe& lobe, double magnitude, int samplesPerAxis);
  double operator()(const Ltc& ltc) const;

 private:
  struct BrdfSample {
    Vec3f wi;
    double f, pdf;
  };
  const GgxCosLobe& lobe_;
  double magnitude_;
  int n_;
  std::vector<BrdfSample> brdfSamples_;
};

// The error that polygon integrals see (docs/ltc.md): over a fixed set of square
// lights around the hemisphere (LtcFitPolygons: centres every 15 degrees of elevation from 0
// to 88 and 30 degrees of azimuth on one side of the plane of wo, the lobe being symmetric
// about it; three sizes, 0.03 to 1.6 sr, and the whole sky), the mean of
//   ((U_k - T_k) / (T_k + 0.005))^2,   U_k = (1 - w) I_ltc,k / H + w I_cos,k,
// where T_k is the true integral of f cos / A over light k (visible-normal sampling, n x n
// strata, computed once), I_ltc,k the LTC's horizon-clipped polygon integral, H the LTC's mass
// above the horizon (LtcHorizonFraction: so that the whole sky receives exactly A), I_cos,k
// the clamped cosine's (Lambert's) integral, and w in [0, 1] the weight of the cosine lobe,
// solved for in closed form (weighted least squares) at each evaluation. The offset 0.005
// makes lights receiving well under 1 % of the lobe count by their absolute error.
class LtcPolygonFitError {
 public:
  LtcPolygonFitError(const GgxCosLobe& lobe, const LobeAlbedo& albedo, int samplesPerAxis, bool cosineMixture);
  // The error of the LTC; 'cosineWeight', if given, receives the w that minimises it.
  double operator()(const Ltc& ltc, double* cosineWeight = nullptr) const;
  size_t LightCount() const { return lights_.size(); }

 private:
  struct Light {
    std::array<Vec3f, 4> vertices;
    double truth, cosine, weight;  // T_k, I_cos,k, 1 / (T_k + 0.005)^2
  };
  std::vector<Light> lights_;
  bool cosineMixture_;
};
// The fitting lights of LtcPolygonFitError: squares facing the origin, counter-clockwise seen
// from it, in the local frame; besides the fixed set, squares around the lobe's peak (its
// average direction) at its own scale 'width' (radians).
std::vector<std::array<Vec3f, 4>> LtcFitPolygons(Vec3f peak, float width);

struct LtcParameters {
  double m11 = 1, m22 = 1, m13 = 0;
  double phi = 0;  // radians; the lobe frame's Z is (sin phi, 0, cos phi)
  // M = R(phi) [[m11, 0, m13], [0, m22, 0], [0, 0, 1]] (computed in float, as stored).
  LtcMatrix Matrix() const;
  Ltc ToLtc() const { return Ltc::FromLocalFromCosine(Matrix()); }
};

// How the frame of the fitted form is chosen (see the top of this file).
enum class LtcFrame { Fitted, Average, Normal };
const char* LtcFrameName(LtcFrame frame);  // "fitted", "average", "normal"

// What the fit minimises: LTC 2016's |f cos - A D|^3 (paper), or, starting from that fit and
// from the warm start, LtcPolygonFitError with (polygons) or without (polygons-ltc) the cosine
// lobe's share w.
enum class LtcObjective { Paper, Polygons, PolygonsLtcOnly };
const char* LtcObjectiveName(LtcObjective objective);  // "paper", "polygons", "polygons-ltc"

struct LtcFitOptions {
  int size = 64;              // table of size x size
  int fitSamples = 32;        // per axis and strategy, for the error (2 n^2 samples)
  int albedoSamples = 256;    // per axis, for the magnitude and Fresnel terms
  int maxEvaluations = 1000;  // of the error, per Nelder-Mead run
  int restarts = 2;           // Nelder-Mead runs restarted from the best point
  // A run stops when the simplex values agree to 'tolerance' (relative) and its vertices to
  // 'parameterTolerance' in ln m11, ln m22, m13 and phi.
  double tolerance = 1e-7;
  double parameterTolerance = 1e-5;
  LtcFrame frame = LtcFrame::Fitted;
  LtcObjective objective = LtcObjective::Polygons;
  int polygonSamples = 256;  // per axis, for the true integrals of LtcPolygonFitError
};

struct LtcFitResult {
  LtcParameters params;
  double magnitude = 0, fresnel = 0;
  double cosineWeight = 0;  // w of LtcPolygonFitError (0 for the paper's objective)
  double error = 0;         // the objective at the result
  int evaluations = 0;
};

// Fits one entry, warm-started from 'start' (the neighbouring entry's parameters).
// 'isotropic' fits m11 = m22 with m13 = 0 and phi = 0 (theta_o = 0).
LtcFitResult FitLtc(float roughness, float cosThetaO, const LtcParameters& start, bool isotropic,
                    const LtcFitOptions& options);
// The entry (i, j) of the table grid, warm-started as the table walk does.
LtcFitResult FitLtcEntry(int i, int j, const LtcParameters& start, const LtcFitOptions& options);

// The whole table, entries at [i * size + j] (i: roughness, j: view). Multi-threaded (TBB); the
// result does not depend on the thread count. progress() is called once per fitted entry.
std::vector<LtcFitResult> FitLtcTable(const LtcFitOptions& options, const std::function<void()>& progress = {});

// The stored form of a fit: M^-1 normalised by its middle element, A, B and the parameters.
LtcTableRecord ToTableRecord(const LtcFitResult& fit);

// Integral of max(0, w.z) / pi over the spherical cap of half-angle sigma whose axis makes an
// angle omega with +z, horizon-clipped, in closed form (Snyder 1996, "Area light sources for
// real-time graphics", the irradiance of a sphere; also Lagarde & de Rousiers 2014, Eq. 26).
double ClippedSphereIntegral(double omega, double sigma);
// The sphere table S[i * size + j] of ltc_table.h.
std::vector<float> ComputeSphereTable(int size);

// The C++ source of ltc_table_data.inc: a header comment with 'command' (how it was made)
// and the options, then both tables, every float printed so that it reads back exactly.
std::string LtcTableSource(const std::vector<LtcFitResult>& ggx, const std::vector<float>& sphere,
                           const LtcFitOptions& options, const std::string& command);

}  // namespace penumbra
