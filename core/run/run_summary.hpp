// summary.json: the scene as run, the model's size, the run's speed, and its results
// (peak/mean loads, damage, momentum balance), written at the end of a run or interrupt.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/model/model.hpp"
#include "core/model/state.hpp"

namespace propice {

struct RunTiming {
  double wall_s = 0;
  int threads = 1;
  bool complete = true;  // false when interrupted
  std::string note;      // why it is incomplete
  // The stepping plan and the probe's figures behind it (steppingJson,
  // core/run/stepping_plan.hpp), with its estimate; null when the run had none.
  nlohmann::json stepping;
};

// Statistics of one body's total load over the history from `from_s` on (all of it by
// default): mean and peak of each component, where peak is the value of largest magnitude
// (sign kept).
nlohmann::json loadStatistics(const State& state, std::size_t body, double from_s = 0);

// `stepping`: steppingJson of the run's plan (its layout, threads, estimate and the probe's
// figures), or null.
nlohmann::json modelFigures(const Model& model, int threads,
                            const nlohmann::json& stepping = nlohmann::json());
nlohmann::json runSummary(const Model& model, const State& state, const RunTiming& timing);

// Momentum balance: |P(t) - P(0) - J_contact - J_support| / (|J_contact| + |J_support|).
double momentumResidual(const Model& model, const State& state);

// Energy balance: what the bodies and supports put in against what the ice gained (kinetic,
// elastic, short-range) and what fracture, contact, the absorbing layers and the crushed ice
// dissipated. `relativeResidual` = |input - gained - dissipated| / input (0 without input).
struct EnergyBalance {
  double input = 0;
  double gained = 0;
  double dissipated = 0;
  double relativeResidual = 0;
};
EnergyBalance energyBalance(const State& state, const EnergyTerms& now);
nlohmann::json energyBalanceJson(const Model& model, const State& state);

// The work the bodies' loads did on the ice, from the load history: the sum over samples of
// -(M . omega + F . v) times the sample's interval [J]. The check of ledger.bodyWork that a
// user can redo from loads.csv.
double bodyWorkFromLoads(const Model& model, const State& state);

// Damage away from the cut: of the bonds whose two particles lie beyond what the bodies swept
// through the ice by `time` plus `horizons` horizons (reference positions), how many are
// broken. A milling run should break bonds at the cut and leave the block behind it whole.
struct DamageBeyondCut {
  std::size_t bonds = 0;
  std::size_t broken = 0;
  double fraction() const { return bonds ? double(broken) / double(bonds) : 0.0; }
};
DamageBeyondCut damageBeyondCut(const Model& model, const State& state, double horizons = 2);

// Writes JSON to `path` through a temporary file and a rename, so a reader never sees a
// half-written file.
void writeJsonFile(const std::string& path, const nlohmann::json& j);

}  // namespace propice
