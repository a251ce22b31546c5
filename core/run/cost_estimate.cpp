// The cost estimate: the probe's per-item costs times the run's counts.
#include "core/run/cost_estimate.hpp"

#include <omp.h>

#include <algorithm>

#include "core/ice/boundary.hpp"
#include "core/physics/pmb_forces.hpp"

namespace propice {

namespace {

// Particles within a body's bounding sphere at time t, the free ice moved rigidly with its
// initial velocity: the contact candidates of a step at t, before the cut deforms the ice.
double candidatesAt(const Model& model, double t) {
  const Vec3 drift = rigidVelocity(model.scene) * t;
  double n = 0;
  for (const RigidBody& body : model.bodies) {
    if (body.spec.indenterStiffness) continue;
    const Vec3 centre = body.poseAt(t).translation;
    const double reach2 = body.boundingRadius * body.boundingRadius;
    for (std::size_t i = 0; i < model.particleCount(); ++i) {
      if (!model.held[i] && (model.reference[i] + drift - centre).squaredNorm() <= reach2) ++n;
    }
  }
  return n;
}

}  // namespace

RunSize runSizeOf(const Model& model) {
  RunSize s;
  s.particles = static_cast<double>(model.particleCount());
  s.bonds = static_cast<double>(model.bonds.size());
  s.steps = static_cast<double>(model.time.steps);
  s.dt = model.time.dt;
  const double end = model.time.dt * s.steps;
  s.contactCandidates =
      (candidatesAt(model, 0) + candidatesAt(model, 0.5 * end) + candidatesAt(model, end)) / 3;
  s.stencilPossible = usesLatticeStencil(model);
  return s;
}

bool timedStepTakenUnderLoad(const RunSize& size) {
  return !size.timedStep_s.empty() && size.timedOtherBusyCores > kBusyProbeCores;
}

CostEstimate estimateCost(const ProbeFigures& figures, const RunSize& size, bool stencil,
                          int threads, const OutputLoad& outputs, int cores) {
  CostEstimate c;
  c.particles = size.particles;
  c.bonds = size.bonds;
  c.steps = size.steps;
  c.dt = size.dt;
  c.bondUpdates = size.bonds * size.steps;
  c.stencil = stencil && size.stencilPossible;
  c.threads = std::max(1, threads);
  const ThreadCosts& k = costsAt(figures, c.threads);
  const double perBond = perBondAt(figures, k, c.stencil, size.bonds);
  c.step_s = k.perStep_s + size.particles * k.perParticle_s + size.bonds * perBond +
             size.contactCandidates * k.perContactCandidate_s;
  // A step timed while other processes shared the cores is not the machine's: on 2 cores
  // beside another 2-thread run a team that waits at its barriers for a descheduled thread
  // loses a time slice at each, and its steps came out 11x the quiet machine's (40 ms against
  // 3.6, 2026-12-24), while runs made beside the same load took anything from the quiet time
  // to 70x it. Such a step says how the threads were scheduled in that tenth of a second; the
  // probe's figures (taken quiet, or named as not) stand instead.
  if (c.stencil == size.timedStencil && !timedStepTakenUnderLoad(size)) {
    for (const auto& [threadsTimed, step_s] : size.timedStep_s) {
      if (threadsTimed != c.threads || !(step_s > 0)) continue;
      c.step_s = step_s;
      c.stepTimedOnModel = true;
    }
  }
  const int available = cores > 0 ? cores : std::max(1, omp_get_num_procs());
  // Measured in the GUI on the default scene (2 cores, the view live, its renderer busy 0.6 of
  // a core): 2 threads stepped in 0.74 ms against 0.26 alone, 0.26 / (1 - 0.6) = 0.65.
  if (outputs.frontEndCores > 0 && c.threads + outputs.frontEndCores > available) {
    c.step_s /= std::max(0.1, 1 - std::min(1.0, outputs.frontEndCores));
  }
  c.stepping_s = size.steps * c.step_s;
  c.output_s = outputs.outputs * outputs.perOutput_s;
  c.expectedWallTime =
      c.threads < available ? std::max(c.stepping_s, c.output_s) : c.stepping_s + c.output_s;
  c.assumedRate = c.stepping_s > 0 ? c.bondUpdates / c.stepping_s : 0;
  return c;
}

}  // namespace propice
