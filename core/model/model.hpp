// Model: everything fixed once a scene is set up (lattice, bonds, material, bodies, time
// step). Built once, never changed by stepping; shared read-only by the worker and viewers.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/base/simd_target.hpp"
#include "core/bodies/rigid_body.hpp"
#include "core/ice/bonds.hpp"
#include "core/ice/material.hpp"
#include "core/model/bond_layout.hpp"
#include "core/scene/scene.hpp"

namespace propice {

struct TimeStepInfo {
  double stableBound = 0;  // Silling–Askari dt_crit [s]
  double dt = 0;           // the step used [s]
  long steps = 0;          // steps to run
};

struct Model {
  Scene scene;
  // The instruction set of the bond passes, resolved from scene.simd on this CPU.
  SimdTarget simd = SimdTarget::Scalar;
  PmbMaterial material;
  std::vector<Vec3> reference;     // particle reference positions [m]
  std::vector<std::uint8_t> held;  // 1: moves with the feed velocity (boundary condition)
  // The held particles' indices, ascending: the supports' reaction sums over them alone, in
  // the order a walk over `held` would (a sixth of the resolved scene is held).
  std::vector<std::uint32_t> heldIndex;
  // Per particle, the rate [1/s] at which the absorbing layers damp its velocity toward the
  // rigid motion (ice.auto_absorbing_horizons, boundary.absorbing_faces); empty: no layer.
  std::vector<float> absorbRate;
  // exp(-absorbRate dt / 2), the layer's velocity decay per half step at time.dt: computed
  // once, since most of an auto domain's particles lie in the layer and the step would
  // otherwise call exp for each of them twice a step.
  std::vector<double> absorbHalfStepDecay;
  BondList bonds;
  std::vector<RigidBody> bodies;
  TimeStepInfo time;
  double particleMass = 0;  // rho V [kg]
  // Particles the whole block would have; more than particleCount() with ice.extent = "auto".
  std::size_t fullBlockParticles = 0;
  // With ice.extent = "auto": the block's faces ("+y", ...) of which nothing is kept. Where
  // such a face would reflect waves in the full block (free, not boundary.absorbing_faces),
  // the auto domain lets them out at its cut faces instead: it then models a larger floe,
  // not this block (docs/model-no-more.md, "Comparing like with like").
  std::vector<std::string> removedFaces;
  // How the fast kernel walks the bonds (computeForces): fixed for the model's life, so that
  // every step and a resumed run sum the forces in the same order.
  BondLayout bondLayout = BondLayout::Best;

  std::size_t particleCount() const { return reference.size(); }
};

// Particle indices are 32-bit, with room for both ends of a pair: the most particles a model
// can hold.
constexpr std::size_t kMaxParticles = 0xffffffffu / 2;

// The removed faces that reflect in the full block: neither held nor absorbing.
std::vector<std::string> removedReflectingFaces(const Model& model);

// dt_crit = min_i sqrt(2 rho / sum_j V_j beta_ij c / |xi_ij|)  (Silling & Askari 2005, eq. 35).
double stableTimeStep(const PmbMaterial& material, const BondList& bonds, std::size_t particles);

// The bound were a particle's bonds all elastic and it also squeezed against all 18 lattice
// neighbours of its first two shells at once (bonded pairs' repulsion engages at 10 %
// compression): 1/dt^2 = 1/dt_crit^2 + 18 k / (2 m). The scene's dt is bounded by the bonds
// alone, so a dt above this one relies on such compaction being rare (docs/milling-physics.md,
// "The stable step with the medium").
double stableTimeStepWithRepulsion(const Model& model);

// Builds and validates the model; throws InputError naming the scene key at fault (dt above
// the bound, a body overlapping the ice at t = 0, ...). `layout`: how its bonds are walked
// (the run's choice, core/run/stepping_plan.hpp, or a checkpoint's).
std::shared_ptr<const Model> buildModel(const Scene& scene, BondLayout layout = BondLayout::Best);

// The OpenMP threads to step `model` with when no stepping plan chose them (a worker started
// with threads = 0; runs get theirs from the machine probe, core/run/stepping_plan.hpp):
// `requested` when > 0, else OMP_NUM_THREADS's
// count when that is set (the user's choice; `propice --threads N` sets it), else one thread
// per kBondsPerThread stored bonds, between 1 and the cores OpenMP sees. Below that size the
// fork/join and barrier cost of a step's parallel regions eats the split: the default milling
// scene (172 k bonds) steps as fast on 1 thread as on 2, and the second core is then free for
// the renderer (docs/performance.md).
constexpr std::size_t kBondsPerThread = 200000;
int steppingThreads(const Model& model, int requested = 0);
// The same for a model of `bonds` stored bonds that is not built yet.
int steppingThreadsFor(std::size_t bonds, int requested = 0);

}  // namespace propice
