#pragma once
// Tools that make samplers of directions testable: quadrature over regions of the unit
// sphere and a chi-square goodness-of-fit test of a sampler against its pdf.
//
// The chi-square test follows the recipe of pbrt-v4 (src/pbrt/bsdfs_test.cpp) and Mitsuba
// (python/mitsuba/python/chi2.py), written anew here:
//   - bin N sampled directions into cells of a (s = 1 - cos theta, phi) grid over a domain
//     (the whole sphere or a cap around an axis). An odd resolution in s over the whole
//     sphere (default 51 x 101) puts no bin edge on the horizon s = 1;
//   - expected count of a cell = N * (integral of the pdf over the cell), computed by
//     adaptive 2-D Simpson quadrature per cell (d omega = ds dphi);
//   - samples the sampler rejects, or that land outside a cap domain, form one more
//     category whose expected count is N * (1 - integral of the pdf over the domain);
//     a sampler whose pdf integrates to less than one (lost mass) is tested exactly so;
//   - cells with expected count below 5 are pooled; the statistic's p-value comes from the
//     chi-square distribution (regularised incomplete gamma, implemented here);
//   - the test fails when p < the per-test significance, Sidak-corrected so that a suite of
//     m tests keeps a family-wise false-alarm rate of 1 %: 1 - (1 - 0.01)^(1/m);
//   - it also fails when samples land where the pdf is zero: cells whose expected count is
//     exactly zero, and samples at which pdf(w) == 0.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "penumbra/math/rng.h"
#include "penumbra/math/vec.h"

namespace penumbra::test {

// ---- Special functions ----

// Regularised lower and upper incomplete gamma functions, P(a, x) + Q(a, x) = 1 (a > 0, x >= 0).
double RegularizedGammaP(double a, double x);
double RegularizedGammaQ(double a, double x);
// Probability that a chi-square variable with dof degrees of freedom is at least chi2.
double Chi2PValue(double chi2, double dof);
// Per-test significance that keeps the family-wise significance alpha over numTests (Sidak).
double SidakSignificance(double alpha, int numTests);

// ---- Quadrature ----

// Adaptive Simpson quadrature of f over [a, b]: starts from 'panels' equal panels (so that
// narrow features are seen) and refines each until the Richardson error estimate is below
// its share of tol, to at most maxDepth halvings.
double AdaptiveSimpson(const std::function<double(double)>& f, double a, double b, double tol, int panels = 16,
                       int maxDepth = 24);

// A region of the unit sphere: the cap of directions within an angle of frame.z, described in
// coordinates s = 1 - cos(theta) in [0, sMax] and phi in [0, 2 pi) of the frame. sMax = 2 is
// the whole sphere. Coordinates are computed in double and via s = (x^2 + y^2) / (1 + z), so
// that caps a millionth of a steradian wide are resolved.
struct SphereDomain {
  Frame frame;
  double sMax = 2;

  static SphereDomain Sphere(const Frame& frame = Frame{});
  // Cap of half-angle halfAngle (radians; >= pi gives the whole sphere) around axis.
  static SphereDomain Cap(Vec3f axis, double halfAngle);
  double SolidAngle() const;
  // World direction at frame coordinates (s, phi).
  Vec3f Direction(double s, double phi) const;
  // Frame coordinates of a (not necessarily unit) world direction; false outside the domain.
  bool Coordinates(Vec3f w, double& s, double& phi) const;
};

using DirectionFunction = std::function<double(Vec3f)>;

// Jittered-stratified estimate (n x n strata in (s, phi)) of the integral of f over the domain.
// The right tool for discontinuous integrands such as the indicator of a polygon.
double IntegrateStratified(const DirectionFunction& f, const SphereDomain& domain, int n, uint64_t seed = 7);

// Adaptive quadrature of f over the domain on a grid of sRes x phiRes cells (each integrated
// by adaptive 2-D Simpson, absolute tolerance max(relTol * |cell|, absTol), maxDepth quadtree
// levels). For smooth integrands, possibly narrow ones, that peak on or near grid points.
double IntegrateAdaptive(const DirectionFunction& f, const SphereDomain& domain, int sRes = 51, int phiRes = 101,
                         double relTol = 1e-5, double absTol = 1e-9, int maxDepth = 8);

// ---- Chi-square test ----

struct Chi2Options {
  int sResolution = 51;     // cells in s = 1 - cos(theta); odd over the whole sphere
  int phiResolution = 101;  // cells in phi
  int sampleCount = 1000000;
  uint64_t seed = 1;
  double minExpected = 5;   // pool cells expected to hold fewer samples
  double significance = 0.01;  // family-wise, over numTests
  int numTests = 1;            // tests in the suite, for the Sidak correction
  // Samples tolerated in zero-probability cells and at zero-pdf directions (pbrt-v3 allows
  // 1e-5 N): directions exactly on the boundary of a support can round to either side.
  double zeroFraction = 1e-5;
  int maxDepth = 6;            // quadtree levels of the per-cell quadrature
};

struct Chi2Result {
  bool passed = false;
  double chi2 = 0, pValue = 0, threshold = 0;
  int dof = 0;
  double pdfIntegral = 0;          // integral of the pdf over the domain
  int64_t nullSamples = 0;         // rejected by the sampler or outside the domain
  double nullExpected = 0;         // N * (1 - pdfIntegral)
  int64_t zeroCellSamples = 0;     // in cells of zero expected count
  int64_t zeroPdfSamples = 0;      // at directions where pdf == 0
  int64_t invalidSamples = 0;      // not finite, or of zero length
  std::string message;             // a summary, and the worst cells when it fails
};

// A sampler draws its random numbers from rng and returns a direction (any length > 0;
// it is normalised), or nothing when it rejects the sample.
using DirectionSampler = std::function<std::optional<Vec3f>(Rng& rng)>;

Chi2Result Chi2Test(const DirectionSampler& sampler, const DirectionFunction& pdf, const SphereDomain& domain,
                    const Chi2Options& options);

}  // namespace penumbra::test
