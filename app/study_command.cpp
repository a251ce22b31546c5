// `propice study`: convergence (speed vs accuracy over a sweep) and stability (time step,
// contact detection, horizon factor), each writing CSV tables and PNG charts to --out.
#include "app/study_command.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>

#include "app/progress.hpp"
#include "core/analysis/stability.hpp"
#include "core/analysis/study.hpp"
#include "core/base/csv_text.hpp"
#include "core/base/errors.hpp"
#include "core/run/probe_cache.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/snapshot_builder.hpp"
#include "core/run/stepping_plan.hpp"
#include "render/charts.hpp"
#include "render/offscreen_context.hpp"
#include "render/scene_view.hpp"

namespace propice::app {

namespace {

namespace fs = std::filesystem;

std::string fmt(double v, int digits = 3) {
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

std::vector<double> parseNumbers(const std::string& option, const std::string& text) {
  std::vector<double> out;
  for (const std::string& item : splitFields(text, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(option + " " + text, "expected comma-separated numbers, got '" + item + "'");
    }
  }
  if (out.empty()) throw InputError(option, "give at least one value");
  return out;
}

void savePng(const Image& image, const fs::path& path) {
  writePng(image, path.string(), 6);
  std::fprintf(stderr, "wrote %s (%dx%d)\n", path.string().c_str(), image.width, image.height);
}

// ---------------------------------------------------------------- convergence

struct ConvergenceArgs {
  std::string scene;
  std::vector<std::string> overrides;
  std::vector<std::string> vary;
  std::string precision;
  int histories = 1;
  bool keepLoads = false;
  double from_s = 0;
  std::string out = "study";
};

// The chart note of `--from`: empty when the metrics are the whole run's.
std::string metricsWindowNote(const Study& study) {
  if (!(study.metricsFrom() > 0)) return "";
  return "load metrics over t >= " + fmt(study.metricsFrom()) + " s of each run";
}

ChartSpec speedAccuracyChart(const Study& study) {
  ChartSpec chart;
  chart.title = "Speed vs accuracy: " + study.baseScene().name;
  chart.xLabel = "wall time, s (log scale)";
  chart.yLabel = "relative error, largest over " + std::to_string(study.metricNames().size()) +
                 " metric" + (study.metricNames().size() == 1 ? "" : "s") + " (log scale)";
  chart.logX = chart.logY = true;
  // One series per combination of the non-dx axes (e.g. per m), labelled by the full variant.
  std::map<std::string, ChartSeries> groups;
  std::vector<std::string> order;
  std::vector<std::pair<double, double>> front;
  std::vector<ChartSeries> bars;
  double lo = 1e300, hi = 0, elo = 1e300, ehi = 0;
  for (const VariantResult& r : study.results()) {
    if (!r.failure.empty()) continue;
    std::string group;
    for (const auto& [key, value] : r.variant.settings) {
      if (key == "ice.dx") continue;
      StudyVariant one;
      one.settings.push_back({key, value});
      group += (group.empty() ? "" : " ") + one.label();
    }
    if (group.empty()) group = "variants";
    if (!groups.count(group)) {
      ChartSeries s;
      s.name = group;
      s.color = chartColor(order.size());
      s.marker = 4;  // circle
      s.markerSize = 12;
      groups[group] = s;
      order.push_back(group);
    }
    if (r.error <= 0) continue;  // the reference itself: error 0 has no place on a log axis
    ChartSeries& s = groups[group];
    s.x.push_back(r.wall_s);
    s.y.push_back(r.error);
    s.labels.push_back(r.variant.label());
    if (r.pareto) front.push_back({r.wall_s, r.error});
    lo = std::min(lo, r.wall_s);
    hi = std::max(hi, r.wall_s);
    elo = std::min(elo, r.error);
    ehi = std::max(ehi, r.error);
    // With histories: a bar of +-2 standard errors of the largest error's metric.
    const auto worst = std::max_element(r.errors.begin(), r.errors.end()) - r.errors.begin();
    const double se = static_cast<std::size_t>(worst) < r.errorSes.size() ? r.errorSes[worst] : 0;
    if (se > 0) {
      ChartSeries bar;
      bar.style = ChartSeries::Style::Line;
      bar.color = s.color;
      bar.lineWidth = 1.5;
      bar.x = {r.wall_s, r.wall_s};
      bar.y = {std::max(r.error - 2 * se, r.error / 100), r.error + 2 * se};
      bars.push_back(bar);
      ehi = std::max(ehi, bar.y[1]);  // the lower end may run off the axis: consistent with 0
    }
  }
  std::sort(front.begin(), front.end());
  ChartSeries pareto;
  pareto.name = "Pareto front";
  pareto.style = ChartSeries::Style::Line;
  pareto.color = {0, 0, 0};
  pareto.dashed = true;
  for (const auto& [x, y] : front) {
    pareto.x.push_back(x);
    pareto.y.push_back(y);
  }
  chart.series.push_back(pareto);
  for (const std::string& g : order) chart.series.push_back(groups[g]);
  for (const ChartSeries& bar : bars) chart.series.push_back(bar);
  if (hi > 0) {
    // Room on the right for the labels, a decade margin in error.
    chart.xRange = std::array<double, 2>{lo / 1.5, hi * 4};
    chart.yRange = std::array<double, 2>{elo / 3, ehi * 3};
  }
  chart.notes.push_back("reference: " + study.referenceDescription());
  if (const std::string note = metricsWindowNote(study); !note.empty()) chart.notes.push_back(note);
  if (study.histories() > 1) {
    chart.notes.push_back("each point: the mean of " + std::to_string(study.histories()) +
                          " fracture histories; bars: +-2 standard errors (one that runs off the "
                          "bottom: consistent with no error)");
  }
  for (const VariantResult& r : study.results()) {
    if (r.reference) {
      chart.notes.push_back("reference variant " + r.variant.label() + ": " + fmt(r.wall_s) +
                            " s (error 0, not drawn)");
    }
  }
  return chart;
}

// One metric over the variants, for sweeps that are not resolutions (a depth of cut, a
// strength): the ensemble mean of each variant with +-2 standard errors of the mean, the
// variants in the order of the --vary list.
ChartSpec metricByVariantChart(const Study& study, std::size_t metric) {
  ChartSpec chart;
  const std::string& name = study.metricNames()[metric];
  chart.title = name + " by variant: " + study.baseScene().name;
  chart.xLabel = "variant (listed below)";
  chart.yLabel = name;
  chart.width = 800;
  chart.height = 560;
  ChartSeries means;
  means.name = study.histories() > 1 ? "ensemble mean, +-2 standard errors" : "one run";
  means.color = chartColor(metric);
  means.marker = 4;  // circle
  means.markerSize = 12;
  double lo = 1e300, hi = -1e300;
  std::vector<ChartSeries> bars;
  if (const std::string note = metricsWindowNote(study); !note.empty()) chart.notes.push_back(note);
  int index = 0;
  for (const VariantResult& r : study.results()) {
    ++index;
    if (!r.failure.empty()) continue;
    const double mean = r.metrics[metric];
    const double se =
        metric < r.spreads.size() ? r.spreads[metric] / std::sqrt(double(study.histories())) : 0;
    means.x.push_back(index);
    means.y.push_back(mean);
    means.labels.push_back(std::to_string(index));
    chart.notes.push_back(std::to_string(index) + ": " + r.variant.label());
    lo = std::min(lo, mean - 2 * se);
    hi = std::max(hi, mean + 2 * se);
    if (se > 0) {
      ChartSeries bar;
      bar.style = ChartSeries::Style::Line;
      bar.color = means.color;
      bar.lineWidth = 1.5;
      bar.x = {double(index), double(index)};
      bar.y = {mean - 2 * se, mean + 2 * se};
      bars.push_back(bar);
    }
  }
  ChartSeries line = means;
  line.name.clear();
  line.labels.clear();
  line.style = ChartSeries::Style::Line;
  chart.series.push_back(line);
  chart.series.push_back(means);
  for (const ChartSeries& bar : bars) chart.series.push_back(bar);
  if (hi >= lo) {
    const double pad = 0.15 * std::max(hi - lo, 1e-12);
    chart.xRange = std::array<double, 2>{0.5, index + 1.5};  // room for the labels
    chart.yRange = std::array<double, 2>{std::min(lo - pad, 0.0), std::max(hi + pad, 0.0)};
  }
  return chart;
}

// The cost estimate of one variant, as `propice run` would show it. The study steps on the
// calling thread's OpenMP threads (all cores unless --threads), with the stencil where it
// applies (runToEnd builds with BondLayout::Best). The variant's model is built and a step of
// it timed, as `run` does: the probe's figures alone, without the scene's bodies, supports and
// layers, put the milling variants at m = 3 at 0.50-0.70 of their wall time (the resolved
// scene at dx 5-2.1 mm, 2026-12-24), a timed step at 1.02-1.31 on a quiet minute of the
// machine (docs/performance.md, "Studies, and a step timed on shared cores"). Above
// kTimedStepMaxBonds, where the step is not timed and the model would be built only to be
// dropped, the scene's counts stand.
struct StudyEstimate {
  double expectedWallTime_s = 0;
  bool stepTimedOnModel = false;
  // Other processes' cores while the step was timed, where that load left the timing out.
  double unusedTimingBusyCores = -1;
};
StudyEstimate estimateStudyVariant(const Scene& scene) {
  const ProbeFigures probe = cachedProbe(probeKeyOf(scene), defaultProbeCacheOptions());
  const int threads = omp_get_max_threads();
  const RunEstimate counts = estimateRun(scene);
  RunSize size = runSizeOf(counts);
  if (size.bonds <= kTimedStepMaxBonds) size = timedRunSizeOf(*buildModel(scene), probe, threads);
  const CostEstimate cost = estimateCost(probe, size, size.stencilPossible, threads);
  return {cost.expectedWallTime, cost.stepTimedOnModel,
          timedStepTakenUnderLoad(size) ? size.timedOtherBusyCores : -1};
}

int runConvergence(const ConvergenceArgs& args) {
  std::vector<StudyAxis> axes;
  for (const std::string& v : args.vary) axes.push_back(parseStudyAxis(v));
  if (!args.precision.empty()) axes.push_back(parseStudyAxis("precision=" + args.precision));
  Study study(args.scene, args.overrides, axes, args.histories);
  study.measureFrom(args.from_s);
  // Threads the user did not ask for follow the cores other processes leave free.
  study.fitTeamToFreeCores(requestedThreads(0) == 0);
  if (args.keepLoads) study.keepLoadsIn((fs::path(args.out) / "loads").string());
  fs::create_directories(args.out);
  std::fprintf(
      stderr, "study convergence: %s, %zu variants x %d histories%s\n",
      study.baseScene().name.c_str(), study.variants().size(), study.histories(),
      args.from_s > 0 ? (", load metrics from t = " + fmt(args.from_s) + " s").c_str() : "");
  std::vector<double> estimated;
  double estimatedTotal = 0;
  int timedVariants = 0;
  double busiest = -1;  // the most cores other processes kept busy beside an unused timing
  for (const StudyVariant& v : study.variants()) {
    std::vector<std::string> overrides = args.overrides;
    for (const std::string& o : v.overrides()) overrides.push_back(o);
    try {
      const StudyEstimate e = estimateStudyVariant(loadScene(args.scene, overrides));
      estimated.push_back(e.expectedWallTime_s);
      timedVariants += e.stepTimedOnModel ? 1 : 0;
      busiest = std::max(busiest, e.unusedTimingBusyCores);
    } catch (const InputError&) {
      estimated.push_back(0);  // the variant fails when it runs, and says why then
    }
    estimatedTotal += estimated.back() * study.histories();
  }
  std::string load;
  if (busiest >= 0) {
    load = "; steps timed while other processes kept up to " + fmt(busiest, 2) +
           " cores busy are not used";
  }
  std::fprintf(stderr,
               "  expected stepping time about %s (cost estimate, machine probe; %d of %zu "
               "variants' steps timed at their start and in the middle of their run%s)\n",
               formatDuration(estimatedTotal).c_str(), timedVariants, study.variants().size(),
               load.c_str());
  // One estimate a run (each variant's, once a history), for the time left after each run.
  std::vector<double> estimatedRuns;
  for (double e : estimated) estimatedRuns.insert(estimatedRuns.end(), study.histories(), e);
  double measuredSoFar = 0;
  study.run([&](std::size_t i, std::size_t n, const VariantResult& r) {
    if (!r.failure.empty()) {
      std::fprintf(stderr, "[%zu/%zu] %s: failed: %s\n", i + 1, n, r.variant.label().c_str(),
                   r.failure.c_str());
      // The variant's runs have no times to compare (its later histories are not run).
      const auto histories = static_cast<std::size_t>(study.histories());
      const std::size_t first = i / histories * histories;
      for (std::size_t k = first; k < first + histories && k < estimatedRuns.size(); ++k) {
        estimatedRuns[k] = 0;
      }
      return;
    }
    measuredSoFar += r.wall_s;
    std::string metrics;
    for (std::size_t k = 0; k < r.metrics.size(); ++k) {
      metrics += " " + study.metricNames()[k] + " " + fmt(r.metrics[k], 4);
    }
    std::string fewer;
    if (r.fewerThreadsShare > 0) {
      fewer = ", " + fmt(100 * r.fewerThreadsShare, 2) +
              " % of the steps on fewer threads (other processes busy)";
    }
    std::fprintf(
        stderr, "[%zu/%zu] %s%s: %zu particles, %zu bonds, %ld steps, %s (estimated %s%s);%s\n",
        i + 1, n, r.variant.label().c_str(),
        study.histories() > 1 ? (" history " + std::to_string(i % study.histories())).c_str() : "",
        r.particles, r.bonds, r.steps, formatDuration(r.wall_s).c_str(),
        formatDuration(estimated[i / static_cast<std::size_t>(study.histories())]).c_str(),
        fewer.c_str(), metrics.c_str());
    if (i + 1 < n) {
      std::fprintf(stderr,
                   "  about %s left (the remaining runs' estimates scaled as the runs so "
                   "far came out against theirs)\n",
                   formatDuration(remainingStudyTime(estimatedRuns, i + 1, measuredSoFar)).c_str());
    }
  });
  const fs::path csv = fs::path(args.out) / "study.csv";
  study.writeCsv(csv.string());
  std::fprintf(stderr, "wrote %s\n", csv.string().c_str());
  if (study.histories() > 1) {
    const fs::path histories = fs::path(args.out) / "histories.csv";
    study.writeHistoriesCsv(histories.string());
    std::fprintf(stderr, "wrote %s\n", histories.string().c_str());
  }
  std::fprintf(stderr, "reference: %s\n", study.referenceDescription().c_str());
  for (const VariantResult& r : study.results()) {
    if (!r.failure.empty()) continue;
    std::fprintf(stderr, "  %-24s wall %8.2f s  error %.3g%s%s\n", r.variant.label().c_str(),
                 r.wall_s, r.error, r.pareto ? "  pareto" : "", r.reference ? "  reference" : "");
    if (study.histories() < 2) continue;
    // Each metric: the ensemble mean, one history's spread, the error of the mean against the
    // reference's with its standard error, and the histories a 2 % verdict would need.
    for (std::size_t k = 0; k < r.metrics.size(); ++k) {
      const double spread = r.spreads[k] / std::max(std::abs(r.metrics[k]), 1e-300);
      std::fprintf(stderr,
                   "      %-12s mean %10.4g  sd of one history %5.1f %%  error %6.2f %% +- %.2f "
                   "%%  histories for +-2 %%: %ld\n",
                   study.metricNames()[k].c_str(), r.metrics[k], 100 * spread, 100 * r.errors[k],
                   100 * r.errorSes[k], historiesToResolve(r.spreads[k], r.metrics[k], 0.02));
    }
  }
  OffscreenContext context(1200, 800);
  savePng(drawChart(speedAccuracyChart(study), context),
          fs::path(args.out) / "speed_vs_accuracy.png");
  std::vector<Image> tiles;
  for (std::size_t k = 0; k < study.metricNames().size(); ++k) {
    tiles.push_back(drawChart(metricByVariantChart(study, k), context));
  }
  savePng(composeMontage(tiles, 2), fs::path(args.out) / "metrics_by_variant.png");
  return 0;
}

// ---------------------------------------------------------------- stability

struct StabilityArgs {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out = "stability";
  std::string part;  // empty: all
  std::string dxList;
  std::string factors = "0.5,0.75,0.9,1,1.1,1.25,1.5,1.75,2";
  long steps = 1000;
  std::string rates;
  std::string detections = "continuous,end_of_step";
  double revolutions = 0.25;
  std::string horizons = "1.5,2,2.5,3,4";
  std::string camera;
  int tileWidth = 640, tileHeight = 480;
};

void stabilityDt(const StabilityArgs& a, OffscreenContext& context) {
  const Scene base = loadScene(a.scene, a.overrides);
  const std::vector<double> dxs = a.dxList.empty()
                                      ? std::vector<double>{base.ice.dx, 0.8 * base.ice.dx}
                                      : parseNumbers("--dx", a.dxList);
  const std::vector<double> factors = parseNumbers("--factors", a.factors);
  std::ofstream csv = openCsvFile((fs::path(a.out) / "stability_dt.csv").string());
  csv << "dx_m,particles,dt_factor,dt_s,bound_s,steps_planned,steps_run,blew_up,reason,"
         "energy_growth,max_speed_mps,speed_bound_mps,wall_s\n";
  ChartSpec chart;
  chart.title = "Time-step stability: " + base.name + " (" + std::to_string(a.steps) + " steps)";
  chart.xLabel = "dt / Silling-Askari bound";
  chart.yLabel = "max energy / energy scale (log)";
  chart.logY = true;
  ChartSeries blowUps;
  blowUps.name = "blow-up (energy, NaN or speed)";
  blowUps.color = {213, 0, 0};
  blowUps.marker = 1;  // cross
  blowUps.markerSize = 18;
  blowUps.lineWidth = 3;
  double ymax = 10;
  for (std::size_t d = 0; d < dxs.size(); ++d) {
    std::vector<std::string> overrides = a.overrides;
    overrides.push_back("ice.dx=" + fmt(dxs[d], 9));
    const auto model = buildModel(loadScene(a.scene, overrides));
    ChartSeries s;
    s.name = "dx = " + fmt(dxs[d] * 1e3) + " mm (" + std::to_string(model->particleCount()) +
             " particles)";
    s.style = ChartSeries::Style::LinePoints;
    s.color = chartColor(d);
    s.marker = 4;
    for (double f : factors) {
      const DtPoint p = runDtPoint(*model, f, a.steps);
      std::fprintf(stderr,
                   "dt: dx %.4g m, %.2fx bound (%.3g s): %s after %ld steps, E/E_s %.3g, "
                   "v_max %.3g m/s (%.2f s)\n",
                   p.dx_m, f, p.dt_s, p.blewUp ? ("blow-up: " + p.reason).c_str() : "stable",
                   p.stepsRun, p.energyGrowth, p.maxSpeed_mps, p.wall_s);
      csv << p.dx_m << "," << p.particles << "," << p.factor << "," << p.dt_s << "," << p.bound_s
          << "," << p.stepsPlanned << "," << p.stepsRun << "," << (p.blewUp ? 1 : 0) << ","
          << p.reason << "," << p.energyGrowth << "," << p.maxSpeed_mps << "," << p.speedBound_mps
          << "," << p.wall_s << "\n";
      const double y = std::max(p.energyGrowth, 1e-3);
      s.x.push_back(f);
      s.y.push_back(y);
      ymax = std::max(ymax, y);
      if (p.blewUp) {
        blowUps.x.push_back(f);
        blowUps.y.push_back(y);
      }
    }
    chart.series.push_back(s);
  }
  chart.series.push_back(blowUps);
  ChartSeries boundLine;
  boundLine.name = "Silling-Askari bound (1.0x)";
  boundLine.style = ChartSeries::Style::Line;
  boundLine.color = {0, 0, 0};
  boundLine.dashed = true;
  boundLine.x = {1.0, 1.0};
  boundLine.y = {1e-3, ymax * 10};
  chart.series.push_back(boundLine);
  ChartSeries limit;
  limit.name = "blow-up threshold (10x)";
  limit.style = ChartSeries::Style::Line;
  limit.color = {150, 150, 150};
  limit.dashed = true;
  limit.x = {factors.front() - 0.1, factors.back() + 0.1};
  limit.y = {10, 10};
  chart.series.push_back(limit);
  chart.xRange = std::array<double, 2>{factors.front() - 0.1, factors.back() + 0.1};
  double ymin = 10;
  for (const ChartSeries& s : chart.series) {
    for (double y : s.y) ymin = std::min(ymin, y);
  }
  chart.yRange = std::array<double, 2>{ymin * 0.3, ymax * 10};
  chart.notes = {
      "each run starts with a seeded random velocity of 1e-3 of the fastest prescribed "
      "speed on every free particle",
      "energy scale = max(E(0), M_ice v_c^2 / 2); blow-up: energy > 10x scale, NaN, "
      "or a particle faster than 10 v_c + c_p s00"};
  savePng(drawChart(chart, context), fs::path(a.out) / "stability_dt.png");
}

void stabilityContact(const StabilityArgs& a, OffscreenContext& context) {
  const Scene base = loadScene(a.scene, a.overrides);
  if (base.bodies.empty()) throw InputError(a.scene, "the contact study needs a body (body.0)");
  const double rate0 = base.bodies[0].rotationRate != 0 ? base.bodies[0].rotationRate : 1.0;
  const std::vector<double> rates =
      a.rates.empty() ? std::vector<double>{rate0, 4 * rate0, 16 * rate0, 64 * rate0}
                      : parseNumbers("--rates", a.rates);
  const std::vector<std::string> detections = splitFields(a.detections, ',');
  std::ofstream csv = openCsvFile((fs::path(a.out) / "stability_contact.csv").string());
  csv << "detection,rotation_rate_rps,tip_speed_mps,dt_s,tip_travel_per_step_m,dx_m,steps,"
         "inside_at_end,inside_particle_steps,passed_through,contact_events,wall_s\n";
  ChartSpec chart;
  chart.title = "Contact detection: " + base.name + " (" + fmt(a.revolutions) + " rev per run)";
  chart.xLabel = "blade-tip speed [m/s] (log)";
  chart.yLabel = "particle steps through or inside the body (log; 0 not drawn)";
  chart.logX = chart.logY = true;
  std::vector<std::string> notes;
  for (std::size_t k = 0; k < detections.size(); ++k) {
    ChartSeries s;
    s.name = detections[k] + " detection";
    s.style = ChartSeries::Style::LinePoints;
    s.color = chartColor(k);
    s.marker = k == 0 ? 4 : 2;
    s.markerSize = 12;
    for (double rate : rates) {
      std::vector<std::string> overrides = a.overrides;
      overrides.push_back("body.0.rotation_rate=" + fmt(rate, 9));
      overrides.push_back("body.0.contact=\"" + detections[k] + "\"");
      const ContactPoint c = runContactPoint(loadScene(a.scene, overrides), a.revolutions);
      std::fprintf(stderr,
                   "contact: %s, %.4g rev/s (tip %.3g m/s, %.3g mm a step): %zu through, %zu "
                   "inside-steps, %zu inside at end, %zu events (%.1f s)\n",
                   c.detection.c_str(), rate, c.tipSpeed_mps, c.tipTravelPerStep_m * 1e3,
                   c.passedThrough, c.insideSteps, c.insideAtEnd, c.contactEvents, c.wall_s);
      csv << c.detection << "," << rate << "," << c.tipSpeed_mps << "," << c.dt_s << ","
          << c.tipTravelPerStep_m << "," << c.dx_m << "," << c.steps << "," << c.insideAtEnd << ","
          << c.insideSteps << "," << c.passedThrough << "," << c.contactEvents << "," << c.wall_s
          << "\n";
      s.x.push_back(c.tipSpeed_mps);
      s.y.push_back(static_cast<double>(c.passedThrough + c.insideSteps));
      if (k == 0)
        notes.push_back("tip " + fmt(c.tipSpeed_mps) +
                        " m/s: " + fmt(c.tipTravelPerStep_m / c.dx_m) + " dx per step");
    }
    chart.series.push_back(s);
  }
  // Fixed ranges: vtkChartXY's automatic range on log axes can leave a lone series undrawn.
  double ymax = 1, xmin = 1e300, xmax = 0;
  for (const ChartSeries& s : chart.series) {
    for (double y : s.y) ymax = std::max(ymax, y);
    for (double x : s.x) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
    }
  }
  chart.xRange = std::array<double, 2>{xmin * 0.7, xmax * 1.4};
  chart.yRange = std::array<double, 2>{0.5, ymax * 3};
  std::string line;
  for (const std::string& n : notes) line += (line.empty() ? "" : ";  ") + n;
  chart.notes = {line,
                 "counted each step: particles whose path crossed into the body yet end outside "
                 "(tunnelled), plus particles left inside"};
  for (auto it = chart.series.rbegin(); it != chart.series.rend(); ++it) {
    const ChartSeries& s = *it;
    if (std::all_of(s.y.begin(), s.y.end(), [](double y) { return y == 0; })) {
      chart.notes.insert(chart.notes.begin(),
                         s.name + ": 0 at every speed (not drawn on the log axis)");
    } else if (std::any_of(s.y.begin(), s.y.end(), [](double y) { return y == 0; })) {
      std::string zeros;
      for (std::size_t i = 0; i < s.y.size(); ++i) {
        if (s.y[i] == 0) zeros += (zeros.empty() ? "" : ", ") + fmt(s.x[i]);
      }
      chart.notes.insert(chart.notes.begin(),
                         s.name + ": 0 at " + zeros + " m/s (not drawn; the line skips it)");
    }
  }
  savePng(drawChart(chart, context), fs::path(a.out) / "stability_contact.png");
}

void stabilityHorizon(const StabilityArgs& a, OffscreenContext& context) {
  const std::vector<double> ms = parseNumbers("--horizons", a.horizons);
  std::ofstream csv = openCsvFile((fs::path(a.out) / "stability_horizon.csv").string());
  csv << "horizon_factor,dx_m,particles,bonds,steps,dt_s,wall_s,broken_fraction,max_damage,"
         "detached_particles,tile\n";
  std::vector<Image> tiles;
  for (double m : ms) {
    std::vector<std::string> overrides = a.overrides;
    overrides.push_back("ice.horizon_factor=" + fmt(m, 9));
    const Scene scene = loadScene(a.scene, overrides);
    const FinishedRun run = runToEnd(scene);
    const Model& model = *run.model;
    Snapshot snap = makeSnapshot(model, run.state, {});
    // The overlay's rate line: the run's mean stepping rate (makeSnapshot has no clock).
    snap.stats.stepsPerSecond =
        run.wall_s > 0 ? static_cast<double>(run.state.step) / run.wall_s : 0;
    std::size_t detached = 0;
    for (auto d : snap.detached) detached += d;
    ViewOptions view;
    view.width = a.tileWidth;
    view.height = a.tileHeight;
    view.camera = a.camera.empty() ? scene.output.camera : a.camera;
    view.title = "m = " + fmt(m) + "  (" + std::to_string(model.bonds.size() / 1000) + "k bonds)";
    view.showChart = false;
    std::vector<PanelMesh> meshes;
    for (const RigidBody& b : model.bodies) meshes.push_back(b.mesh);
    SceneView sceneView(std::move(meshes), view);
    OverlayText overlay;
    if (!model.bodies.empty()) overlay.rotationRate_rps = model.bodies[0].spec.rotationRate;
    overlay.iceSpeed_mps = scene.boundary.feedVelocity.norm();
    context.resize(view.width, view.height);
    sceneView.update(snap, overlay);
    sceneView.render(context);
    FrameWriter writer;
    char name[64];
    std::snprintf(name, sizeof name, "horizon_m%.2f.png", m);
    const fs::path tilePath = fs::path(a.out) / name;
    tiles.push_back(writer.write(sceneView.renderWindow(), tilePath.string()));
    std::fprintf(stderr,
                 "horizon: m = %.3g: %zu bonds, %ld steps, %s, broken %.2f %%, %zu detached\n", m,
                 model.bonds.size(), static_cast<long>(run.state.step),
                 formatDuration(run.wall_s).c_str(), 100 * snap.stats.brokenBondFraction, detached);
    csv << m << "," << model.material.dx << "," << model.particleCount() << ","
        << model.bonds.size() << "," << run.state.step << "," << model.time.dt << "," << run.wall_s
        << "," << snap.stats.brokenBondFraction << "," << snap.stats.maxDamage << "," << detached
        << "," << name << "\n";
  }
  const int columns = tiles.size() <= 4 ? static_cast<int>(tiles.size()) : 3;
  savePng(composeMontage(tiles, columns, 6, {40, 40, 40}),
          fs::path(a.out) / "stability_horizon.png");
}

int runStability(const StabilityArgs& a) {
  fs::create_directories(a.out);
  OffscreenContext context(1200, 800);
  const bool all = a.part.empty();
  if (all || a.part == "dt") stabilityDt(a, context);
  if (all || a.part == "contact") stabilityContact(a, context);
  if (all || a.part == "horizon") stabilityHorizon(a, context);
  return 0;
}

}  // namespace

void addStudyCommands(CLI::App& cli, CommandRegistry& registry) {
  CLI::App* study = cli.add_subcommand("study", "sweeps of runs: convergence and stability");
  study->require_subcommand(1);

  auto conv = std::make_shared<ConvergenceArgs>();
  CLI::App* c = study->add_subcommand(
      "convergence", "run a sweep of variants; writes study.csv and speed_vs_accuracy.png");
  c->add_option("scene", conv->scene, "scene file (TOML)")->required();
  c->add_option("--vary", conv->vary,
                "KEY=V1,V2,... (repeatable; dx, m, precision, dt, rate or any scene key; "
                "KEY+KEY=V+V,... sets the keys together)");
  c->add_option("--precision", conv->precision, "precisions to compare, e.g. float,double");
  c->add_option("--set", conv->overrides, "override a scene key in every variant (repeatable)");
  c->add_option("--histories", conv->histories,
                "runs per variant, each with Young's modulus 1e-6 x h higher: another fracture "
                "history; reports ensemble means, spreads and standard errors")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  c->add_option(
      "--from", conv->from_s,
      "milling load metrics over t >= SECONDS only, e.g. 0.0667: the second of the "
      "milling scenes' two revolutions, where the cut is steady (default: the whole run)");
  c->add_flag("--keep-loads", conv->keepLoads,
              "write every run's load history to OUT/loads/v<variant>_h<history>.csv");
  c->add_option("--out", conv->out, "output directory")->capture_default_str();
  registry.add(c, [conv] { return runConvergence(*conv); });

  auto stab = std::make_shared<StabilityArgs>();
  CLI::App* s = study->add_subcommand(
      "stability", "time-step, contact-detection and horizon-factor studies (CSV + PNG each)");
  s->add_option("scene", stab->scene, "scene file (TOML)")->required();
  s->add_option("--out", stab->out, "output directory")->capture_default_str();
  s->add_option("--part", stab->part, "one part only: dt, contact or horizon")
      ->check(CLI::IsMember({"dt", "contact", "horizon"}));
  s->add_option("--set", stab->overrides, "override a scene key in every run (repeatable)");
  s->add_option("--dx", stab->dxList, "dt part: lattice spacings [m] (default: dx, 0.8 dx)");
  s->add_option("--factors", stab->factors, "dt part: dt / bound values")->capture_default_str();
  s->add_option("--steps", stab->steps, "dt part: steps per run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  s->add_option("--rates", stab->rates,
                "contact part: body.0 rotation rates [rev/s] (default: 1, 4, 16, 64x the scene's)");
  s->add_option("--detections", stab->detections, "contact part: detection modes")
      ->capture_default_str();
  s->add_option("--revolutions", stab->revolutions, "contact part: turns per run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  s->add_option("--horizons", stab->horizons, "horizon part: horizon factors m")
      ->capture_default_str();
  s->add_option("--camera", stab->camera, "horizon part: camera preset (default: the scene's)")
      ->check(CLI::IsMember({"iso", "side", "shaft", "cut"}));
  registry.add(s, [stab] { return runStability(*stab); });
}

}  // namespace propice::app
