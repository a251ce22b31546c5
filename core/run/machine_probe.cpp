// The probe's timings: a block of 40 x 12 x 8 sites (3840 particles, the run axis longer than
// a float lane group, as in the shipped scenes) and a block of 4 x 4 x 4 sites, whose
// difference separates the per-bond and per-particle costs from the per-step ones; the bond
// kernels again in a block of 80 x 24 x 12 sites (23 k particles, 1.2 M bonds at m = 3),
// whose working set no longer fits the caches; the first block once more with a plate above
// it for the contact's cost per candidate.
#include "core/run/machine_probe.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <thread>

#include "core/base/other_load.hpp"
#include "core/base/thread_team.hpp"
#include "core/ice/boundary.hpp"
#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/run/checkpoint.hpp"

namespace propice {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Lattice sites of the probe's blocks at dx = 5 mm (the default scene's spacing).
constexpr double kProbeDx = 0.005;
constexpr int kLargeSites[3] = {40, 12, 8};
constexpr int kSmallSites[3] = {4, 4, 4};
constexpr int kHugeSites[3] = {80, 24, 12};

std::string probeToml(const ProbeKey& key, const int sites[3], bool plate) {
  char text[1536];
  std::snprintf(text, sizeof text,
                "name = \"machine probe\"\n"
                "precision = \"%s\"\n"
                "simd = \"%s\"\n"
                "[ice]\n"
                "size = [%.6g, %.6g, %.6g]\n"
                "dx = %.6g\n"
                "horizon_factor = %.17g\n"
                "density = 900\n"
                "youngs_modulus = 5e9\n"
                "fracture_energy = 2.0\n"
                "%s"
                "[time]\n"
                "safety_factor = 0.8\n"
                "steps = 1000\n",
                key.precision == Precision::Float ? "float" : "double", simdTargetName(key.simd),
                sites[0] * kProbeDx, sites[1] * kProbeDx, sites[2] * kProbeDx, kProbeDx,
                key.horizonFactor, key.crushes ? "compressive_strength = 5e6\n" : "");
  std::string toml = text;
  if (plate) {
    // Clear of the ice at t = 0, but its bounding sphere holds every particle: each one is a
    // contact candidate every step.
    const double top = 0.5 * sites[2] * kProbeDx;
    char body[512];
    std::snprintf(body, sizeof body,
                  "[[body]]\nname = \"plate\"\nshape = \"box\"\nsize = [0.3, 0.3, 0.01]\n"
                  "center = [0, 0, %.6g]\n",
                  top + 0.01);
    toml += body;
  }
  return toml;
}

// Displacements of 1e-6 dx: every bond stretched a little (none at exactly zero, which the
// kernel treats as rest), none near breaking or yielding.
void perturb(const Model& model, State& state) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1e-6 * model.material.dx);
  for (Vec3& p : state.position) p += Vec3(g(rng), g(rng), g(rng));
}

// The median wall time of one call of `f`: calls batched so that a batch lasts ~1.5 ms (a
// timer tick is far below it), 5 batches after one warm-up call; the median, since another
// process taking the core for a moment slows one batch, not the figure.
double medianCall_s(const std::function<void()>& f) {
  const auto first = Clock::now();
  f();
  const double once = std::max(secondsSince(first), 1e-7);
  const int calls = std::clamp(static_cast<int>(1.5e-3 / once), 1, 200);
  std::vector<double> batches;
  for (int b = 0; b < 5; ++b) {
    const auto start = Clock::now();
    for (int k = 0; k < calls; ++k) f();
    batches.push_back(secondsSince(start) / calls);
  }
  std::nth_element(batches.begin(), batches.begin() + 2, batches.end());
  return batches[2];
}

struct Timed {
  double particles = 0, bonds = 0;
  double stencil_s = 0, rows_s = 0;  // one kernel call
  double step_s = 0;                 // one whole step, the model's own layout
  double kernelOfStep_s = 0;         // the kernel call of that layout
};

// The kernel of each layout; the whole step too when `steps`.
Timed timeBlock(const Model& model, bool steps = true) {
  Timed t;
  t.particles = static_cast<double>(model.particleCount());
  t.bonds = static_cast<double>(model.bonds.size());
  const Precision precision = model.scene.precision;
  const bool stencil = usesLatticeStencil(model);
  State rows = makeInitialState(model);
  perturb(model, rows);
  t.rows_s = medianCall_s(
      [&] { computeForcesFast(model, rows, precision, model.simd, BondLayout::Rows); });
  t.kernelOfStep_s = t.rows_s;
  if (stencil) {
    State lattice = makeInitialState(model);
    perturb(model, lattice);
    t.stencil_s = medianCall_s(
        [&] { computeForcesFast(model, lattice, precision, model.simd, BondLayout::Best); });
    t.kernelOfStep_s = t.stencil_s;
  }
  if (!steps) return t;
  State stepping = makeInitialState(model);
  perturb(model, stepping);
  t.step_s = medianCall_s([&] { step(model, stepping); });
  return t;
}

ThreadCosts probeAt(int threads, const Model& large, const Model& small, const Model& huge,
                    const Model& plate) {
  omp_set_num_threads(threads);
  ThreadCosts c;
  c.threads = threads;
  const Timed l = timeBlock(large), s = timeBlock(small), h = timeBlock(huge, false);
  const double particles = std::max(1.0, l.particles - s.particles);
  c.rowsPerBond_s = perBondFromBlocks(l.rows_s, s.rows_s, l.bonds, s.bonds);
  if (l.stencil_s > 0)
    c.stencilPerBond_s = perBondFromBlocks(l.stencil_s, s.stencil_s, l.bonds, s.bonds);
  c.largeRowsPerBond_s = perBondFromBlocks(h.rows_s, s.rows_s, h.bonds, s.bonds);
  if (h.stencil_s > 0) {
    c.largeStencilPerBond_s = perBondFromBlocks(h.stencil_s, s.stencil_s, h.bonds, s.bonds);
  }
  c.perParticle_s =
      std::max(0.0, (l.step_s - l.kernelOfStep_s) - (s.step_s - s.kernelOfStep_s)) / particles;
  c.perStep_s = s.step_s;
  State withPlate = makeInitialState(plate);
  perturb(plate, withPlate);
  std::size_t candidates = 0;
  const double plateStep_s =
      medianCall_s([&] { candidates = step(plate, withPlate).contact.candidates; });
  if (candidates > 0) {
    c.perContactCandidate_s =
        std::max(0.0, plateStep_s - l.step_s) / static_cast<double>(candidates);
  }
  return c;
}

}  // namespace

double perBondFromBlocks(double large_s, double small_s, double largeBonds, double smallBonds) {
  const double bonds = std::max(1.0, largeBonds - smallBonds);
  const double difference = large_s - small_s;
  // A floor far below any machine's cost: timer noise must not make a layout free.
  constexpr double kFloor_s = 1e-13;
  if (difference >= 0.5 * large_s) return std::max(kFloor_s, difference / bonds);
  return std::max(kFloor_s, large_s / std::max(1.0, largeBonds));
}

ProbeKey probeKeyOf(const Scene& scene) {
  ProbeKey k;
  k.horizonFactor = scene.ice.horizonFactor;
  k.crushes = scene.ice.compressiveStrength.has_value();
  k.precision = scene.precision;
  k.simd = resolveSimdTarget(scene.simd, scene.sourcePath + ": simd");
  return k;
}

double perBondAt(const ProbeFigures& figures, const ThreadCosts& costs, bool stencil,
                 double bonds) {
  const double small =
      stencil && costs.stencilPerBond_s > 0 ? costs.stencilPerBond_s : costs.rowsPerBond_s;
  const double large = stencil && costs.stencilPerBond_s > 0 ? costs.largeStencilPerBond_s
                                                             : costs.largeRowsPerBond_s;
  if (large <= 0 || figures.largeBonds <= figures.bonds || figures.bonds <= 0) return small;
  if (bonds <= figures.bonds) return small;
  if (bonds >= figures.largeBonds) return large;
  const double w = std::log(bonds / figures.bonds) / std::log(figures.largeBonds / figures.bonds);
  return small + w * (large - small);
}

const ThreadCosts& costsAt(const ProbeFigures& figures, int threads) {
  const ThreadCosts* best = &figures.byThreads.front();
  for (const ThreadCosts& c : figures.byThreads) {
    if (c.threads <= threads && c.threads >= best->threads) best = &c;
  }
  return *best;
}

bool probeTakenUnderLoad(const ProbeFigures& figures) {
  return figures.otherBusyCores > kBusyProbeCores;
}

double otherBusyCoresNow(double window_s) {
  const OtherLoadMeter meter;
  std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
  return meter.otherBusyCores();
}

State stateCarriedTo(const Model& model, double t) {
  State s = makeInitialState(model);
  const Vec3 drift = rigidVelocity(model.scene) * t;
  for (Vec3& x : s.position) x += drift;
  s.time = t;
  s.step = static_cast<std::uint64_t>(std::llround(t / model.time.dt));
  return s;
}

std::vector<std::pair<int, double>> timeModelSteps(const Model& model,
                                                   const std::vector<int>& threadCounts,
                                                   double* otherBusyCores) {
  std::vector<std::pair<int, double>> times;
  if (otherBusyCores) *otherBusyCores = -1;
  if (static_cast<double>(model.bonds.size()) > kTimedStepMaxBonds) return times;
  const OtherLoadMeter load;
  const int before = omp_get_max_threads();
  // One scratch state at a time: the start at every thread count, then the middle.
  std::vector<double> start_s;
  {
    State atStart = makeInitialState(model);
    for (int threads : threadCounts) {
      omp_set_num_threads(std::max(1, threads));
      // The first call of each count also builds the kernel's buffers for it: medianCall_s
      // leaves its first call out.
      start_s.push_back(medianCall_s([&] { step(model, atStart); }));
    }
  }
  State inTheCut =
      stateCarriedTo(model, 0.5 * model.time.dt * static_cast<double>(model.time.steps));
  for (std::size_t k = 0; k < threadCounts.size(); ++k) {
    omp_set_num_threads(std::max(1, threadCounts[k]));
    const double middle_s = medianCall_s([&] { step(model, inTheCut); });
    times.emplace_back(threadCounts[k], 0.5 * (start_s[k] + middle_s));
  }
  omp_set_num_threads(before);
  releaseThisThreadsTeam();  // as the probe: the stepping thread's team comes later
  if (otherBusyCores) *otherBusyCores = load.otherBusyCores();
  return times;
}

ProbeFigures probeMachine(const ProbeKey& key) {
  const auto start = Clock::now();
  const OtherLoadMeter load;
  ProbeFigures f;
  f.key = key;
  f.cpu = cpuModelName();
  f.build = buildId();
  const auto large = buildModel(parseScene(probeToml(key, kLargeSites, false), "machine probe"));
  const auto small = buildModel(parseScene(probeToml(key, kSmallSites, false), "machine probe"));
  const auto plate = buildModel(parseScene(probeToml(key, kLargeSites, true), "machine probe"));
  const auto huge = buildModel(parseScene(probeToml(key, kHugeSites, false), "machine probe"));
  // The bonds the per-bond figures are counted over (the small block's taken off).
  f.bonds = static_cast<double>(large->bonds.size() - small->bonds.size());
  f.largeBonds = static_cast<double>(huge->bonds.size() - small->bonds.size());
  const int before = omp_get_max_threads();
  const int cores = std::max(1, omp_get_num_procs());
  f.byThreads.push_back(probeAt(1, *large, *small, *huge, *plate));
  if (cores > 1) f.byThreads.push_back(probeAt(cores, *large, *small, *huge, *plate));
  omp_set_num_threads(before);
  releaseThisThreadsTeam();  // the probe runs before the stepping thread starts
  f.probe_s = secondsSince(start);
  // Jiffies are 10 ms: over a probe of ~0.7 s the figure is good to a few hundredths.
  const double others = load.otherBusyCores();
  if (others >= 0) f.otherBusyCores = others;
  return f;
}

int idleCores() {
  const int cores = std::max(1, omp_get_num_procs());
  double load[1] = {0};
  if (getloadavg(load, 1) != 1) return cores;
  return std::clamp(cores - static_cast<int>(std::floor(load[0])), 1, cores);
}

std::string cpuModelName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) break;
    const auto first = line.find_first_not_of(" \t", colon + 1);
    return first == std::string::npos ? "unknown CPU" : line.substr(first);
  }
  return "unknown CPU";
}

std::string buildId() {
  // The instruction set is part of the probe's key (ProbeKey::simd), not of the build.
#if defined(__clang__)
  const std::string compiler = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler =
      "gcc " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__);
#else
  const std::string compiler = "unknown compiler";
#endif
  return "propice " + propiceVersion() + ", " + compiler;
}

}  // namespace propice
