// Study: a sweep of runs over scene settings, as a first-class object (after Peridynamics.jl's
// study.jl). Variants are the cartesian product of value lists; each runs in-process; the study
// keeps cost (wall time, bond updates), metrics, errors against a reference and the
// speed-vs-accuracy Pareto front. No VTK: charts are drawn by render/charts.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/state.hpp"

namespace propice {

// One swept scene key and its values as typed by the user ("4e-3" stays "4e-3").
// One axis of a sweep. A tied axis sets several keys together: "extent+active_region=
// block+false,auto+true" gives two variants, each setting both keys (values joined by '+').
struct StudyAxis {
  std::string key;                // full scene key, e.g. "ice.dx"; tied keys joined by '+'
  std::vector<std::string> keys;  // the full keys it sets (one unless tied)
  std::vector<std::string> values;
};

// Short names for the common axes: dx -> ice.dx, m -> ice.horizon_factor,
// precision -> precision, dt -> time.dt, rate -> body.0.rotation_rate. Other keys pass through.
std::string expandStudyKey(const std::string& name);
// "dx=4e-3,3e-3,2e-3" -> {ice.dx, {4e-3, 3e-3, 2e-3}}. Throws InputError naming the option
// (also when a tied axis's value has another number of parts than it has keys).
StudyAxis parseStudyAxis(const std::string& text);

struct StudyVariant {
  std::vector<std::pair<std::string, std::string>> settings;  // (full key, value), axis order
  std::vector<std::string> axisValues;                        // the value of each axis
  std::vector<std::string> overrides() const;                 // "key=value" for loadScene
  std::string label() const;                                  // "dx=4e-3 m=3" (short names)
  // The numeric value of `key` in this variant, if the variant sets it.
  std::optional<double> number(const std::string& key) const;
};

// Cartesian product, the last axis varying fastest. No axes: one variant with no settings.
std::vector<StudyVariant> expandVariants(const std::vector<StudyAxis>& axes);

// What a study measures depends on the scene: milling (a propeller as body 0), the elastic
// bar pulse (no bodies, an initial pulse), or anything else.
enum class StudyKind { Milling, BarWave, Generic };
StudyKind studyKindOf(const Scene& scene);
// Metric names per kind, in CSV column order.
std::vector<std::string> studyMetricNames(StudyKind kind);

struct VariantResult {
  StudyVariant variant;
  std::size_t particles = 0;
  std::size_t bonds = 0;
  long steps = 0;
  double dx_m = 0;
  double horizonFactor = 0;
  double dt_s = 0;
  double setup_s = 0;  // lattice, bonds and bodies [s]
  double wall_s = 0;   // stepping only [s]
  double bondUpdates = 0;
  // The share of the steps taken with fewer threads than planned, the team fitted to the
  // cores other processes left free (SteppingTeam, core/run/team_fit.hpp); 0 when not fitted.
  double fewerThreadsShare = 0;
  std::vector<double> metrics;  // studyMetricNames(kind) order; the mean over the histories
  std::vector<double> errors;   // relative error of each metric against the reference
  // Histories (Study's `histories` > 1): each history's metrics; `spreads` is the standard
  // deviation of one history's metric, `errorSes` the standard error of each relative error
  // (both 0 with one history). setup_s and wall_s are then the means over the histories.
  std::vector<std::vector<double>> historyMetrics;
  std::vector<double> spreads;
  std::vector<double> errorSes;
  double error = 0;        // the largest of `errors` (the chart's y)
  bool reference = false;  // the variant the errors are measured against
  bool pareto = false;     // non-dominated in (wall_s, error)
  std::string failure;     // non-empty: the variant could not run (message)
};

// Runs one scene to its end and measures the kind's metrics; with `loadsPath` it also writes
// the run's load history there (loads.csv format).
// Milling metrics are taken over t >= `metricsFrom_s` (e.g. the second revolution, where the
// cut is steady).
VariantResult runStudyVariant(const Scene& scene, StudyKind kind, const std::string& loadsPath = "",
                              double metricsFrom_s = 0, bool fitTeamToFreeCores = false);

// The stepping time left in a study: the estimates of the runs not yet made (`estimated_s`,
// one a run, in order; the first `runsDone` made), scaled by how the runs made so far compared
// with their estimates (measured over estimated, the sums). On a machine whose speed drifts,
// or a milling scene whose cut costs more a step than the initial state that was timed, the
// runs already made are the better measure of the rest. Without runs made (or estimates of
// them), the estimates as they are.
double remainingStudyTime(const std::vector<double>& estimated_s, std::size_t runsDone,
                          double measuredSoFar_s);

// Fracture is a threshold process: a change of round-off size (summation order, precision, a
// modulus 1e-6 higher) gives another, equally valid fracture history with other loads once
// bonds break. A variant is therefore judged on an ensemble: history h runs with Young's
// modulus (1 + kHistoryPerturbation h) times the variant's, which moves wave speeds by 5e-7
// and nothing a single run could resolve, but lets the histories diverge.
inline constexpr double kHistoryPerturbation = 1e-6;
// Sets r.metrics to the mean of r.historyMetrics and r.spreads to their standard deviation
// (n - 1 in the denominator; 0 for one history).
void poolHistories(VariantResult& r);
// Histories per variant for the difference of two ensemble means to resolve `tolerance`
// (relative) at two standard errors, given one history's spread: 8 (spread / (tol |mean|))^2.
long historiesToResolve(double spread, double mean, double tolerance);

// Indices i for which no j has cost_j <= cost_i and error_j <= error_i with one strictly less.
std::vector<bool> paretoFront(const std::vector<double>& cost, const std::vector<double>& error);
// The finest variant: smallest dx, then largest horizon factor, then most bond updates.
// Failed variants are never chosen. Returns results.size() when none ran.
std::size_t finestVariant(const std::vector<VariantResult>& results);
// Relative error |v - r| / |r| (|v - r| when r == 0).
double relativeError(double value, double reference);
// Fills errors, errorSes, error, reference and pareto. `analytical` holds one reference value
// per metric (NaN: take that metric from the finest variant); empty: every metric from the
// finest. Returns a one-line description of the reference.
std::string evaluateStudy(std::vector<VariantResult>& results,
                          const std::vector<std::string>& metricNames,
                          const std::vector<double>& analytical = {});

class Study {
 public:
  // Throws InputError when the base scene does not load. Each variant runs `histories` times
  // (kHistoryPerturbation above).
  Study(std::string scenePath, std::vector<std::string> baseOverrides, std::vector<StudyAxis> axes,
        int histories = 1);

  StudyKind kind() const { return kind_; }
  const std::vector<StudyAxis>& axes() const { return axes_; }
  const std::vector<StudyVariant>& variants() const { return variants_; }
  int histories() const { return histories_; }
  // Keep every run's load history as DIR/v<variant>_h<history>.csv (empty: keep none).
  void keepLoadsIn(std::string dir) { loadsDir_ = std::move(dir); }
  // Milling load metrics over t >= `from_s` only (0: the whole run). Throws InputError naming
  // `option` unless 0 <= from_s < the base scene's time.duration.
  void measureFrom(double from_s, const std::string& option = "--from");
  double metricsFrom() const { return metricsFrom_s_; }
  // Let each run's team follow the cores other processes leave free (for threads the user did
  // not ask for; VariantResult::fewerThreadsShare says how much it did).
  void fitTeamToFreeCores(bool on) { fitTeam_ = on; }
  const std::vector<std::string>& metricNames() const { return metricNames_; }
  // Reference values known in closed form (bar pulse: sqrt(E / rho)); NaN where none.
  std::vector<double> analyticalReference() const;

  // Runs every variant in order (one at a time; OpenMP inside each), then evaluates errors
  // and the Pareto front. `progress` is called after each variant.
  // With several histories it is called after each history, with that history's result.
  using Progress = std::function<void(std::size_t index, std::size_t count, const VariantResult&)>;
  void run(const Progress& progress = {});

  const std::vector<VariantResult>& results() const { return results_; }
  const std::string& referenceDescription() const { return referenceDescription_; }
  const Scene& baseScene() const { return base_; }

  // DIR/study.csv: one row per variant (varied keys, sizes, cost, metrics, errors, flags).
  void writeCsv(const std::string& path) const;
  // One row per history and variant: its modulus factor and metrics (to pool with others).
  void writeHistoriesCsv(const std::string& path) const;

 private:
  std::string scenePath_;
  std::vector<std::string> baseOverrides_;
  std::vector<StudyAxis> axes_;
  std::vector<StudyVariant> variants_;
  int histories_ = 1;
  std::string loadsDir_;
  double metricsFrom_s_ = 0;
  bool fitTeam_ = false;
  Scene base_;
  StudyKind kind_ = StudyKind::Generic;
  std::vector<std::string> metricNames_;
  std::vector<VariantResult> results_;
  std::string referenceDescription_;
};

// A finished in-process run: the model, its final state and the stepping wall time.
struct FinishedRun {
  std::shared_ptr<const Model> model;
  State state;
  double setup_s = 0;
  double wall_s = 0;
  std::vector<std::uint64_t> stepsByThreads;  // SteppingTeam::stepsBySize
};
// Builds the scene and steps it to model.time.steps on the calling thread's OpenMP threads,
// with `fitTeamToFreeCores` fewer while other processes keep cores busy (SteppingTeam).
// `observe` (optional) is called after every step and may end the run early by returning false.
FinishedRun runToEnd(const Scene& scene,
                     const std::function<bool(const Model&, const State&)>& observe = {},
                     bool fitTeamToFreeCores = false);

}  // namespace propice
