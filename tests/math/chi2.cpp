#include "chi2.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>
#include <vector>

namespace penumbra::test {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;

// x^a e^-x / Gamma(a), the prefactor of both incomplete-gamma expansions, in logs.
double GammaPrefactor(double a, double x) { return std::exp(a * std::log(x) - x - std::lgamma(a)); }

// P(a, x) by its power series: x^a e^-x / Gamma(a) * sum_n x^n / (a (a+1) ... (a+n)).
// Converges quickly for x < a + 1.
double GammaPSeries(double a, double x) {
  double term = 1 / a, sum = term;
  for (int n = 1; n < 100000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * GammaPrefactor(a, x);
}

// Q(a, x) by Legendre's continued fraction
//   Q = x^a e^-x / Gamma(a) * 1 / (x+1-a - 1(1-a) / (x+3-a - 2(2-a) / (x+5-a - ...))),
// evaluated with the modified Lentz method. Converges quickly for x > a + 1.
double GammaQContinuedFraction(double a, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1 - a;
  double c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-16) break;
  }
  return h * GammaPrefactor(a, x);
}

// The chi-square test draws its samples in this many fixed streams and runs them on up to as
// many threads: the samplers and pdfs under test are const and thread-safe.
constexpr int kChunks = 4;

template <typename F>
void ParallelFor(int count, const F& body) {
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, count);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int i = t; i < count; i += threads) body(i);
    });
  for (int i = 0; i < count; i += threads) body(i);
  for (std::thread& thread : pool) thread.join();
}

// Integral of f(s, phi) over the cell [s0, s1] x [p0, p1] by nested adaptive Simpson
// quadrature: outer over phi, inner over s. Unlike a 2-D rule with a quadtree this
// resolves a jump (the edge of a light, the horizon) by bisection in 1-D, where it costs a
// few points per level, and it sees a sliver of the support as long as it is wider than an
// eighth of the cell. 'panels' equal panels start each direction.
template <typename F>
double IntegrateCell(const F& f, double s0, double s1, double p0, double p1, double relTol, double absTol,
                     int panels = 4) {
  // The inner integrals are 100 times more accurate than the outer one asks (see AdaptiveSimpson;
  // with the default relTol of 1e-5 that is 1e-7, about the rounding noise of a float pdf).
  return AdaptiveSimpson(
      [&](double phi) {
        return AdaptiveSimpson([&](double s) { return f(s, phi); }, s0, s1, 0.01 * absTol / (p1 - p0), panels, 20,
                               0.01 * relTol);
      },
      p0, p1, absTol, panels, 12, relTol);
}

}  // namespace

// ---- Special functions ----

double RegularizedGammaP(double a, double x) {
  if (x <= 0) return 0;
  return x < a + 1 ? GammaPSeries(a, x) : 1 - GammaQContinuedFraction(a, x);
}

double RegularizedGammaQ(double a, double x) {
  if (x <= 0) return 1;
  return x < a + 1 ? 1 - GammaPSeries(a, x) : GammaQContinuedFraction(a, x);
}

double Chi2PValue(double chi2, double dof) { return RegularizedGammaQ(dof / 2, chi2 / 2); }

double SidakSignificance(double alpha, int numTests) { return -std::expm1(std::log1p(-alpha) / std::max(numTests, 1)); }

// ---- Quadrature ----

double AdaptiveSimpson(const std::function<double(double)>& f, double a, double b, double tol, int panels, int maxDepth,
                       double relTol) {
  struct Rec {
    const std::function<double(double)>& f;
    double operator()(double a, double b, double fa, double fm, double fb, double whole, double tol, int depth) const {
      const double m = (a + b) / 2, lm = (a + m) / 2, rm = (m + b) / 2;
      const double flm = f(lm), frm = f(rm);
      const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
      const double delta = left + right - whole;
      if (std::abs(delta) <= 15 * tol) return left + right + delta / 15;
      if (depth <= 0) return left + right;
      return (*this)(a, m, fa, flm, fm, left, tol / 2, depth - 1) +
             (*this)(m, b, fm, frm, fb, right, tol / 2, depth - 1);
    }
  };
  const Rec rec{f};
  // Panels, and a first estimate for the relative tolerance.
  std::vector<double> x(2 * panels + 1), fx(2 * panels + 1);
  for (int i = 0; i <= 2 * panels; ++i) {
    x[i] = a + (b - a) * i / (2 * panels);
    fx[i] = f(x[i]);
  }
  std::vector<double> whole(panels);
  double magnitude = 0, largest = 0;
  for (int i = 0; i < panels; ++i) {
    whole[i] = (x[2 * i + 2] - x[2 * i]) / 6 * (fx[2 * i] + 4 * fx[2 * i + 1] + fx[2 * i + 2]);
    magnitude += std::abs(whole[i]);
  }
  for (double v : fx) largest = std::max(largest, std::abs(v));
  // The integrands of these tests are evaluated in float: a tolerance below their rounding
  // noise (about 1e-7 of the largest value, over the interval) can never be met and would
  // refine every panel to maxDepth, so it is raised to that floor.
  const double noiseFloor = 1e-7 * largest * (b - a);
  const double panelTol = std::max({tol, relTol * magnitude, noiseFloor}) / panels;
  double total = 0;
  for (int i = 0; i < panels; ++i)
    total += rec(x[2 * i], x[2 * i + 2], fx[2 * i], fx[2 * i + 1], fx[2 * i + 2], whole[i], panelTol, maxDepth);
  return total;
}

SphereDomain SphereDomain::Sphere(const Frame& frame) {
  SphereDomain d;
  d.frame = frame;
  return d;
}

SphereDomain SphereDomain::Cap(Vec3f axis, double halfAngle) {
  SphereDomain d;
  d.frame = Frame::FromZ(Normalize(axis));
  d.sMax = halfAngle >= kPi ? 2 : 2 * std::pow(std::sin(halfAngle / 2), 2);  // 1 - cos, without cancellation
  return d;
}

Vec3f SphereDomain::Direction(double s, double phi) const {
  const double z = 1 - s, r = std::sqrt(std::max(0.0, s * (2 - s)));
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  return Vec3f{float(frame.x.x * x + frame.y.x * y + frame.z.x * z),
               float(frame.x.y * x + frame.y.y * y + frame.z.y * z),
               float(frame.x.z * x + frame.y.z * y + frame.z.z * z)};
}

bool SphereDomain::Coordinates(Vec3f w, double& s, double& phi) const {
  auto dot = [&](Vec3f a) { return double(w.x) * a.x + double(w.y) * a.y + double(w.z) * a.z; };
  double x = dot(frame.x), y = dot(frame.y), z = dot(frame.z);
  const double len = std::sqrt(x * x + y * y + z * z);
  x /= len, y /= len, z /= len;
  // 1 - z and 1 + z without cancellation near the poles.
  s = z > 0 ? (x * x + y * y) / (1 + z) : 2 - (x * x + y * y) / (1 - z);
  phi = std::atan2(y, x) - phiMin;
  phi -= kTwoPi * std::floor(phi / kTwoPi);
  if (phi >= kTwoPi) phi = 0;
  phi += phiMin;
  return s >= sMin && s <= sMax && phi <= phiMax;
}

double IntegrateStratified(const DirectionFunction& f, const SphereDomain& domain, int n, uint64_t seed) {
  Rng rng(seed);
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double s = domain.sMin + (domain.sMax - domain.sMin) * (i + double(rng.Uniform())) / n;
      const double phi = domain.phiMin + (domain.phiMax - domain.phiMin) * (j + double(rng.Uniform())) / n;
      sum += f(domain.Direction(s, phi));
    }
  return sum * domain.SolidAngle() / (double(n) * n);
}

double IntegrateAdaptive(const DirectionFunction& f, const SphereDomain& domain, int sRes, int phiRes, double relTol,
                         double absTol) {
  auto g = [&](double s, double phi) { return f(domain.Direction(s, phi)); };
  double total = 0;
  for (int i = 0; i < sRes; ++i)
    for (int j = 0; j < phiRes; ++j)
      total += IntegrateCell(g, domain.sMin + (domain.sMax - domain.sMin) * i / sRes,
                             domain.sMin + (domain.sMax - domain.sMin) * (i + 1) / sRes,
                             domain.phiMin + (domain.phiMax - domain.phiMin) * j / phiRes,
                             domain.phiMin + (domain.phiMax - domain.phiMin) * (j + 1) / phiRes, relTol, absTol);
  return total;
}

// ---- Reference geometry ----

bool RayHitsConvexPolygon(Vec3f p, const std::vector<Vec3f>& vertices, Vec3f w) {
  const size_t n = vertices.size();
  auto triple = [&](Vec3f d, size_t i) {
    const Vec3f a = vertices[i] - p, b = vertices[(i + 1) % n] - p;
    const double cx = double(a.y) * b.z - double(a.z) * b.y, cy = double(a.z) * b.x - double(a.x) * b.z,
                 cz = double(a.x) * b.y - double(a.y) * b.x;
    return d.x * cx + d.y * cy + d.z * cz;
  };
  Vec3f centroid{0};
  for (const Vec3f& v : vertices) centroid += v;
  const Vec3f c = centroid / float(n) - p;
  const double sign = triple(c, 0) > 0 ? 1 : -1;
  for (size_t i = 0; i < n; ++i)
    if (!(sign * triple(w, i) > 0)) return false;
  return true;
}

SphereDomain PolygonDomain(Vec3f p, const std::vector<Vec3f>& vertices, std::optional<Frame> frame) {
  Vec3f centroid{0};
  for (const Vec3f& v : vertices) centroid += v;
  centroid = centroid / float(vertices.size());
  SphereDomain d;
  // By default the frame of the polygon's plane: s bands are then elevations above the plane,
  // which keeps the box tight for grazing views too.
  Vec3f newell{0};
  for (size_t i = 0; i < vertices.size(); ++i) newell += Cross(vertices[i], vertices[(i + 1) % vertices.size()]);
  d.frame = frame ? *frame : Frame::FromZ(Normalize(newell));
  // Azimuths are measured from the centroid's, so that the polygon does not straddle phi = 0.
  double sc, phic;
  d.Coordinates(centroid - p, sc, phic);
  double sLo = 2, sHi = 0, pLo = kPi, pHi = -kPi;
  constexpr int steps = 4000;
  for (size_t e = 0; e < vertices.size(); ++e) {
    const Vec3f a = vertices[e], b = vertices[(e + 1) % vertices.size()];
    for (int k = 0; k < steps; ++k) {
      double s, phi;
      d.Coordinates(Lerp(float(k) / steps, a, b) - p, s, phi);
      double rel = phi - phic;
      rel -= kTwoPi * std::floor((rel + kPi) / kTwoPi);
      sLo = std::min(sLo, s), sHi = std::max(sHi, s);
      pLo = std::min(pLo, rel), pHi = std::max(pHi, rel);
    }
  }
  const double sPad = 0.02 * (sHi - sLo) + 1e-12, pPad = 0.02 * (pHi - pLo) + 1e-9;
  d.sMin = std::max(0.0, sLo - sPad);
  d.sMax = std::min(2.0, sHi + sPad);
  d.phiMin = phic + pLo - pPad;
  d.phiMax = phic + pHi + pPad;
  // Around a pole inside the polygon the box spans all azimuths and reaches the pole.
  const bool north = RayHitsConvexPolygon(p, vertices, d.frame.z),
             south = RayHitsConvexPolygon(p, vertices, -d.frame.z);
  if (north || south || d.phiMax - d.phiMin > 0.9 * kTwoPi) {
    d.phiMin = 0;
    d.phiMax = kTwoPi;
  }
  if (north) d.sMin = 0;
  if (south) d.sMax = 2;
  return d;
}

// ---- Chi-square test ----

Chi2Result Chi2Test(const DirectionSampler& sampler, const DirectionFunction& pdf, const SphereDomain& domain,
                    const Chi2Options& opt) {
  const int ns = opt.sResolution, np = opt.phiResolution, cells = ns * np;
  const double n = opt.sampleCount;
  Chi2Result r;

  // Draw the samples and bin them, in kChunks fixed streams (so that the result does not depend
  // on the number of threads that run them).
  struct Chunk {
    std::vector<int64_t> observed;
    int64_t nullSamples = 0, invalidSamples = 0, zeroPdfSamples = 0;
  };
  std::vector<Chunk> chunks(kChunks);
  ParallelFor(kChunks, [&](int chunk) {
    Chunk& out = chunks[chunk];
    out.observed.assign(cells, 0);
    Rng rng(opt.seed, 0x5851f42d4c957f2dull + 2 * uint64_t(chunk));
    const int begin = int(int64_t(opt.sampleCount) * chunk / kChunks);
    const int end = int(int64_t(opt.sampleCount) * (chunk + 1) / kChunks);
    for (int k = begin; k < end; ++k) {
      const std::optional<Vec3f> w = sampler(rng);
      if (!w) {
        ++out.nullSamples;
        continue;
      }
      if (!IsFinite(*w) || !(LengthSquared(*w) > 0)) {
        ++out.invalidSamples;
        continue;
      }
      const Vec3f wn = Normalize(*w);
      if (!(pdf(wn) > 0)) ++out.zeroPdfSamples;
      double s, phi;
      if (!domain.Coordinates(wn, s, phi)) {
        ++out.nullSamples;
        continue;
      }
      const int i = std::clamp(int((s - domain.sMin) / (domain.sMax - domain.sMin) * ns), 0, ns - 1);
      const int j = std::clamp(int((phi - domain.phiMin) / (domain.phiMax - domain.phiMin) * np), 0, np - 1);
      ++out.observed[i * np + j];
    }
  });
  std::vector<int64_t> observed(cells, 0);
  for (const Chunk& chunk : chunks) {
    for (int c = 0; c < cells; ++c) observed[c] += chunk.observed[c];
    r.nullSamples += chunk.nullSamples;
    r.invalidSamples += chunk.invalidSamples;
    r.zeroPdfSamples += chunk.zeroPdfSamples;
  }

  // Integrate the pdf over each cell for its expected count.
  auto g = [&](double s, double phi) { return pdf(domain.Direction(s, phi)); };
  const double absTol = 0.02 / n;  // a fiftieth of a sample per cell
  auto cellBounds = [&](int c, double& s0, double& s1, double& p0, double& p1) {
    const int i = c / np, j = c % np;
    s0 = domain.sMin + (domain.sMax - domain.sMin) * i / ns,
    s1 = domain.sMin + (domain.sMax - domain.sMin) * (i + 1) / ns;
    p0 = domain.phiMin + (domain.phiMax - domain.phiMin) * j / np;
    p1 = domain.phiMin + (domain.phiMax - domain.phiMin) * (j + 1) / np;
  };
  std::vector<double> expected(cells);
  ParallelFor(kChunks, [&](int chunk) {
    for (int c = chunk; c < cells; c += kChunks) {
      double s0, s1, p0, p1;
      cellBounds(c, s0, s1, p0, p1);
      double integral = IntegrateCell(g, s0, s1, p0, p1, opt.cellRelTolerance, absTol);
      // A cell that holds samples but seemed empty may hold a sliver of the support that the
      // start points missed: integrate it again from a finer start before judging it.
      if (integral == 0 && observed[c] > 0)
        integral = IntegrateCell(g, s0, s1, p0, p1, opt.cellRelTolerance, absTol, 32);
      expected[c] = std::max(0.0, integral);
    }
  });
  for (int c = 0; c < cells; ++c) {
    r.pdfIntegral += expected[c];
    expected[c] *= n;
  }
  r.nullExpected = std::max(0.0, 1 - r.pdfIntegral) * n;

  // Categories: the cells with something expected or observed, and the null category.
  struct Category {
    double e;
    int64_t o;
    int cell;  // -1: null category, -2: pool
  };
  std::vector<Category> cats;
  for (int c = 0; c < cells; ++c) {
    if (expected[c] == 0 && observed[c] > 0) r.zeroCellSamples += observed[c];
    if (expected[c] > 0 || observed[c] > 0) cats.push_back({expected[c], observed[c], c});
  }
  if (r.nullExpected > 0 || r.nullSamples > 0) cats.push_back({r.nullExpected, r.nullSamples, -1});
  std::sort(cats.begin(), cats.end(), [](const Category& a, const Category& b) { return a.e < b.e; });

  // Pool the categories expected to hold fewer than minExpected samples (and, while the pool
  // itself is below minExpected, the next smallest), then sum the statistic.
  Category pool{0, 0, -2};
  size_t first = 0;
  while (first < cats.size() &&
         (cats[first].e < opt.minExpected || ((pool.o > 0 || pool.e > 0) && pool.e < opt.minExpected))) {
    pool.e += cats[first].e;
    pool.o += cats[first].o;
    ++first;
  }
  std::vector<Category> terms(cats.begin() + first, cats.end());
  if (pool.e > 0 || pool.o > 0) terms.push_back(pool);
  double chi2 = 0;
  for (const Category& t : terms)
    chi2 += t.e > 0 ? (t.o - t.e) * (t.o - t.e) / t.e : std::numeric_limits<double>::infinity();
  r.chi2 = chi2;
  r.dof = int(terms.size()) - 1;
  r.threshold = SidakSignificance(opt.significance, opt.numTests);
  r.pValue = r.dof > 0 && std::isfinite(chi2) ? Chi2PValue(chi2, r.dof) : (std::isfinite(chi2) && r.dof == 0 ? 1 : 0);

  const double zeroLimit = opt.zeroFraction * n;
  r.passed = r.pValue >= r.threshold && r.invalidSamples == 0 && r.zeroCellSamples <= zeroLimit &&
             r.zeroPdfSamples <= zeroLimit;

  char line[512];
  std::snprintf(line, sizeof line,
                "chi2 %.1f, dof %d, p-value %.3g (threshold %.3g); pdf integral %.6f; null samples %lld "
                "(expected %.1f); samples in zero cells %lld, at zero pdf %lld (limit %.0f); invalid %lld",
                r.chi2, r.dof, r.pValue, r.threshold, r.pdfIntegral, (long long)r.nullSamples, r.nullExpected,
                (long long)r.zeroCellSamples, (long long)r.zeroPdfSamples, zeroLimit, (long long)r.invalidSamples);
  r.message = line;
  if (!r.passed) {
    // Name the categories that contribute most, to see where the sampler and pdf disagree.
    std::sort(terms.begin(), terms.end(), [](const Category& a, const Category& b) {
      auto contrib = [](const Category& t) { return t.e > 0 ? (t.o - t.e) * (t.o - t.e) / t.e : 1e300; };
      return contrib(a) > contrib(b);
    });
    for (size_t k = 0; k < std::min<size_t>(terms.size(), 8); ++k) {
      const Category& t = terms[k];
      if (t.cell >= 0) {
        double s0, s1, p0, p1;
        cellBounds(t.cell, s0, s1, p0, p1);
        std::snprintf(line, sizeof line, "\n  cell s [%.4g, %.4g] phi [%.4g, %.4g]: observed %lld, expected %.1f", s0,
                      s1, p0, p1, (long long)t.o, t.e);
      } else {
        std::snprintf(line, sizeof line, "\n  %s: observed %lld, expected %.1f",
                      t.cell == -1 ? "null (rejected or outside)" : "pool of small cells", (long long)t.o, t.e);
      }
      r.message += line;
    }
  }
  // PENUMBRA_CHI2_VERBOSE=1 prints every test's summary, passed or not.
  if (std::getenv("PENUMBRA_CHI2_VERBOSE")) std::fprintf(stderr, "[chi2] %s\n", r.message.c_str());
  return r;
}

}  // namespace penumbra::test
