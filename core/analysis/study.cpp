// Study: variant expansion, in-process runs with their metrics, errors, Pareto front, CSV.
#include "core/analysis/study.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/base/csv_text.hpp"
#include "core/base/errors.hpp"
#include "core/base/sample_stats.hpp"
#include "core/physics/integrator.hpp"
#include "core/run/load_csv.hpp"
#include "core/run/run_summary.hpp"
#include "core/run/team_fit.hpp"

namespace propice {

namespace {

const std::map<std::string, std::string>& shortKeys() {
  static const std::map<std::string, std::string> keys = {
      {"dx", "ice.dx"},  {"m", "ice.horizon_factor"},      {"precision", "precision"},
      {"dt", "time.dt"}, {"rate", "body.0.rotation_rate"},
  };
  return keys;
}

std::string shortName(const std::string& key) {
  for (const auto& [name, full] : shortKeys()) {
    if (full == key) return name;
  }
  return key;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Peak of the right-going velocity pulse on the bar's innermost lattice line(s), refined by
// a parabola through the largest bin and its neighbours [m].
double pulsePeakX(const Model& model, const State& state, double fromX) {
  const Vec3 centre = model.scene.ice.center;
  const double dx = model.material.dx;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vec3& r : model.reference) {
    nearest = std::min(nearest, std::abs(r.y() - centre.y()) + std::abs(r.z() - centre.z()));
  }
  std::map<long, std::pair<double, int>> bins;  // x index -> (sum v_x, count)
  for (std::size_t i = 0; i < model.particleCount(); ++i) {
    const Vec3& r = model.reference[i];
    if (std::abs(r.y() - centre.y()) + std::abs(r.z() - centre.z()) > nearest + 1e-3 * dx) {
      continue;
    }
    if (r.x() <= fromX) continue;
    auto& bin = bins[std::lround(r.x() / dx)];
    bin.first += state.velocity[i].x();
    bin.second += 1;
  }
  std::vector<std::pair<double, double>> line;
  for (const auto& [k, b] : bins) line.push_back({k * dx, b.first / b.second});
  if (line.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  std::size_t k = 1;
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    if (line[i].second > line[k].second) k = i;
  }
  const double a = line[k - 1].second, b = line[k].second, c = line[k + 1].second;
  const double denom = a - 2 * b + c;
  if (denom == 0) return line[k].first;
  return line[k].first + 0.5 * dx * (a - c) / denom;
}

// Bar speed of the continuum, sqrt(E / rho) [m/s].
double barSpeed(const Scene& scene) {
  return std::sqrt(scene.ice.youngsModulus / scene.ice.density);
}

// The standard error of variant r's ensemble mean of metric k (0 with one history).
double meanStandardError(const VariantResult& r, std::size_t k) {
  const std::size_t n = r.historyMetrics.size();
  return n > 1 && k < r.spreads.size() ? r.spreads[k] / std::sqrt(static_cast<double>(n)) : 0.0;
}

}  // namespace

std::string expandStudyKey(const std::string& name) {
  const auto it = shortKeys().find(name);
  return it == shortKeys().end() ? name : it->second;
}

StudyAxis parseStudyAxis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size()) {
    throw InputError("--vary " + text, "expected KEY=V1,V2,..., e.g. dx=4e-3,3e-3 or m=2,3,4");
  }
  StudyAxis axis;
  for (const std::string& k : splitFields(text.substr(0, eq), '+')) {
    if (k.empty()) throw InputError("--vary " + text, "empty key in a tied axis (KEY+KEY=V+V,...)");
    axis.keys.push_back(expandStudyKey(k));
    axis.key += (axis.key.empty() ? "" : "+") + axis.keys.back();
  }
  // Values may be TOML arrays: "ice.center=[0,0,0.16],[0,0,0.15]" varies a vector key.
  for (const std::string& v : splitFieldsOutsideBrackets(text.substr(eq + 1), ',')) {
    if (v.empty()) throw InputError("--vary " + text, "empty value in the list");
    if (axis.keys.size() > 1 && splitFieldsOutsideBrackets(v, '+').size() != axis.keys.size()) {
      throw InputError("--vary " + text, "value '" + v + "' needs " +
                                             std::to_string(axis.keys.size()) +
                                             " parts joined by '+', one per key");
    }
    axis.values.push_back(v);
  }
  return axis;
}

std::vector<std::string> StudyVariant::overrides() const {
  std::vector<std::string> out;
  for (const auto& [key, value] : settings) out.push_back(key + "=" + value);
  return out;
}

std::string StudyVariant::label() const {
  std::string out;
  for (const auto& [key, value] : settings) {
    if (!out.empty()) out += " ";
    out += shortName(key) + "=" + value;
  }
  return out.empty() ? "base" : out;
}

std::optional<double> StudyVariant::number(const std::string& key) const {
  for (const auto& [k, v] : settings) {
    if (k != key) continue;
    try {
      std::size_t used = 0;
      const double d = std::stod(v, &used);
      if (used == v.size()) return d;
    } catch (const std::exception&) {
    }
  }
  return std::nullopt;
}

std::vector<StudyVariant> expandVariants(const std::vector<StudyAxis>& axes) {
  std::vector<StudyVariant> out(1);
  for (const StudyAxis& axis : axes) {
    std::vector<StudyVariant> next;
    for (const StudyVariant& v : out) {
      for (const std::string& value : axis.values) {
        StudyVariant w = v;
        if (axis.keys.size() > 1) {
          const std::vector<std::string> parts = splitFieldsOutsideBrackets(value, '+');
          for (std::size_t k = 0; k < axis.keys.size(); ++k) {
            w.settings.push_back({axis.keys[k], parts[k]});
          }
        } else {
          w.settings.push_back({axis.keys.empty() ? axis.key : axis.keys[0], value});
        }
        w.axisValues.push_back(value);
        next.push_back(std::move(w));
      }
    }
    out = std::move(next);
  }
  return out;
}

StudyKind studyKindOf(const Scene& scene) {
  if (!scene.bodies.empty() && scene.bodies[0].shape == BodyShape::Propeller) {
    return StudyKind::Milling;
  }
  if (scene.bodies.empty() && scene.pulse.enabled) return StudyKind::BarWave;
  return StudyKind::Generic;
}

std::vector<std::string> studyMetricNames(StudyKind kind) {
  switch (kind) {
    case StudyKind::Milling:
      return {"Mx_mean_Nm", "Mx_peak_Nm", "Fx_mean_N", "Fx_peak_N"};
    case StudyKind::BarWave:
      return {"pulse_speed_mps"};
    case StudyKind::Generic:
      break;
  }
  return {"energy_J", "broken_fraction"};
}

double remainingStudyTime(const std::vector<double>& estimated_s, std::size_t runsDone,
                          double measuredSoFar_s) {
  double before = 0, after = 0;
  for (std::size_t k = 0; k < estimated_s.size(); ++k) {
    (k < runsDone ? before : after) += estimated_s[k];
  }
  const double scale =
      runsDone > 0 && before > 0 && measuredSoFar_s > 0 ? measuredSoFar_s / before : 1;
  return after * scale;
}

FinishedRun runToEnd(const Scene& scene,
                     const std::function<bool(const Model&, const State&)>& observe,
                     bool fitTeamToFreeCores) {
  FinishedRun run;
  const auto setupStart = std::chrono::steady_clock::now();
  run.model = buildModel(scene);
  run.state = makeInitialState(*run.model);
  run.setup_s = seconds(setupStart);
  const auto start = std::chrono::steady_clock::now();
  const Model& model = *run.model;
  const int planned = omp_get_max_threads();
  SteppingTeam team(planned, fitTeamToFreeCores);
  while (static_cast<long>(run.state.step) < model.time.steps) {
    step(model, run.state);
    team.afterStep();
    if (observe && !observe(model, run.state)) break;
  }
  run.wall_s = seconds(start);
  omp_set_num_threads(planned);  // the next run starts from the plan again
  run.stepsByThreads = team.stepsBySize();
  return run;
}

VariantResult runStudyVariant(const Scene& scene, StudyKind kind, const std::string& loadsPath,
                              double metricsFrom_s, bool fitTeamToFreeCores) {
  VariantResult r;
  // Bar pulse: timed between a quarter of the window and its end, the window closing before
  // the pulse (two widths of it) reaches the bar's +x end.
  double t1 = 0, t2 = 0, x1 = 0, x2 = 0;
  bool have1 = false, have2 = false;
  if (kind == StudyKind::BarWave) {
    const double toEnd = scene.ice.center.x() + 0.5 * scene.ice.size.x() - scene.pulse.center -
                         2 * scene.pulse.width;
    t2 = 0.9 * toEnd / barSpeed(scene);
    if (scene.time.duration) t2 = std::min(t2, *scene.time.duration);
    t1 = 0.25 * t2;
  }
  const FinishedRun run = runToEnd(
      scene,
      [&](const Model& model, const State& state) {
        if (kind != StudyKind::BarWave) return true;
        const double from = scene.pulse.center + 0.5 * scene.pulse.width;
        if (!have1 && state.time >= t1) {
          t1 = state.time;
          x1 = pulsePeakX(model, state, from);
          have1 = true;
        }
        if (!have2 && state.time >= t2) {
          t2 = state.time;
          x2 = pulsePeakX(model, state, from);
          have2 = true;
        }
        return true;
      },
      fitTeamToFreeCores);
  const Model& model = *run.model;
  const State& state = run.state;
  if (!loadsPath.empty()) {
    LoadCsvWriter csv(loadsPath, model);
    for (const LoadSample& s : state.loads.history()) csv.write(s);
  }
  r.particles = model.particleCount();
  r.bonds = model.bonds.size();
  r.steps = static_cast<long>(state.step);
  r.dx_m = model.material.dx;
  r.horizonFactor = model.material.horizon / model.material.dx;
  r.dt_s = model.time.dt;
  r.setup_s = run.setup_s;
  r.wall_s = run.wall_s;
  r.bondUpdates = static_cast<double>(r.bonds) * static_cast<double>(r.steps);
  std::uint64_t fewer = 0, all = 0;
  for (std::size_t t = 1; t < run.stepsByThreads.size(); ++t) {
    all += run.stepsByThreads[t];
    if (t + 1 < run.stepsByThreads.size()) fewer += run.stepsByThreads[t];
  }
  r.fewerThreadsShare = all > 0 ? static_cast<double>(fewer) / static_cast<double>(all) : 0;
  switch (kind) {
    case StudyKind::Milling: {
      const nlohmann::json loads = loadStatistics(state, 0, metricsFrom_s);
      r.metrics = {loads["Mx_Nm"]["mean"].get<double>(), loads["Mx_Nm"]["peak"].get<double>(),
                   loads["Fx_N"]["mean"].get<double>(), loads["Fx_N"]["peak"].get<double>()};
      break;
    }
    case StudyKind::BarWave:
      if (!have1 || !have2)
        throw InputError(scene.sourcePath, "the run ended before the pulse was timed");
      r.metrics = {(x2 - x1) / (t2 - t1)};
      break;
    case StudyKind::Generic:
      r.metrics = {energy(model, state).total(),
                   r.bonds ? static_cast<double>(state.brokenBonds) / r.bonds : 0.0};
      break;
  }
  return r;
}

std::vector<bool> paretoFront(const std::vector<double>& cost, const std::vector<double>& error) {
  const std::size_t n = cost.size();
  std::vector<bool> front(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n && front[i]; ++j) {
      if (j == i) continue;
      const bool noWorse = cost[j] <= cost[i] && error[j] <= error[i];
      const bool better = cost[j] < cost[i] || error[j] < error[i];
      if (noWorse && better) front[i] = false;
    }
  }
  return front;
}

std::size_t finestVariant(const std::vector<VariantResult>& results) {
  std::size_t best = results.size();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const VariantResult& r = results[i];
    if (!r.failure.empty()) continue;
    if (best == results.size()) {
      best = i;
      continue;
    }
    const VariantResult& b = results[best];
    const auto key = [](const VariantResult& v) {
      return std::make_tuple(v.dx_m, -v.horizonFactor, -v.bondUpdates);
    };
    // dx compared with a relative tolerance: "2e-3" and 0.002 are the same lattice.
    if (std::abs(r.dx_m - b.dx_m) <= 1e-9 * b.dx_m) {
      if (std::make_tuple(-r.horizonFactor, -r.bondUpdates) <
          std::make_tuple(-b.horizonFactor, -b.bondUpdates)) {
        best = i;
      }
    } else if (key(r) < key(b)) {
      best = i;
    }
  }
  return best;
}

void poolHistories(VariantResult& r) {
  const std::size_t n = r.historyMetrics.size();
  if (n == 0) return;
  const std::size_t m = r.historyMetrics[0].size();
  r.metrics.assign(m, 0.0);
  r.spreads.assign(m, 0.0);
  std::vector<double> values(n);
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t h = 0; h < n; ++h) values[h] = r.historyMetrics[h][k];
    const SampleStats stats = sampleStats(values);
    r.metrics[k] = stats.mean;
    r.spreads[k] = stats.spread;
  }
}

long historiesToResolve(double spread, double mean, double tolerance) {
  if (spread == 0) return 1;
  if (mean == 0 || tolerance <= 0) return std::numeric_limits<long>::max();
  const double ratio = spread / (tolerance * std::abs(mean));
  return static_cast<long>(std::ceil(8 * ratio * ratio));
}

double relativeError(double value, double reference) {
  const double diff = std::abs(value - reference);
  return reference == 0 ? diff : diff / std::abs(reference);
}

std::string evaluateStudy(std::vector<VariantResult>& results,
                          const std::vector<std::string>& metricNames,
                          const std::vector<double>& analytical) {
  const std::size_t finest = finestVariant(results);
  bool usesFinest = analytical.empty();
  for (double a : analytical) usesFinest = usesFinest || std::isnan(a);
  std::vector<double> reference(metricNames.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> referenceSe(metricNames.size(), 0.0);  // standard error of its mean
  std::ostringstream description;
  for (std::size_t k = 0; k < metricNames.size(); ++k) {
    if (k < analytical.size() && !std::isnan(analytical[k])) {
      reference[k] = analytical[k];
      description << (k ? "; " : "") << metricNames[k] << " analytical " << analytical[k];
    } else if (finest < results.size()) {
      reference[k] = results[finest].metrics[k];
      referenceSe[k] = meanStandardError(results[finest], k);
      description << (k ? "; " : "") << metricNames[k] << " of the finest variant ("
                  << results[finest].variant.label() << ")";
    }
  }
  bool allFinest = finest < results.size() && metricNames.size() > 1;
  for (double a : analytical) allFinest = allFinest && std::isnan(a);
  if (allFinest) {  // one clause instead of one per metric
    description.str("");
    description << "all " << metricNames.size() << " metrics from the finest variant ("
                << results[finest].variant.label() << ")";
  }
  std::vector<double> cost, error;
  std::vector<std::size_t> ran;
  for (std::size_t i = 0; i < results.size(); ++i) {
    VariantResult& r = results[i];
    r.reference = usesFinest && i == finest;
    r.pareto = false;
    r.errors.clear();
    r.errorSes.clear();
    r.error = 0;
    if (!r.failure.empty()) continue;
    for (std::size_t k = 0; k < metricNames.size(); ++k) {
      r.errors.push_back(relativeError(r.metrics[k], reference[k]));
      r.error = std::max(r.error, r.errors.back());
      // The difference of two independent ensemble means; the reference against itself is 0.
      double se = 0;
      if (!r.reference) {
        se = std::hypot(meanStandardError(r, k), referenceSe[k]);
        if (reference[k] != 0) se /= std::abs(reference[k]);
      }
      r.errorSes.push_back(se);
    }
    cost.push_back(r.wall_s);
    error.push_back(r.error);
    ran.push_back(i);
  }
  const std::vector<bool> front = paretoFront(cost, error);
  for (std::size_t k = 0; k < ran.size(); ++k) results[ran[k]].pareto = front[k];
  return description.str();
}

Study::Study(std::string scenePath, std::vector<std::string> baseOverrides,
             std::vector<StudyAxis> axes, int histories)
    : scenePath_(std::move(scenePath)),
      baseOverrides_(std::move(baseOverrides)),
      axes_(std::move(axes)),
      variants_(expandVariants(axes_)),
      histories_(histories),
      base_(loadScene(scenePath_, baseOverrides_)),
      kind_(studyKindOf(base_)),
      metricNames_(studyMetricNames(kind_)) {}

std::vector<double> Study::analyticalReference() const {
  std::vector<double> out(metricNames_.size(), std::numeric_limits<double>::quiet_NaN());
  if (kind_ == StudyKind::BarWave) out[0] = barSpeed(base_);
  return out;
}

void Study::measureFrom(double from_s, const std::string& option) {
  if (from_s > 0 && !base_.time.duration) {
    throw InputError(option, "needs a scene with time.duration (this one counts time.steps)");
  }
  const double duration = base_.time.duration.value_or(0);
  if (!(from_s >= 0) || (from_s > 0 && !(from_s < duration))) {
    char allowed[160];
    std::snprintf(allowed, sizeof allowed,
                  "give a time from 0 to below the scene's time.duration (%.6g s); got %.6g",
                  duration, from_s);
    throw InputError(option, allowed);
  }
  metricsFrom_s_ = from_s;
}

void Study::run(const Progress& progress) {
  if (histories_ < 1) throw InputError("histories", "give at least 1");
  results_.clear();
  if (!loadsDir_.empty()) std::filesystem::create_directories(loadsDir_);
  const std::size_t runs = variants_.size() * static_cast<std::size_t>(histories_);
  for (std::size_t i = 0; i < variants_.size(); ++i) {
    std::vector<std::string> overrides = baseOverrides_;
    for (const std::string& o : variants_[i].overrides()) overrides.push_back(o);
    VariantResult pooled;
    double setup = 0, wall = 0, fewer = 0;
    for (int h = 0; h < histories_; ++h) {
      VariantResult r;
      try {
        Scene scene = loadScene(scenePath_, overrides);
        scene.ice.youngsModulus *= 1 + kHistoryPerturbation * h;
        std::string loads;
        if (!loadsDir_.empty()) {
          loads = (std::filesystem::path(loadsDir_) /
                   ("v" + std::to_string(i) + "_h" + std::to_string(h) + ".csv"))
                      .string();
        }
        r = runStudyVariant(scene, kind_, loads, metricsFrom_s_, fitTeam_);
      } catch (const InputError& e) {
        r.failure = e.what();
      }
      r.variant = variants_[i];
      if (progress) progress(i * histories_ + h, runs, r);
      if (!r.failure.empty()) {  // one failed history fails the variant
        pooled = std::move(r);
        pooled.historyMetrics.clear();
        break;
      }
      setup += r.setup_s / histories_;
      wall += r.wall_s / histories_;
      fewer += r.fewerThreadsShare / histories_;
      if (h == 0) {
        pooled = std::move(r);  // sizes, dx and dt are those of every history
        pooled.historyMetrics = {pooled.metrics};
      } else {
        pooled.historyMetrics.push_back(r.metrics);
      }
    }
    if (pooled.failure.empty()) {
      pooled.setup_s = setup;
      pooled.wall_s = wall;
      pooled.fewerThreadsShare = fewer;
      poolHistories(pooled);
    }
    results_.push_back(std::move(pooled));
  }
  referenceDescription_ = evaluateStudy(results_, metricNames_, analyticalReference());
}

void Study::writeCsv(const std::string& path) const {
  std::ofstream out = openCsvFile(path);
  out << "variant";
  for (const StudyAxis& a : axes_) out << "," << a.key;
  out << ",particles,bonds,steps,dx_m,horizon_factor,dt_s,setup_s,wall_s,bond_updates,"
         "fewer_threads_share";
  for (const std::string& m : metricNames_) out << "," << m;
  for (const std::string& m : metricNames_) out << ",err_" << m;
  out << ",histories";
  for (const std::string& m : metricNames_) out << ",sd_" << m;
  for (const std::string& m : metricNames_) out << ",err_se_" << m;
  out << ",error,reference,pareto,failure\n";
  for (const VariantResult& r : results_) {
    out << csvField(r.variant.label());
    for (const std::string& value : r.variant.axisValues) out << "," << csvField(value);
    out << "," << r.particles << "," << r.bonds << "," << r.steps << "," << r.dx_m << ","
        << r.horizonFactor << "," << r.dt_s << "," << r.setup_s << "," << r.wall_s << ","
        << r.bondUpdates << "," << r.fewerThreadsShare;
    for (std::size_t k = 0; k < metricNames_.size(); ++k) {
      out << ",";
      if (k < r.metrics.size()) out << r.metrics[k];
    }
    for (std::size_t k = 0; k < metricNames_.size(); ++k) {
      out << ",";
      if (k < r.errors.size()) out << r.errors[k];
    }
    out << "," << r.historyMetrics.size();
    for (const std::vector<double>* column : {&r.spreads, &r.errorSes}) {
      for (std::size_t k = 0; k < metricNames_.size(); ++k) {
        out << ",";
        if (k < column->size()) out << (*column)[k];
      }
    }
    out << ",";
    if (r.failure.empty()) out << r.error;
    out << "," << (r.reference ? 1 : 0) << "," << (r.pareto ? 1 : 0) << "," << csvField(r.failure)
        << "\n";
  }
  if (!out) throw InputError(path, "write failed (disk full?)");
}

void Study::writeHistoriesCsv(const std::string& path) const {
  std::ofstream out = openCsvFile(path);
  out << "variant,history,youngs_modulus_factor";
  for (const std::string& m : metricNames_) out << "," << m;
  out << "\n";
  for (const VariantResult& r : results_) {
    for (std::size_t h = 0; h < r.historyMetrics.size(); ++h) {
      out << csvField(r.variant.label()) << "," << h << ","
          << 1 + kHistoryPerturbation * static_cast<double>(h);
      for (double v : r.historyMetrics[h]) out << "," << v;
      out << "\n";
    }
  }
  if (!out) throw InputError(path, "write failed (disk full?)");
}

}  // namespace propice
