#include "penumbra/study/report_html.h"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "penumbra/util/markup.h"

namespace penumbra {

namespace {

std::string Escape(const std::string& text) { return EscapeMarkup(text); }

std::string Number(double v, int digits = 4) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

// What each method is, for a reader who has not seen the code or the paper.
const char* MethodsHtml = R"(
<dl>
<dt>reference</dt><dd>Monte Carlo ground truth: many random directions per pixel towards the lights and the
material, each checked for occluders with a shadow ray. Slow but exact in the limit.</dd>
<dt>ratio</dt><dd>The ratio estimator of Heitz, Hill &amp; McGuire (2018). The unshadowed light U is computed
exactly in closed form (linearly transformed cosines); only the <em>fraction of it that is shadowed</em> is estimated
with a few shadow rays, as S<sub>N</sub>/U<sub>N</sub> (the same rays' estimates with and without occluders), then
denoised. Where nothing blocks the light the ratio is exactly 1, so unshadowed regions and highlights are noise-free;
noise remains only in penumbrae, where the denoiser removes it.</dd>
<dt>ratio --no-denoise</dt><dd>The same ratio U&middot;S<sub>N</sub>/U<sub>N</sub> without the denoiser: the noise the
denoiser starts from.</dd>
<dt>stochastic</dt><dd>"Go fully stochastic": S<sub>N</sub> alone, the plain Monte Carlo estimate from the same shadow
rays. Unbiased, but noisy everywhere, highlights included.</dd>
<dt>stochastic --denoise</dt><dd>S<sub>N</sub> passed through the same denoiser. Noise is reduced, but the denoiser
also blurs the shading detail (highlights, textures) that the ratio keeps exact.</dd>
<dt>average-visibility</dt><dd>"Just ray trace soft shadows": U times the light's average visibility. Right on matte
surfaces, wrong on glossy ones, where the visible part of the light matters, not only how much of it is visible.</dd>
<dt>hard-shadow</dt><dd>U times the visibility of the light's centre: one ray, hard shadow edges.</dd>
<dt>ratio --frames K</dt><dd>The ratio estimator accumulated over K frames of the still camera
(<code>penumbra render --method ratio --frames K</code>): every frame's camera rays go through another point of the
pixel (jitter), and S<sub>N</sub>, U<sub>N</sub> and U are averaged over the frames, so the image converges to the
box-filtered truth (edges anti-aliased, penumbrae from K times the shadow rays) while the denoiser steps back. Its
time is that of all K frames.</dd>
<dt>analytic</dt><dd>U alone: exact unshadowed shading, no shadows at all. The speed limit of the G-buffer methods.</dd>
<dt>plain Monte Carlo</dt><dd>The reference renderer at few samples per pixel, box-filtered like the reference: the
curve the equal-error speed-up is measured on.</dd>
</dl>
)";

}  // namespace

std::string StudyReportHtml(const StudyReport& r) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>penumbra study: "
    << Escape(r.scene) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}\n"
    << "figure{display:inline-block;margin:0 8px 12px 0;vertical-align:top;max-width:"
    << std::max(160, std::min(r.width, 420)) << "px}\n"
    << "figure img{display:block;image-rendering:pixelated;border:1px solid #ccc;max-width:100%}\n"
    << "figure.crop{max-width:none}\n"
    << "figcaption{font-size:12px}\n table{border-collapse:collapse;font-size:13px}\n"
    << "td,th{border:1px solid #ccc;padding:3px 7px;text-align:right} th{background:#f0f0f0}\n"
    << "td.l{text-align:left} .crop img{image-rendering:pixelated} dt{font-weight:bold;margin-top:6px}\n"
    << ".box{background:#f6f6ff;border:1px solid #ccd;padding:8px 14px}\n</style>\n</head>\n<body>\n";

  // Summary and the speed-up first: the answer, then the evidence.
  h << "<h1>penumbra study: " << Escape(r.scene) << "</h1>\n";
  h << "<p>" << r.width << "&times;" << r.height << " pixels, camera '" << Escape(r.camera) << "', " << r.triangles
    << " triangles, " << r.lights << " area light" << (r.lights == 1 ? "" : "s") << ", " << r.threads
    << " threads. Reference: " << Escape(r.referenceDescription) << ". All images are shown with the same exposure ("
    << Number(r.exposure, 3) << " stops"
    << (r.autoExposure ? ", chosen so that the reference's 99th-percentile brightness is white; --exposure sets it"
                       : "")
    << "). "
    << "Every time is the wall-clock time of one frame, G-buffer included; that of <b>ratio --frames K</b> is the sum "
       "of its K frames' passes.</p>\n";

  h << "<h2>Equal-error speed-up over plain Monte Carlo</h2>\n<div class=\"box\">\n";
  auto speedup = [&](const Speedup& s, const std::string& metric) {
    if (!s.valid) {
      h << "<p>By " << metric << ": not measurable (the Monte Carlo curve is flat or has too few points).</p>\n";
      return;
    }
    h << "<p>By " << metric << ": the ratio estimator at " << r.shownSpp << " shadow ray"
      << (r.shownSpp == 1 ? "" : "s") << " per light per pixel reaches " << metric << " " << Number(s.error) << " in "
      << Number(s.time, 3) << " ms. Plain Monte Carlo needs about " << Number(s.monteCarloTime, 3)
      << " ms for the same error"
      << (s.extrapolated ? " (extrapolated beyond its measured curve in log-log, so only an estimate)"
                         : " (interpolated along its curve in log-log)")
      << ": <strong>" << Number(s.factor, 3) << "&times; faster</strong>.</p>\n";
  };
  speedup(r.speedup, "relative MSE");
  speedup(r.speedupFlip, "mean FLIP");
  if (!r.framesSpeedups.empty()) {
    h << "<p>The ratio accumulated over K frames of the still camera (<b>ratio --frames K</b>, " << r.shownSpp
      << " shadow ray" << (r.shownSpp == 1 ? "" : "s")
      << " per light per pixel and frame), each K at its own error "
         "and the time of all its frames (* = extrapolated beyond Monte Carlo's measured curve):</p>\n<table>\n"
         "<tr><th>K</th><th>time (ms)</th><th>relMSE</th><th>Monte Carlo (ms)</th><th>speed-up by relMSE</th>"
         "<th>FLIP</th><th>Monte Carlo (ms)</th><th>speed-up by FLIP</th></tr>\n";
    auto cells = [&](const Speedup& s) {
      h << "<td>" << Number(s.error) << "</td>";
      if (!s.valid) h << "<td>&ndash;</td><td>&ndash;</td>";
      else
        h << "<td>" << Number(s.monteCarloTime, 3) << "</td><td><b>" << Number(s.factor, 3) << "&times;</b>"
          << (s.extrapolated ? "*" : "") << "</td>";
    };
    for (const FramesSpeedup& f : r.framesSpeedups) {
      h << "<tr><td>" << f.frames << "</td><td>" << Number(f.relMse.time, 4) << "</td>";
      cells(f.relMse);
      cells(f.flip);
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  h << "<p>The ratio estimator is consistent but not unbiased (the LTC fit and the denoiser), so its error stops "
       "falling at some point while Monte Carlo's keeps falling: the speed-up holds at the error level "
       "named.</p>\n</div>\n";

  h << "<h2>The methods</h2>\n" << MethodsHtml;

  // The gallery.
  h << "<h2>Images</h2>\n<p>The G-buffer methods at " << r.shownSpp << " shadow ray" << (r.shownSpp == 1 ? "" : "s")
    << " per light per pixel; plain Monte Carlo at the sample count whose time is closest to the ratio's. Every other "
       "sample count is in the table below and in <code>images/</code>; click an image for its full size.</p>\n";
  for (const GalleryEntry& e : r.gallery)
    h << "<figure><a href=\"" << e.image << "\"><img src=\"" << e.image << "\" alt=\"" << Escape(e.label)
      << "\"></a><figcaption><b>" << Escape(e.label) << "</b><br>" << Escape(e.caption) << "</figcaption></figure>\n";

  // The crops.
  if (!r.regions.empty()) {
    h << "<h2>Zoomed crops</h2>\n<p>Regions chosen automatically from the reference, enlarged with nearest-neighbour "
         "pixels:</p>\n<ul>\n";
    for (const CropRegion& c : r.regions)
      h << "<li><b>" << c.name << "</b>: " << Escape(c.description) << ", " << c.size << "&times;" << c.size
        << " pixels at (" << c.x << ", " << c.y << "), shown at exposure " << Number(c.exposure, 3)
        << " stops (the same for every method)</li>\n";
    h << "</ul>\n";
    for (size_t k = 0; k < r.regions.size(); ++k) {
      h << "<h3>" << r.regions[k].name << "</h3>\n<div class=\"crop\">\n";
      for (const GalleryEntry& e : r.gallery)
        if (k < e.crops.size())
          h << "<figure class=\"crop\"><img src=\"" << e.crops[k] << "\" alt=\"" << Escape(e.label) << "\"><figcaption>"
            << Escape(e.label) << "</figcaption></figure>\n";
      h << "</div>\n";
    }
  }

  // The error maps.
  h << "<h2>Error maps</h2>\n<p>Per-pixel FLIP error against the reference (Andersson et al. 2020; HDR-FLIP): how "
       "visible a difference is to a person, black = none, yellow = large.</p>\n";
  for (const GalleryEntry& e : r.gallery)
    if (!e.errorImage.empty())
      h << "<figure><a href=\"" << e.errorImage << "\"><img src=\"" << e.errorImage << "\" alt=\"error of "
        << Escape(e.label) << "\"></a><figcaption>" << Escape(e.label) << "</figcaption></figure>\n";

  // S/U.
  h << "<h2>The correct soft shadow S/U</h2>\n<p>What the ratio estimator multiplies the exact unshadowed shading U "
       "by: the fraction of the light that reaches each pixel, white = fully lit, black = fully shadowed. Left: "
       "denoised (used by <b>ratio</b>); right: raw S<sub>N</sub>/U<sub>N</sub> (used by <b>ratio --no-denoise</b>). "
       "Noise appears only where the shadow is partial.</p>\n";
  h << "<figure><img src=\"" << r.shadowRatio
    << "\" alt=\"denoised S/U\"><figcaption>denoised S/U</figcaption></figure>\n";
  h << "<figure><img src=\"" << r.shadowRatioRaw
    << "\" alt=\"raw S/U\"><figcaption>raw S<sub>N</sub>/U<sub>N</sub>"
       "</figcaption></figure>\n";

  // The table.
  h << "<h2>Metrics</h2>\n<p>Against the reference, over all pixels. relMSE = mean of "
       "(a&minus;b)&sup2;/(b&sup2;+0.01); "
       "MRAE = mean |a&minus;b|/(|b|+0.01); SSIM: 1 = identical; FLIP: 0 = identical. The same figures come from "
       "<code>penumbra compare images/NAME.exr reference.exr</code>. Also in <a href=\""
    << r.csv << "\">" << r.csv << "</a>.</p>\n";
  h << "<table>\n<tr><th>method</th><th>spp</th><th>frames</th><th>time "
       "(ms)</th><th>relMSE</th><th>RMSE</th><th>MRAE</th>"
       "<th>SSIM</th><th>FLIP</th><th>image</th></tr>\n";
  for (const StudyRun& run : r.runs)
    h << "<tr><td class=\"l\">" << Escape(run.label) << "</td><td>"
      << (run.spp > 0 ? std::to_string(run.spp) : "&ndash;") << "</td><td>" << run.frames << "</td><td>"
      << Number(run.milliseconds, 4) << "</td><td>" << Number(run.relMse) << "</td><td>" << Number(run.rmse)
      << "</td><td>" << Number(run.mrae) << "</td><td>" << Number(run.ssim) << "</td><td>" << Number(run.flipMean)
      << "</td><td class=\"l\"><a href=\"" << run.image << "\">png</a> <a href=\"" << run.exr << "\">exr</a> <a href=\""
      << run.errorImage << "\">error</a></td></tr>\n";
  h << "</table>\n";

  // The plot.
  h << "<h2>Convergence</h2>\n<p>Relative MSE against the time per frame, both on log scales; each point is one "
       "sample count (more samples: further right). Lower left is better. Methods whose curve levels off are "
       "biased (average-visibility and hard-shadow converge to something other than the reference).</p>\n";
  h << "<img src=\"" << r.plot << "\" alt=\"convergence plot\">\n";
  h << "<p>The same with mean FLIP, which weighs visible structure (blotches, blur) more than relative MSE:</p>\n";
  h << "<img src=\"" << r.plotFlip << "\" alt=\"convergence plot, FLIP\">\n";

  // The temporal-stability figure.
  if (!r.stability.empty()) {
    h << "<h2>Temporal stability</h2>\n<p>" << Escape(r.stabilityDescription)
      << ". The figure is the mean over pixels of each pixel's standard deviation of luminance over those frames, "
         "in screen space (pixel (x, y) of every frame as rendered, whatever it sees; pixels that see an emitter are "
         "left out). On the still camera it is the flicker alone; on the dolly the image's own motion adds to it, as "
         "the noise-free analytic U shows. Lower is steadier; relative: to the mean luminance. Also in <a href=\""
      << r.stabilityCsv << "\">" << r.stabilityCsv << "</a>.</p>\n<table>\n"
      << "<tr><th>configuration</th><th>still camera</th><th>relative</th><th>dolly</th><th>relative</th></tr>\n";
    auto relative = [&](double std, double luminance) {
      return luminance > 0 ? Number(100 * std / luminance, 3) + "%" : std::string("&ndash;");
    };
    for (const StudyStability& t : r.stability)
      h << "<tr><td class=\"l\">" << Escape(t.label) << "</td><td>" << Number(t.stillStd) << "</td><td>"
        << relative(t.stillStd, t.meanLuminance) << "</td><td>" << Number(t.dollyStd) << "</td><td>"
        << relative(t.dollyStd, t.meanLuminance) << "</td></tr>\n";
    h << "</table>\n";
  }
  // The light-count sweep.
  if (!r.lightSweep.empty()) {
    h << "<h2>Light-count sweep</h2>\n<p>The scene lit by its first k lights (the others dark), each count against "
         "its own box-filtered reference of "
      << r.lightSweepReferenceSpp
      << " samples per pixel: the ratio with one "
         "shadow ray per light and pixel, with a fixed ray budget per pixel over all lights "
         "(<code>--ray-budget</code>), "
         "and plain Monte Carlo. relMSE &times; time is the efficiency (lower is better; for an unbiased estimator it "
         "does not change with the sample count). Also in <a href=\""
      << r.lightSweepCsv << "\">" << r.lightSweepCsv << "</a>.</p>\n";
    h << "<img src=\"" << r.lightSweepPlot << "\" alt=\"light-count sweep\">\n<table>\n"
      << "<tr><th>lights</th><th>method</th><th>shadow rays or spp</th><th>time (ms)</th><th>relMSE</th>"
         "<th>relMSE &times; ms</th><th>FLIP</th></tr>\n";
    for (const LightSweepRun& run : r.lightSweep)
      h << "<tr><td>" << run.lights << "</td><td class=\"l\">" << Escape(run.label) << "</td><td>" << run.rays
        << "</td><td>" << Number(run.milliseconds, 4) << "</td><td>" << Number(run.relMse) << "</td><td>"
        << Number(run.relMse * run.milliseconds) << "</td><td>" << Number(run.flipMean) << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<p style=\"font-size:12px;color:#666\">Written by <code>penumbra study</code>.</p>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace penumbra
