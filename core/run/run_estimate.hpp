// What a run will need before anything is allocated: particles, bonds, memory, steps and wall
// time, from the scene alone (the block size, dx and horizon factor; no lattice is built), so
// that a scene too large for the machine is refused in a moment instead of ending in the OOM
// killer.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "core/run/cost_estimate.hpp"
#include "core/run/machine_probe.hpp"
#include "core/scene/scene.hpp"

namespace propice {

struct RunEstimate {
  // Lattice sites of the whole block; with ice.extent = "auto" the model keeps fewer, but it
  // builds the whole block's lattice first, so the figures are an upper bound there.
  double particles = 0;
  double bonds = 0;             // stored bonds (each pair once)
  double bondsPerParticle = 0;  // stored bonds of an interior particle (half its family)
  double bytesPerParticle = 0;  // Model, State and the fast kernel's scratch
  double bytesPerBond = 0;
  // The rigid bodies: their panels and the bytes of their meshes and contact grids
  // (core/bodies/body_footprint.hpp); `largestBodyPanels` is the body with the most, `body`
  // its index.
  double bodyPanels = 0;
  double bodyBytes = 0;
  double largestBodyPanels = 0;
  std::size_t largestBody = 0;
  double memoryBytes = 0;  // peak resident memory the run is expected to need
  double dt_s = 0;         // the step the model will use (from an interior particle's bound)
  double steps = 0;
  bool stencilPossible = false;   // the stencil can walk the bonds (a lattice block)
  double expectedWallTime_s = 0;  // estimateCost's, at the plan's choice; 0 without figures
  int threads = 1;
  BondLayout layout = BondLayout::Best;  // the plan's layout for this size (with figures)
};

// The process before its model: code, the libraries (VTK is large), OpenMP's pools [bytes];
// measured as the peak resident set of `propice run` on a scene of a few particles. Part of
// every memoryBytes.
constexpr double kProcessBaseBytes = 80e6;

// `threads`: the stepping threads asked for (0: the plan's choice, core/run/stepping_plan.hpp,
// or without `figures` steppingThreads' rule on the estimated bonds). Without the probe's
// `figures` the wall time is not estimated (memory alone).
RunEstimate estimateRun(const Scene& scene, int threads = 0, const ProbeFigures* figures = nullptr);
// The estimate's counts as the cost estimate takes them (no contact candidates: no bodies
// are built yet).
RunSize runSizeOf(const RunEstimate& estimate);

// Memory the process may still take: MemAvailable (/proc/meminfo; elsewhere the free pages
// sysconf reports), lowered to the address-space limit (ulimit -v) when one is set [bytes].
double availableMemoryBytes();

// More panels than one body's mesh may have: its vertex indices are int, and long before that
// the mesh is the size of a large model. Refused even with --force, as kMaxParticles is.
constexpr double kMaxBodyPanels = 1e8;

// The longest run started without --force: an estimate beyond it is almost surely a typo.
constexpr double kLongestRunWithoutForce_s = 30.0 * 24 * 3600;

// Throws InputError naming the key to change when the run needs more memory than
// `availableBytes` or longer than kLongestRunWithoutForce_s, unless `force`; and always when
// it has more particles than the model can index or a body more than kMaxBodyPanels panels.
void refuseUnfitRun(const Scene& scene, const RunEstimate& estimate, double availableBytes,
                    bool force);
// The memory half of that alone, for the GUI, whose runs go on past their end.
void refuseWhatCannotFit(const Scene& scene, const RunEstimate& estimate, double availableBytes,
                         bool force);

// The estimate as `propice inspect` shows it: memory_estimate_bytes, memory_available_bytes,
// the counts and bytes behind them, steps and expected wall time.
nlohmann::json runEstimateJson(const RunEstimate& estimate, double availableBytes);

// "4.3 GB", "880 MB": bytes for messages.
std::string formatBytes(double bytes);

}  // namespace propice
