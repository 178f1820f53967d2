#pragma once
// Tools that make samplers of directions testable: quadrature over regions of the unit
// sphere and a chi-square goodness-of-fit test of a sampler against its pdf.
//
// The chi-square test follows the recipe of pbrt-v4 (src/pbrt/bsdfs_test.cpp) and Mitsuba
// (python/mitsuba/python/chi2.py), written anew here:
//   - bin N sampled directions into cells of a (s = 1 - cos theta, phi) grid over a domain:
//     the whole sphere, a cap around an axis, or a box that hugs a small or thin support
//     (PolygonDomain). Bins uniform in s = 1 - cos theta are bins uniform in cos theta, of
//     equal solid angle; an odd resolution in s over the whole sphere (default 51 x 101) puts
//     no bin edge on the horizon s = 1;
//   - expected count of a cell = N * (integral of the pdf over the cell), computed by nested
//     adaptive Simpson quadrature per cell (d omega = ds dphi), which resolves the jumps of a
//     pdf (the edges of a light, the horizon) by bisection;
//   - samples the sampler rejects, or that land outside the domain, form one more category
//     whose expected count is N * (1 - integral of the pdf over the domain): a sampler whose
//     pdf integrates to less than one (mass lost below the horizon) is tested exactly so;
//   - categories with expected count below 5 are pooled; the statistic's p-value comes from
//     the chi-square distribution (regularised incomplete gamma, implemented here);
//   - the test fails when p < the per-test significance, Sidak-corrected so that a suite of
//     m tests keeps a family-wise false-alarm rate of 1 %: 1 - (1 - 0.01)^(1/m);
//   - it also fails when samples land where the pdf is zero: in cells whose expected count is
//     exactly zero (after a second, finer quadrature of the cell), or at directions where
//     pdf(w) == 0 (both up to a tolerated fraction, for rounding at the support's boundary).
//
// tests/CMakeLists.txt compiles only *_test.cpp files, so chi2_test.cpp #includes chi2.cpp.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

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
// its share of the tolerance max(tol, relTol * |first estimate|, 1e-7 * max |f| * (b - a)), to at
// most maxDepth halvings. The last term is the rounding noise of an integrand evaluated in
// float (see chi2.cpp); pass a double-precision f and no tighter tolerance is asked of it.
// Nesting it (an integral of integrals) needs the inner tolerance well below the outer one:
// the outer sees the inner's error as noise, which no refinement removes.
double AdaptiveSimpson(const std::function<double(double)>& f, double a, double b, double tol, int panels = 16,
                       int maxDepth = 24, double relTol = 0);

// A region of the unit sphere, a box in coordinates of a frame: s = 1 - cos(theta) in
// [sMin, sMax] and phi in [phiMin, phiMax] (d omega = ds dphi). s in [0, 2] and phi over
// 2 pi is the whole sphere; sMin = 0 with the whole phi range is a cap around frame.z.
// A box that hugs a sampler's support (PolygonDomain) gives the chi-square test cells fine
// enough to see the support's shape, however small or thin it is. Coordinates are computed
// in double and via s = (x^2 + y^2) / (1 + z) near the poles, so that boxes a millionth of a
// steradian wide are resolved.
struct SphereDomain {
  Frame frame;
  double sMin = 0, sMax = 2;
  double phiMin = 0, phiMax = 2 * 3.14159265358979323846;

  static SphereDomain Sphere(const Frame& frame = Frame{});
  // Cap of half-angle halfAngle (radians; >= pi gives the whole sphere) around axis.
  static SphereDomain Cap(Vec3f axis, double halfAngle);
  double SolidAngle() const { return (sMax - sMin) * (phiMax - phiMin); }
  // World direction at frame coordinates (s, phi).
  Vec3f Direction(double s, double phi) const;
  // Frame coordinates of a (not necessarily unit) world direction, phi taken in
  // [phiMin, phiMin + 2 pi); false outside the domain.
  bool Coordinates(Vec3f w, double& s, double& phi) const;
};

using DirectionFunction = std::function<double(Vec3f)>;

// Jittered-stratified estimate (n x n strata in (s, phi)) of the integral of f over the domain:
// unbiased for any integrand, but with an error of about 1e-3 for a polygon's indicator at
// n = 1000, and more for thin ones (IntegrateAdaptive is exact to 1e-6 there).
double IntegrateStratified(const DirectionFunction& f, const SphereDomain& domain, int n, uint64_t seed = 7);

// Adaptive quadrature of f over the domain on a grid of sRes x phiRes cells, each integrated
// by nested adaptive Simpson (outer phi, inner s) to an absolute tolerance of
// max(relTol * |cell|, absTol) (an absTol fit for one domain is too coarse for a smaller one:
// the default is purely relative). Resolves jumps by bisection; sees features wider than an
// eighth of a cell (put narrow peaks on cell corners, e.g. the pole s = 0).
double IntegrateAdaptive(const DirectionFunction& f, const SphereDomain& domain, int sRes = 51, int phiRes = 101,
                         double relTol = 1e-6, double absTol = 0);

// ---- Reference geometry (independent of the library's ray-polygon code) ----

// Whether the ray from p along w passes through the convex planar polygon (vertices in order),
// judged by the signs of the triple products w . ((v_i - p) x (v_i+1 - p)), which all share the
// sign they have for the polygon's centroid exactly when w lies inside the cone of the polygon.
bool RayHitsConvexPolygon(Vec3f p, const std::vector<Vec3f>& vertices, Vec3f w);
// The smallest box, in coordinates of 'frame' (by default a frame around the polygon's
// normal), that holds the polygon's projection seen from p, plus a margin.
// Found by walking the edges (their arcs can bulge beyond the vertices' range of s).
SphereDomain PolygonDomain(Vec3f p, const std::vector<Vec3f>& vertices, std::optional<Frame> frame = std::nullopt);

// ---- Chi-square test ----

struct Chi2Options {
  int sResolution = 51;     // cells in s = 1 - cos(theta); odd over the whole sphere
  int phiResolution = 101;  // cells in phi
  int sampleCount = 1000000;
  uint64_t seed = 1;
  double minExpected = 5;      // pool cells expected to hold fewer samples
  double significance = 0.01;  // family-wise, over numTests
  int numTests = 1;            // tests in the suite, for the Sidak correction
  // Samples tolerated in zero-probability cells and at zero-pdf directions (pbrt-v3 allows
  // 1e-5 N): directions exactly on the boundary of a support can round to either side.
  double zeroFraction = 1e-5;
  double cellRelTolerance = 1e-5;  // of the per-cell quadrature (absolute: 0.02 / sampleCount)
};

struct Chi2Result {
  bool passed = false;
  double chi2 = 0, pValue = 0, threshold = 0;
  int dof = 0;
  double pdfIntegral = 0;       // integral of the pdf over the domain
  int64_t nullSamples = 0;      // rejected by the sampler or outside the domain
  double nullExpected = 0;      // N * (1 - pdfIntegral)
  int64_t zeroCellSamples = 0;  // in cells of zero expected count
  int64_t zeroPdfSamples = 0;   // at directions where pdf == 0
  int64_t invalidSamples = 0;   // not finite, or of zero length
  std::string message;          // a summary, and the worst cells when it fails
};

// A sampler draws its random numbers from rng and returns a direction (any length > 0;
// it is normalised), or nothing when it rejects the sample. The test calls the sampler and the
// pdf from several threads at once (with an Rng each, in fixed streams: the result does not
// depend on the thread count), so both must be safe to call concurrently.
using DirectionSampler = std::function<std::optional<Vec3f>(Rng& rng)>;

// Set PENUMBRA_CHI2_VERBOSE=1 to print the summary of every test.
Chi2Result Chi2Test(const DirectionSampler& sampler, const DirectionFunction& pdf, const SphereDomain& domain,
                    const Chi2Options& options);

}  // namespace penumbra::test
