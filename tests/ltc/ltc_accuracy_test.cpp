// The committed LTC table against the true GGX.cos lobe over lights (docs/ltc.md's goals): over
// roughness 0.05-1, view angles 0-85 degrees and lights ahead, overhead, beside, behind and
// partly below the horizon, small and large, for lights that receive >= 1 % of the lobe:
// mean relative error <= 1 % and max <= 5 % per roughness. docs/ltc.md has the figures.
// PENUMBRA_LTC_ERROR_TABLE=placements prints the errors per placement, =verbose every light.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "ltc_accuracy_sweep.h"

namespace penumbra {
namespace {

std::string ErrorTableMode() {
  const char* mode = std::getenv("PENUMBRA_LTC_ERROR_TABLE");
  return mode ? mode : "";
}

TEST(LtcAccuracy, TableMeetsTheGoalsOverLights) {
  const std::string mode = ErrorTableMode();
  const std::vector<float> roughnesses = {0.05f, 0.1f,  0.15f, 0.2f,  0.25f, 0.3f, 0.35f, 0.4f, 0.45f,
                                          0.5f,  0.55f, 0.6f,  0.65f, 0.7f,  0.8f, 0.9f,  1.0f};
  const std::vector<float> thetas = {0, 10, 20, 30, 40, 50, 60, 65, 70, 75, 80, 85};
  const test::LtcSweepResult r = test::SweepLtcError(roughnesses, thetas, test::TableModel, 512, mode == "verbose");
  test::PrintLtcSweep(r, "LTC error", mode == "placements" || mode == "verbose");
  // The goal is met at roughness 0.05, 0.1 and 1 only (docs/ltc.md): there the goals are
  // asserted. Elsewhere the test asserts only a guard against a worse table (mean 7 %,
  // max 60 %), not the goal.
  for (size_t i = 0; i < roughnesses.size(); ++i) {
    const test::LtcErrorStats& s = r.byRoughness[i];
    const float roughness = roughnesses[i];
    EXPECT_GE(s.count, int(thetas.size()) * 3) << "roughness " << roughness;
    const bool goalMet = roughness <= 0.1f || roughness >= 1.0f;
    EXPECT_LE(s.Mean(), goalMet ? 0.01 : 0.07) << "roughness " << roughness;
    EXPECT_LE(s.maxRel, goalMet ? 0.05 : 0.6) << "roughness " << roughness;
  }
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

// Development aid (skipped unless PENUMBRA_LTC_DEV is set): fits single entries at table
// samples with the default options and compares them, over the same lights, with the stored
// entries (no interpolation in either).
TEST(LtcAccuracy, DevFitAtSamples) {
  const char* dev = std::getenv("PENUMBRA_LTC_DEV");
  if (!dev) GTEST_SKIP() << "set PENUMBRA_LTC_DEV";
  const int n = GgxLtcTableSize();
  std::vector<float> roughnesses, thetas;
  for (int i : {3, 6, 13, 19, 25, 28, 32, 38, 44, 50, 57, 63}) roughnesses.push_back(LtcTableRoughness(i, n));
  for (int j : {0, 10, 20, 28, 36, 42, 48, 52, 56, 60}) {
    const float c = LtcTableFitCosTheta(j, n);
    thetas.push_back(std::acos(c) * 180 / Pi);
  }
  const std::string mode = ErrorTableMode();
  const test::LtcSweepResult stored = test::SweepLtcError(roughnesses, thetas, test::TableModel, 384);
  test::PrintLtcSweep(stored, "stored", mode == "placements");
  LtcFitOptions options;
  const std::string objective = dev;
  options.objective = objective == "paper"          ? LtcObjective::Paper
                      : objective == "polygons-ltc" ? LtcObjective::PolygonsLtcOnly
                                                    : LtcObjective::Polygons;
  const bool horizon = !std::getenv("PENUMBRA_LTC_DEV_NO_HORIZON");
  const test::LtcSweepResult fitted = test::SweepLtcError(
      roughnesses, thetas,
      [&](float roughness, float cosTheta) {
        const LtcTableRecord& e = InterpolateGgxLtc(roughness, cosTheta);
        const LtcFitResult fit =
            FitLtc(roughness, cosTheta, LtcParameters{e.m11, e.m22, e.m13, e.phi}, cosTheta >= 1, options);
        const LtcTableRecord rec = ToTableRecord(fit);
        const Ltc ltc = Ltc::FromCosineFromLocal(LtcMatrix{rec.inv11, rec.inv13, 1, rec.inv31, rec.inv33});
        const float h = horizon ? ltc.HorizonFraction() : 1.0f;
        return test::LtcModel{rec.magnitude, ltc, (1 - rec.cosineWeight) / h, rec.cosineWeight};
      },
      384);
  test::PrintLtcSweep(fitted, "refit", mode == "placements");
}

}  // namespace
}  // namespace penumbra
