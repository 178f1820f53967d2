#pragma once
// The accuracy of an LTC lobe against the true GGX.cos lobe (F = 1) over polygonal lights: the
// measure of docs/ltc.md. For each roughness and view angle the true integrals of
// f cos over a set of lights placed relative to the view are computed by brute force
// (test::BrdfPolygonIntegral's visible-normal sampling, one set of samples for all lights) and
// compared with magnitude x the LTC's horizon-clipped polygon integral. Lights that receive at
// least 1 % of the lobe (truth >= 0.01 A) count towards the relative errors.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "ltc_reference.h"
#include "penumbra/ltc/ltc_fit.h"
#include "penumbra/ltc/ltc_table.h"
#include "penumbra/math/constants.h"

namespace penumbra::test {

// Lights placed relative to the view (wo at phi = 0, the mirror direction at phi = 180
// degrees), small (about 0.04 sr) and large (about 1 sr): ahead (around the mirror
// direction), overhead, beside (phi = 90), behind (towards the viewer), partly below the
// horizon (ahead and beside), and a ceiling that covers most of the hemisphere.
struct LightPlacement {
  std::string name;
  std::vector<Vec3f> poly;
};
inline std::vector<LightPlacement> IssuePlacements(float thetaDegrees) {
  const float mirror = std::min(thetaDegrees, 80.0f);
  return {
      {"ahead small", FacingSquare(SphericalDirection(mirror, 180), 1, 0.1f, 0.1f)},
      {"ahead large", FacingSquare(SphericalDirection(mirror, 180), 1, 0.5f, 0.3f)},
      {"overhead small", FacingSquare({0, 0, 1}, 1, 0.1f)},
      {"overhead large", FacingSquare({0, 0, 1}, 1, 0.5f, 0.2f)},
      {"beside small", FacingSquare(SphericalDirection(45, 90), 1, 0.1f)},
      {"beside large", FacingSquare(SphericalDirection(45, 90), 1, 0.5f, 0.2f)},
      {"behind small", FacingSquare(SphericalDirection(40, 0), 1, 0.1f)},
      {"behind large", FacingSquare(SphericalDirection(40, 0), 1, 0.5f)},
      {"below ahead small", FacingSquare(SphericalDirection(87, 180), 1, 0.1f, 0.4f)},
      {"below ahead large", FacingSquare(SphericalDirection(80, 160), 1, 0.5f, 0.5f)},
      {"below beside large", FacingSquare(SphericalDirection(85, 90), 1, 0.5f)},
      {"ceiling", FacingOrigin({Vec3f{-3, -3, 1}, Vec3f{3, -3, 1}, Vec3f{3, 3, 1}, Vec3f{-3, 3, 1}})},
  };
}

struct LtcErrorStats {
  double sumRel = 0, maxRel = 0, sumSigned = 0;
  int count = 0;
  void Add(double signedRel) {
    sumRel += std::abs(signedRel), sumSigned += signedRel, maxRel = std::max(maxRel, std::abs(signedRel)), ++count;
  }
  void Merge(const LtcErrorStats& o) {
    sumRel += o.sumRel, sumSigned += o.sumSigned, maxRel = std::max(maxRel, o.maxRel), count += o.count;
  }
  double Mean() const { return count ? sumRel / count : 0; }
  double MeanSigned() const { return count ? sumSigned / count : 0; }
};

// What is compared at (roughness, cos theta_o): a magnitude and an LTC (the table's lookup by
// default).
struct LtcModel {
  float magnitude;
  Ltc ltc;
  float ltcScale = 1, cosineWeight = 0;  // as LtcLookup
};
using LtcModelFunction = std::function<LtcModel(float roughness, float cosThetaO)>;
inline LtcModel TableModel(float roughness, float cosThetaO) {
  const LtcLookup l = LookupGgxLtc(roughness, cosThetaO);
  return {l.magnitude, l.ltc, l.ltcScale, l.cosineWeight};
}

struct LtcSweepResult {
  std::vector<float> roughnesses, thetas;
  std::vector<std::string> placements;
  // [roughness][placement], over the view angles.
  std::vector<std::vector<LtcErrorStats>> byPlacement;
  std::vector<LtcErrorStats> byRoughness;
};

// The sweep: every (roughness, theta) cell in parallel, n x n reference samples each.
inline LtcSweepResult SweepLtcError(const std::vector<float>& roughnesses, const std::vector<float>& thetas,
                                    const LtcModelFunction& model, int n = 512, bool verbose = false) {
  LtcSweepResult r;
  r.roughnesses = roughnesses, r.thetas = thetas;
  for (const LightPlacement& p : IssuePlacements(0)) r.placements.push_back(p.name);
  const size_t np = r.placements.size(), nt = thetas.size();
  std::vector<std::vector<double>> signedRel(roughnesses.size() * nt, std::vector<double>(np, NAN));
  tbb::parallel_for(size_t(0), roughnesses.size() * nt, [&](size_t cell) {
    const float roughness = roughnesses[cell / nt], theta = thetas[cell % nt];
    const float cosTheta = std::cos(theta * Pi / 180);
    const GgxCosLobe lobe(roughness, cosTheta);
    const LtcModel m = model(roughness, cosTheta);
    const std::vector<LightPlacement> lights = IssuePlacements(theta);
    std::vector<std::vector<Vec3f>> polys;
    for (const LightPlacement& l : lights) polys.push_back(l.poly);
    const std::vector<double> truth = BrdfPolygonIntegrals(lobe, polys, n, 17 + cell);
    for (size_t k = 0; k < np; ++k) {
      const int count = int(polys[k].size());
      const double approx = m.magnitude * (m.ltcScale * m.ltc.PolygonIntegral(polys[k].data(), count, false) +
                                           m.cosineWeight * ClampedCosineIntegral(polys[k].data(), count, false));
      if (verbose)
        std::printf("[ LTC sweep ] r %.2f theta %4.1f %-20s BRDF %.5f LTC %.5f (%+.4f)\n", roughness, theta,
                    lights[k].name.c_str(), truth[k], approx, truth[k] > 0 ? approx / truth[k] - 1 : 0.0);
      if (truth[k] >= 0.01 * m.magnitude) signedRel[cell][k] = approx / truth[k] - 1;
    }
  });
  r.byPlacement.assign(roughnesses.size(), std::vector<LtcErrorStats>(np));
  r.byRoughness.assign(roughnesses.size(), {});
  for (size_t cell = 0; cell < signedRel.size(); ++cell)
    for (size_t k = 0; k < np; ++k)
      if (!std::isnan(signedRel[cell][k])) {
        r.byPlacement[cell / nt][k].Add(signedRel[cell][k]);
        r.byRoughness[cell / nt].Add(signedRel[cell][k]);
      }
  return r;
}

inline void PrintLtcSweep(const LtcSweepResult& r, const char* tag, bool perPlacement) {
  std::printf("[ %s ] roughness | mean |rel. err.|  max  | mean signed | lights counted\n", tag);
  for (size_t i = 0; i < r.roughnesses.size(); ++i) {
    const LtcErrorStats& s = r.byRoughness[i];
    std::printf("[ %s ]    %4.2f   |     %6.4f      %6.4f |   %+7.4f   | %d\n", tag, r.roughnesses[i], s.Mean(),
                s.maxRel, s.MeanSigned(), s.count);
    if (!perPlacement) continue;
    for (size_t k = 0; k < r.placements.size(); ++k) {
      const LtcErrorStats& p = r.byPlacement[i][k];
      std::printf("[ %s ]        %-20s mean %6.4f max %6.4f signed %+7.4f (%d)\n", tag, r.placements[k].c_str(),
                  p.Mean(), p.maxRel, p.MeanSigned(), p.count);
    }
  }
}

}  // namespace penumbra::test
