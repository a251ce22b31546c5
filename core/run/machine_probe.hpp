// The machine probe: how fast this machine and this build step a small lattice block, timed in
// a fraction of a second. The cost estimate (core/run/cost_estimate.hpp) and the choice of bond
// layout and thread count (core/run/stepping_plan.hpp) are made from its figures instead of a
// constant measured once on another machine: on a 2-core AVX2 machine that constant was off
// by 5-14x, and there the partner-list rows beat the stencil that was always chosen.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/base/simd_target.hpp"
#include "core/scene/scene.hpp"

namespace propice {

struct Model;
struct State;

// What the per-bond cost depends on besides the machine: the bonds per particle (horizon
// factor m), whether bonds yield in compression (only the rows have the yield, and it costs
// about 2x per bond) and the precision (a float lane group holds twice the bonds).
struct ProbeKey {
  double horizonFactor = 3;
  bool crushes = false;
  Precision precision = Precision::Double;
  SimdTarget simd = SimdTarget::Scalar;  // the instruction set of the bond passes
  bool operator==(const ProbeKey&) const = default;
};
ProbeKey probeKeyOf(const Scene& scene);

// Costs at one OpenMP thread count, in seconds of wall time. A step of a model costs
// perStep + particles * perParticle + bonds * (the layout's perBond at that many bonds)
//   + contact candidates * perContactCandidate.
// The cost of a bond grows with the model until its working set has left the caches: 1.5x
// from 176 k to 1.6 M bonds, then flat to 6.7 M (lattice stencil, 2 threads, 2026-12-17), so
// the bonds are timed in two blocks and perBondAt interpolates between them.
struct ThreadCosts {
  int threads = 1;
  // In the block of ProbeFigures::bonds bonds; 0: not measured (bonds that are no lattice
  // stencil).
  double stencilPerBond_s = 0;
  double rowsPerBond_s = 0;
  // In the block of ProbeFigures::largeBonds bonds; 0: not measured (the smaller's hold).
  double largeStencilPerBond_s = 0;
  double largeRowsPerBond_s = 0;
  // The rest of a step, per particle: the half kicks and drift, the kernel's packing and
  // write-back, the supports and the contact's distance test.
  double perParticle_s = 0;
  // Per step whatever the size: the fork, join and barriers of the step's parallel regions.
  double perStep_s = 0;
  // A particle inside a body's bounding sphere: frame transform, group culling, panel grid.
  double perContactCandidate_s = 0;
};

struct ProbeFigures {
  ProbeKey key;
  std::string cpu;    // cpuModelName()
  std::string build;  // buildId()
  // One entry a thread count probed: 1 and the threads OpenMP sees (one entry if that is 1).
  std::vector<ThreadCosts> byThreads;
  double bonds = 0;        // bonds of the block the per-bond costs were timed in
  double largeBonds = 0;   // and of the larger block
  double probe_s = 0;      // wall time the probe took
  bool fromCache = false;  // read back from the cache, not measured in this process
  // The cores other processes kept busy, on average, while the probe ran (steal time of a
  // virtual machine included); < 0: not known (no /proc/stat). A probe that shared its cores
  // times the load as well as the machine: 2 threads then look no faster than 1.
  double otherBusyCores = -1;
};

// Other processes' use of the cores above which a probe's figures describe the load of the
// moment rather than the machine: the plan's why says so, so that a user knows to re-probe.
constexpr double kBusyProbeCores = 0.25;
bool probeTakenUnderLoad(const ProbeFigures& figures);
// The cores other processes keep busy over the next `window_s` (this process idle meanwhile);
// < 0 where there is no /proc/stat.
double otherBusyCoresNow(double window_s = 0.1);

// The cost of one bond from one kernel call on a large and on a small block: their difference
// per bond, which takes the per-call overhead out. A difference under half the large block's
// call is another process's doing (it slowed the small block's batches; under load the
// difference came out negative and the bonds free, 1e13 updates/s): the large block's whole
// call per bond, its overhead included, stands for it then.
double perBondFromBlocks(double large_s, double small_s, double largeBonds, double smallBonds);

// The costs at `threads`: the probed entry with the most threads not above it (a count above
// the cores probed gains nothing more).
const ThreadCosts& costsAt(const ProbeFigures& figures, int threads);

// The cost of one bond of a model of `bonds` bonds walked as `stencil` says: the two blocks'
// figures interpolated in log(bonds), the nearer one's outside them.
double perBondAt(const ProbeFigures& figures, const ThreadCosts& costs, bool stencil, double bonds);

// Times the block of `key` on this machine at 1 thread and at the threads OpenMP sees. Leaves
// the calling thread's OpenMP thread count as it found it.
ProbeFigures probeMachine(const ProbeKey& key);

// The initial state of `model` with the ice carried rigidly by its feed to time `t` and the
// clock at `t`: the bodies where they are then, the ice as if nothing had cut it.
State stateCarriedTo(const Model& model, double t);

// The wall time of one step of `model` itself, on scratch copies, at each of `threadCounts`
// (pairs of threads and seconds): the mean of a step from its initial state and of one from
// the state carried to the middle of the run (stateCarriedTo), where the bodies are in the
// ice. The probe's blocks have no bodies, supports or layers: on the default milling scene
// its figures made a step 0.22 ms where the run took 0.32, and a step of the scene's own
// initial state 0.30 (2026-12-18, docs/performance.md). The initial state has the bodies
// clear of the ice, so its step has none of the contact the run pays for once they cut
// (about a tenth of the default scene's step). The run's mean step still lies above both:
// the ice the cut breaks costs more than intact ice (docs/performance.md, "The step timed in
// the cut as well").
// Empty for a model above kTimedStepMaxBonds bonds, where the bond pass is nearly all of a
// step and the probe's rates stand for it, and the scratch states would double the run's
// memory.
// `otherBusyCores`, when given, receives the cores other processes kept busy meanwhile (< 0:
// not known or not timed): a step timed on shared cores is not the machine's (a 2-thread step
// of 40 ms against 3.6 ms alone, the full block at dx 2.1 mm beside another 2-thread run,
// 2026-12-24), and the estimate leaves it out (estimateCost).
std::vector<std::pair<int, double>> timeModelSteps(const Model& model,
                                                   const std::vector<int>& threadCounts,
                                                   double* otherBusyCores = nullptr);
constexpr double kTimedStepMaxBonds = 2e7;

// The cores not busy with other processes now: the cores OpenMP sees less the 1-minute load
// average (rounded down), at least 1. A renderer beside the stepping overlaps it only on a
// core that is free; on a shared machine the "second core" may be someone else's.
int idleCores();

// "AMD EPYC 9R45 ..." from /proc/cpuinfo ("unknown CPU" where there is none).
std::string cpuModelName();
// The propice version, compiler and instruction set of the bond passes: a cached probe of
// another build is not this build's speed.
std::string buildId();

}  // namespace propice
