// How a run steps, chosen from the machine probe: the bond layout (lattice stencil or
// partner-list rows, where the stencil is possible) and the OpenMP thread count, whichever
// the cost estimate finds fastest on this machine. Which one wins depends on the machine: on
// an AVX-512 core the stencil's contiguous lane groups win, on an AVX2 one the rows did
// (56.6 against 72.1 ms a kernel call), and a small model can step faster on one thread than
// on two. The choice is fixed for the run and kept in its checkpoint (core/run/checkpoint.hpp):
// a resumed run sums its forces in the same order.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/model/bond_layout.hpp"
#include "core/run/cost_estimate.hpp"
#include "core/run/machine_probe.hpp"

namespace propice {

struct SteppingPlan {
  BondLayout layout = BondLayout::Best;
  bool stencil = false;  // what `layout` walks for this size: the lattice stencil, else rows
  int threads = 1;
  CostEstimate cost;  // of the run at this choice
  std::string why;    // the measured rates behind it
};

// The thread count a user fixed: `requested` when > 0, else OMP_NUM_THREADS's count when
// that is set (`propice --threads N` sets it), else 0: the plan's to choose.
int requestedThreads(int requested);

// The bond layout a user fixed through PROPICE_LAYOUT (`propice --layout` sets it): "stencil"
// (the lattice stencil wherever the bonds are one, BondLayout::Best) or "rows"; unset, empty or
// "best": std::nullopt, the plan's to choose by the machine probe's rates. The two layouts sum
// a particle's bonds in different orders, so a user who wants the same bits run after run
// fixes it with the threads: a probe taken under load is replaced by the first run that finds
// the machine quiet, and its rates may choose the other layout. Throws InputError naming
// PROPICE_LAYOUT for any other value.
std::optional<BondLayout> requestedBondLayout();
inline constexpr const char* kLayoutEnvironmentVariable = "PROPICE_LAYOUT";

// The fastest choice for `size` by estimateCost, among the layouts (both where the stencil
// is possible; `fixedLayout` when given, as a resumed run's) and the thread counts probed
// (`fixedThreads` when > 0). Ties go to the stencil and to fewer threads.
SteppingPlan planStepping(const ProbeFigures& figures, const RunSize& size, int fixedThreads,
                          const OutputLoad& outputs = {},
                          std::optional<BondLayout> fixedLayout = std::nullopt, int cores = 0);

// The thread counts planStepping chooses among: `fixedThreads` when > 0, else those probed,
// and the cores a front end leaves (OutputLoad::frontEndCores) where that is another count.
std::vector<int> candidateThreadCounts(const ProbeFigures& figures, int fixedThreads,
                                       const OutputLoad& outputs = {}, int cores = 0);

// runSizeOf(model) with a step of the model itself timed at each candidate thread count, in
// its own layout: the estimate of a built model (`propice run`, `inspect`, the GUI).
RunSize timedRunSizeOf(const Model& model, const ProbeFigures& figures, int fixedThreads,
                       const OutputLoad& outputs = {}, int cores = 0);

// "lattice stencil" or "partner-list rows".
const char* layoutName(bool stencil);

// The plan and the probe's figures, for `propice inspect` and summary.json.
nlohmann::json steppingJson(const SteppingPlan& plan, const ProbeFigures& figures);

}  // namespace propice
