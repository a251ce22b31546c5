// Velocity Verlet step with supports, contact and load sampling, and the initial state.
#include "core/physics/integrator.hpp"

#include <algorithm>

#include "core/base/thread_team.hpp"
#include "core/ice/boundary.hpp"
#include "core/physics/fragments.hpp"
#include "core/physics/pmb_forces.hpp"

namespace propice {

namespace {

// The step's per-particle loops (kick, drift, layers) cost a few ns a particle. With the
// stepping team the process's only one, its threads spin at the barriers
// (core/base/thread_team.hpp) and a fork and join costs about a microsecond: from a few
// thousand particles the loops run on the team (on the default scene's 5.8 k particles, 5 %
// of its wall time against running them on one thread; docs/performance.md).
constexpr std::size_t kParallelParticleLoopMin = 2048;

// What a pass over the particles does besides the half kick.
enum class Drift { No, Yes };

// One pass over the particles for the half kick, the absorbing layers and, at the start of a
// step, the drift: on small models each loop is a few microseconds, and a fork and join of
// the team and a sweep of the arrays apiece cost as much as the loop's work (the default
// scene's kick, layers, copy and drift were four passes a half step).
//
// Held particles move at the feed velocity whatever their bonds pull; what the bonds pull on
// them is the support's reaction, booked for the momentum balance.
//
// The absorbing layers (ice.auto_absorbing_horizons, boundary.absorbing_faces): each layer
// particle's velocity relative to the rigid motion decays by exp(-rate dt/2) per half step,
// unconditionally stable however large rate dt is. The momentum it takes is the far field's
// reaction, booked like the supports'. Pieces detached from the main block are left alone: the
// layer stands for the ice beyond its faces, which a broken-off piece is no longer attached to
// (damped toward the feed, a piece would be carried back into the blades; docs/model-no-more.md).
//
// The drift keeps x(t) for the panels' swept contact first; an indenter does not need it.
void halfKick(const Model& model, State& state, double halfDt, Drift drift) {
  const double inverseMass = 1.0 / model.particleMass;
  const double dt = model.time.dt;
  const Vec3 feed = model.scene.boundary.feedVelocity;
  const Vec3 rigid = rigidVelocity(model.scene);
  const bool layers = !model.absorbHalfStepDecay.empty();
  const bool drifts = drift == Drift::Yes;
  const bool keepsPrevious =
      drifts && std::any_of(model.bodies.begin(), model.bodies.end(),
                            [](const RigidBody& b) { return !b.spec.indenterStiffness; });
  const std::size_t n = model.particleCount();
  double px = 0, py = 0, pz = 0, kineticChange = 0;
#pragma omp parallel for schedule(static) reduction(+ : px, py, pz, kineticChange) \
    if (n >= kParallelParticleLoopMin)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 v =
        model.held[i] ? feed : Vec3(state.velocity[i] + (halfDt * inverseMass) * state.force[i]);
    if (layers) {
      const double decay = model.absorbHalfStepDecay[i];
      if (decay != 1 && !state.layerDetached[i]) {
        const Vec3 before = v;
        v = rigid + decay * (before - rigid);
        const Vec3 change = v - before;
        px += change.x();
        py += change.y();
        pz += change.z();
        kineticChange += v.squaredNorm() - before.squaredNorm();
      }
    }
    state.velocity[i] = v;
    if (drifts) {
      if (keepsPrevious) state.work.previousPosition[i] = state.position[i];
      state.position[i] += dt * v;
    }
  }
  if (layers) {
    state.supportImpulseOnIce += model.particleMass * Vec3(px, py, pz);
    state.ledger.layerLoss -= 0.5 * model.particleMass * kineticChange;
  }
  state.supportImpulseOnIce -= halfDt * state.heldForce;
  state.ledger.supportWork -= halfDt * state.heldForce.dot(feed);
  state.contactImpulseOnIce += halfDt * state.indenterForce.force;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) {
    if (!model.bodies[b].spec.indenterStiffness) continue;
    const Vec3 centre = model.bodies[b].poseAt(state.time).translation;
    state.loads.addImpulse(b, 0, -halfDt * state.indenterForce.force, centre, centre);
    state.ledger.bodyWork += halfDt * state.indenterForce.force.dot(model.bodies[b].spec.velocity);
  }
}

// A union-find over the bonds costs several force evaluations, so the layer's detached flags
// are refreshed every kLayerFragmentCheckSteps steps, and only when bonds have broken since: a
// piece that breaks off inside the layer is damped for at most that long (0.3 ms at dx = 5 mm).
void refreshLayerDetached(const Model& model, State& state) {
  if (state.layerDetached.empty() || state.step % kLayerFragmentCheckSteps != 0) return;
  if (state.brokenBonds == state.layerCheckedBrokenBonds) return;
  state.layerDetached = findFragments(model, state).detached;
  state.layerCheckedBrokenBonds = state.brokenBonds;
}

void evaluateForces(const Model& model, State& state) {
  state.heldForce = computeForces(model, state);
  state.indenterForce = applyIndenterForces(model, state, state.time);
}

}  // namespace

StepStats step(const Model& model, State& state) {
  StepStats stats;
  const double dt = model.time.dt;
  halfKick(model, state, 0.5 * dt, Drift::Yes);
  stats.contact = resolveContacts(model, state, state.time, dt);
  state.time += dt;
  ++state.step;
  evaluateForces(model, state);
  refreshLayerDetached(model, state);
  halfKick(model, state, 0.5 * dt, Drift::No);
  stats.sampled = state.loads.sampleIfDue(state.time, model.bodies);
  if (stats.sampled) state.activeHistory.emplace_back(state.time, state.activeFraction);
  return stats;
}

State makeInitialState(const Model& model) {
  State s;
  const std::size_t n = model.particleCount();
  s.position = model.reference;
  s.velocity = initialVelocities(model.scene, model.reference, model.held);
  s.force.assign(n, Vec3::Zero());
  s.broken.assign(model.bonds.size(), 0);
  s.brokenCount.assign(n, 0);
  s.stretchLimit.assign(n, model.material.criticalStretch);
  if (model.material.hasPlasticSets()) s.plasticSet.assign(model.bonds.size(), 0.0);
  if (!model.absorbHalfStepDecay.empty()) s.layerDetached.assign(n, 0);
  if (hasCrushingBody(model)) s.panelEntry.assign(n, PanelEntry{});
  s.work.previousPosition = s.position;
  s.loads.reset(model.bodies, model.scene.output.loadInterval);
  evaluateForces(model, s);
  s.initialMomentum = iceMomentum(model, s);
  s.initialStoredEnergy = energy(model, s).total();
  // The state is built where the model was, usually not on the thread that will step it.
  releaseThisThreadsTeam();
  return s;
}

EnergyTerms energy(const Model& model, const State& state) {
  EnergyTerms e;
  for (const Vec3& v : state.velocity) e.kinetic += 0.5 * model.particleMass * v.squaredNorm();
  e.elastic = state.elasticEnergy;
  e.shortRange = state.shortRangeEnergy;
  return e;
}

Vec3 iceMomentum(const Model& model, const State& state) {
  Vec3 p = Vec3::Zero();
  for (const Vec3& v : state.velocity) p += model.particleMass * v;
  return p;
}

}  // namespace propice
