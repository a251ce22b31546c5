// The plan: every candidate layout and thread count through the one cost estimate.
#include "core/run/stepping_plan.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/base/errors.hpp"

namespace propice {

namespace {

std::string rate(double perBond_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", perBond_s > 0 ? 1 / perBond_s : 0.0);
  return buf;
}

std::string ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g ms", 1e3 * s);
  return buf;
}

std::string threadsText(int n) {
  return std::to_string(n) + (n == 1 ? " thread" : " threads");
}

}  // namespace

int requestedThreads(int requested) {
  if (requested > 0) return requested;
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (env && *env) return omp_get_max_threads();
  return 0;
}

std::optional<BondLayout> requestedBondLayout() {
  const char* env = std::getenv(kLayoutEnvironmentVariable);
  const std::string name = env ? env : "";
  if (name.empty() || name == "best") return std::nullopt;
  if (name == "stencil") return BondLayout::Best;
  if (name == "rows") return BondLayout::Rows;
  throw InputError(std::string(kLayoutEnvironmentVariable) + " (or --layout)",
                   "\"" + name + "\" is not a bond layout; allowed: best, stencil, rows");
}

std::vector<int> candidateThreadCounts(const ProbeFigures& figures, int fixedThreads,
                                       const OutputLoad& outputs, int cores) {
  std::vector<int> counts;
  if (fixedThreads > 0) {
    counts.push_back(fixedThreads);
    return counts;
  }
  for (const ThreadCosts& c : figures.byThreads) counts.push_back(c.threads);
  if (outputs.frontEndCores > 0) {
    const int available = cores > 0 ? cores : std::max(1, omp_get_num_procs());
    const int left = available - static_cast<int>(std::ceil(outputs.frontEndCores));
    if (left > 1 && std::find(counts.begin(), counts.end(), left) == counts.end()) {
      counts.push_back(left);
    }
  }
  return counts;
}

RunSize timedRunSizeOf(const Model& model, const ProbeFigures& figures, int fixedThreads,
                       const OutputLoad& outputs, int cores) {
  RunSize size = runSizeOf(model);
  size.timedStencil = size.stencilPossible && model.bondLayout == BondLayout::Best;
  size.timedStep_s =
      timeModelSteps(model, candidateThreadCounts(figures, fixedThreads, outputs, cores),
                     &size.timedOtherBusyCores);
  return size;
}

SteppingPlan planStepping(const ProbeFigures& figures, const RunSize& size, int fixedThreads,
                          const OutputLoad& outputs, std::optional<BondLayout> fixedLayout,
                          int cores) {
  const std::vector<int> threadCounts =
      candidateThreadCounts(figures, fixedThreads, outputs, cores);
  std::vector<BondLayout> layouts;
  if (fixedLayout) {
    layouts.push_back(*fixedLayout);
  } else {
    layouts.push_back(BondLayout::Best);
    // Rows are a choice only where Best would walk the stencil; elsewhere Best is the rows.
    if (size.stencilPossible) layouts.push_back(BondLayout::Rows);
  }
  SteppingPlan best;
  bool first = true;
  for (BondLayout layout : layouts) {
    for (int t : threadCounts) {
      const bool stencil = layout == BondLayout::Best && size.stencilPossible;
      const CostEstimate c = estimateCost(figures, size, stencil, t, outputs, cores);
      if (first || c.expectedWallTime < best.cost.expectedWallTime) {
        best.layout = layout;
        best.stencil = stencil;
        best.threads = t;
        best.cost = c;
        first = false;
      }
    }
  }

  // Why: the two layouts' measured rates at the chosen thread count, and the two thread
  // counts' steps for the chosen layout.
  const ThreadCosts& k = costsAt(figures, best.threads);
  std::string why;
  if (!size.stencilPossible) {
    why = "partner-list rows, the only layout of these bonds";
  } else {
    const double chosen = perBondAt(figures, k, best.stencil, size.bonds);
    const double other = perBondAt(figures, k, !best.stencil, size.bonds);
    why = std::string(layoutName(best.stencil)) + ": " + rate(chosen) + " bond updates/s against " +
          rate(other) + " for the " + layoutName(!best.stencil);
  }
  why += " on " + threadsText(best.threads);
  if (fixedThreads > 0) {
    why += " (as asked)";
    if (best.cost.stepTimedOnModel) why += "; a step " + ms(best.cost.step_s);
  } else if (figures.byThreads.size() > 1) {
    why += "; a step " + ms(best.cost.step_s);
    for (const ThreadCosts& c : figures.byThreads) {
      if (c.threads == best.threads) continue;
      const CostEstimate o = estimateCost(figures, size, best.stencil, c.threads, outputs, cores);
      why += ", against " + ms(o.step_s) + " on " + threadsText(c.threads);
      if (outputs.outputs > 0)
        why += " (with the frames: " + ms(o.expectedWallTime / size.steps) + ")";
    }
  }
  if (best.cost.stepTimedOnModel) {
    why += ", timed on this scene at its start and in the middle of its run";
  } else if (timedStepTakenUnderLoad(size)) {
    char busy[200];
    std::snprintf(busy, sizeof busy,
                  "; the step timed on this scene is not used: other processes "
                  "kept %.1f cores busy meanwhile",
                  size.timedOtherBusyCores);
    why += busy;
  }
  if (probeTakenUnderLoad(figures)) {
    char busy[200];
    std::snprintf(busy, sizeof busy,
                  " (machine probe%s, taken while other processes kept %.1f cores busy; probed "
                  "again when the machine is quiet, or now with --no-probe-cache)",
                  figures.fromCache ? ", cached" : "", figures.otherBusyCores);
    why += busy;
  } else if (figures.fromCache) {
    why += " (machine probe, cached)";
  } else {
    why += " (machine probe)";
  }
  best.why = why;
  return best;
}

const char* layoutName(bool stencil) {
  return stencil ? "lattice stencil" : "partner-list rows";
}

nlohmann::json steppingJson(const SteppingPlan& plan, const ProbeFigures& figures) {
  nlohmann::json probe;
  probe["cpu"] = figures.cpu;
  probe["build"] = figures.build;
  probe["from_cache"] = figures.fromCache;
  probe["probe_s"] = figures.probe_s;
  probe["other_busy_cores"] =
      figures.otherBusyCores >= 0 ? nlohmann::json(figures.otherBusyCores) : nlohmann::json();
  probe["horizon_factor"] = figures.key.horizonFactor;
  probe["crushes"] = figures.key.crushes;
  probe["precision"] = figures.key.precision == Precision::Float ? "float" : "double";
  nlohmann::json byThreads = nlohmann::json::array();
  for (const ThreadCosts& c : figures.byThreads) {
    byThreads.push_back(
        {{"threads", c.threads},
         {"stencil_bond_updates_per_s",
          c.stencilPerBond_s > 0 ? nlohmann::json(1 / c.stencilPerBond_s) : nlohmann::json()},
         {"rows_bond_updates_per_s", 1 / c.rowsPerBond_s},
         {"large_stencil_bond_updates_per_s", c.largeStencilPerBond_s > 0
                                                  ? nlohmann::json(1 / c.largeStencilPerBond_s)
                                                  : nlohmann::json()},
         {"large_rows_bond_updates_per_s",
          c.largeRowsPerBond_s > 0 ? nlohmann::json(1 / c.largeRowsPerBond_s) : nlohmann::json()},
         {"per_particle_s", c.perParticle_s},
         {"per_step_s", c.perStep_s},
         {"per_contact_candidate_s", c.perContactCandidate_s}});
  }
  probe["by_threads"] = byThreads;
  probe["bonds"] = figures.bonds;
  probe["large_bonds"] = figures.largeBonds;
  nlohmann::json j;
  j["layout"] = layoutName(plan.stencil);
  j["threads"] = plan.threads;
  j["why"] = plan.why;
  j["estimated_step_s"] = plan.cost.step_s;
  j["estimated_stepping_s"] = plan.cost.stepping_s;
  j["estimated_output_s"] = plan.cost.output_s;
  j["estimated_wall_time_s"] = plan.cost.expectedWallTime;
  j["probe"] = probe;
  return j;
}

}  // namespace propice
