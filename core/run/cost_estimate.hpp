// The one estimate of what a run will cost in wall time, from the machine probe's figures
// (core/run/machine_probe.hpp): `propice inspect`, the estimate line of `propice run`, the
// GUI's cost panel and `propice study` all show this one.
#pragma once
#include <cstddef>
#include <utility>
#include <vector>

#include "core/model/model.hpp"
#include "core/run/machine_probe.hpp"

namespace propice {

// What the cost grows with.
struct RunSize {
  double particles = 0;
  double bonds = 0;  // stored bonds (each pair once)
  double steps = 0;
  double dt = 0;  // [s], shown beside the steps
  // Particles inside a body's bounding sphere, each a contact candidate, per step (the mean
  // of the run's start, middle and end, the ice carried by its feed).
  double contactCandidates = 0;
  bool stencilPossible = false;  // the bonds can be walked as a lattice stencil
  // A step of the model itself, timed (timeModelSteps, core/run/machine_probe.hpp): pairs of
  // threads and seconds, in the layout `timedStencil` says. Where a thread count has one, it
  // is the estimate's step in that layout; elsewhere the probe's figures compose it.
  std::vector<std::pair<int, double>> timedStep_s;
  bool timedStencil = false;
  // The cores other processes kept busy while the step was timed (< 0: not known); above
  // kBusyProbeCores the timed step is not used (estimateCost).
  double timedOtherBusyCores = -1;
};
RunSize runSizeOf(const Model& model);
// Whether `size` has a timed step that other processes' load makes unusable (more than
// kBusyProbeCores busy beside the timing): estimateCost leaves it out, the plan says so.
bool timedStepTakenUnderLoad(const RunSize& size);

// Work a front end does beside the stepping, such as rendering frames: how many outputs and
// the wall time of one, measured by the front end (core/ has no renderer).
struct OutputLoad {
  double outputs = 0;
  double perOutput_s = 0;
  // Cores a front end keeps busy the whole run, whatever the steps (the GUI's live view: its
  // renderer and UI). A team that needs those cores too waits at every barrier for the thread
  // whose core it shares, which then runs at 1 - frontEndCores of its speed.
  double frontEndCores = 0;
};

struct CostEstimate {
  double particles = 0;
  double bonds = 0;
  double steps = 0;
  double dt = 0;
  double bondUpdates = 0;  // bonds * steps
  bool stencil = false;    // the bonds walked as a lattice stencil, else the partner-list rows
  int threads = 1;
  double step_s = 0;              // one step
  bool stepTimedOnModel = false;  // step_s is a step of the model itself, timed
  double stepping_s = 0;          // every step
  double output_s = 0;            // the outputs alone
  double expectedWallTime = 0;    // [s] stepping and outputs together
  double assumedRate = 0;         // bond updates per second of the stepping, for display
};

// The wall time of a run of `size` walked as `stencil` says on `threads` stepping threads,
// with `outputs` made by one more thread, on a machine of `cores` free cores (0: the cores
// OpenMP sees; a run passes idleCores()). A step costs the timed step of the model where
// `size` has one for this layout and thread count, else perStep + particles perParticle +
// bonds perBond + candidates perContactCandidate at that thread count. The outputs overlap the
// stepping when a core is left for them (wall = the longer of the two); otherwise the renderer
// takes its time from a stepping thread that the others then wait for at the next barrier, and the
// two add up. A front end's cores (OutputLoad::frontEndCores) slow every step of a team that
// needs them.
CostEstimate estimateCost(const ProbeFigures& figures, const RunSize& size, bool stencil,
                          int threads, const OutputLoad& outputs = {}, int cores = 0);

}  // namespace propice
