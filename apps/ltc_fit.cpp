// ltc-fit: fits the LTC table of penumbra's GGX lobe and writes it as C++ data
// (src/penumbra/ltc/ltc_table_data.inc, compiled into the library). See ltc_fit.h for the
// method and ltc_table.h for the table's parameterisation.

#include "penumbra/ltc/ltc_fit.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "penumbra/util/log.h"
#include "penumbra/util/output_file.h"
#include "penumbra/util/progress.h"

using namespace penumbra;

int main(int argc, char** argv) {
  LtcFitOptions options;
  std::string output = "ltc_table_data.inc";
  int threads = 0;
  bool quiet = false;

  CLI::App app{"ltc-fit: fit penumbra's LTC table (GGX, Heitz et al. 2016) and write it as C++ data"};
  app.add_option("--size,-n", options.size, "Table entries per axis (roughness and sqrt(1 - cos theta))")
      ->check(CLI::Range(2, 1024))
      ->capture_default_str()
      ->group("Table");
  app.add_option("--fit-samples", options.fitSamples,
                 "Samples per axis of each strategy (BRDF and LTC) in the fitting error")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--albedo-samples", options.albedoSamples, "Samples per axis for the magnitude and Fresnel terms")
      ->check(CLI::Range(2, 65536))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--max-evaluations", options.maxEvaluations, "Error evaluations per Nelder-Mead run")
      ->check(CLI::Range(10, 1000000))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--restarts", options.restarts, "Nelder-Mead restarts from the best point")
      ->check(CLI::Range(0, 100))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--tolerance", options.tolerance, "Relative spread of the simplex values that ends a run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--parameter-tolerance", options.parameterTolerance,
                 "Size of the simplex (in ln m11, ln m22, m13, phi) that ends a run, with --tolerance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group("Fit");
  std::string frame = "fitted";
  app.add_option("--frame", frame,
                 "Frame of M = R(phi) [[m11,0,m13],[0,m22,0],[0,0,1]]: phi fitted too (fitted), the lobe's "
                 "average direction (average, as LTC 2016's code) or the normal (normal: phi = 0)")
      ->check(CLI::IsMember({"fitted", "average", "normal"}))
      ->capture_default_str()
      ->group("Fit");
  std::string objective = "polygons";
  app.add_option("--objective", objective,
                 "What the fit minimises: the paper's |f cos - A D|^3 (paper), or, from that fit and the warm "
                 "start, the error of integrals over lights with (polygons) or without (polygons-ltc) a share of the "
                 "clamped cosine (docs/ltc.md)")
      ->check(CLI::IsMember({"paper", "polygons", "polygons-ltc"}))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--polygon-samples", options.polygonSamples,
                 "Samples per axis for the true integrals over the fitting lights (--objective polygons)")
      ->check(CLI::Range(8, 4096))
      ->capture_default_str()
      ->group("Fit");
  app.add_option("--output,-o", output, "The C++ data file to write")->capture_default_str()->group("Output");
  app.add_option("--threads,-t", threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024))
      ->group("Output");
  app.add_flag("--quiet,-q", quiet, "No progress bar or summary")->group("Output");
  CLI11_PARSE(app, argc, argv);
  options.objective = objective == "paper"          ? LtcObjective::Paper
                      : objective == "polygons-ltc" ? LtcObjective::PolygonsLtcOnly
                                                    : LtcObjective::Polygons;
  options.frame = frame == "normal" ? LtcFrame::Normal : frame == "average" ? LtcFrame::Average : LtcFrame::Fitted;

  try {
    SetQuiet(quiet);
    std::unique_ptr<tbb::global_control> threadLimit;
    if (threads > 0)
      threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

    // The command as typed, for the header of the generated file (the output path as given).
    std::string command = "ltc-fit";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

    const auto start = std::chrono::steady_clock::now();
    std::vector<LtcFitResult> table;
    {
      ProgressBar bar("Fitting LTCs", uint64_t(options.size) * options.size, !quiet);
      table = FitLtcTable(options, [&] { bar.Advance(); });
      bar.Done();
    }
    const std::vector<float> sphere = ComputeSphereTable(options.size);
    WriteTextFileAtomically(output, LtcTableSource(table, sphere, options, command));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    // Summarise: total Nelder-Mead effort and the time.
    long evaluations = 0;
    for (const LtcFitResult& r : table) evaluations += r.evaluations;
    char summary[256];
    std::snprintf(summary, sizeof summary,
                  "%dx%d LTC table written to %s in %.1f s (%ld error evaluations, %d threads)", options.size,
                  options.size, output.c_str(), seconds, evaluations,
                  threads > 0 ? threads : int(tbb::info::default_concurrency()));
    Info(summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ltc-fit: %s\n", e.what());
    return 1;
  }
  return 0;
}
