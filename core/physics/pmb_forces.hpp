// The PMB bond loop (Silling & Askari 2005; LAMMPS pair peri/pmb) and the short-range
// repulsion between particles: fills State::force, breaks bonds past the critical stretch.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>

#include "core/model/bond_layout.hpp"
#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/unbonded_pairs.hpp"

namespace propice {

// Evaluates forces at state.position; returns the summed force on held particles [N] (the
// support's reaction, for the momentum balance). Breaks bonds past s0 and updates s0 (the
// LAMMPS alpha rule). Uses the fast kernel in the scene's precision (Scene::precision).
Vec3 computeForces(const Model& model, State& state);

// Sum of state.force over the held particles [N]: the supports' reaction (both kernels).
Vec3 heldForceSum(const Model& model, const State& state);

// The plain kernel, kept as the reference the fast ones are tested against. Deterministic
// for a fixed thread count: each thread adds into its own full-size buffer and the buffers
// are summed in thread order.
Vec3 computeForcesReference(const Model& model, State& state);

// The fast kernel (pmb_forces_fast.cpp): the same physics, equal to the reference to
// round-off in double. Rows are split between threads by bond count; each thread writes its
// own rows directly and the few rows past its block into a small halo buffer, merged in
// thread order (deterministic for a fixed thread count). Precision::Float evaluates bonds
// in float (positions relative to the block centre) and accumulates forces in float.
// `simd` picks the instruction set of the bond loop's inner passes (core/base/simd_target.hpp;
// the model's own, Model::simd, unless a test or benchmark asks for another; Scalar is the
// generic reference the vector passes are tested against). `layout` picks how bonds are
// walked: the lattice stencil (core/physics/stencil_bond_loop.hpp) wherever the model's bonds
// are one, else the partner-list rows; or the rows always.
Vec3 computeForcesFast(const Model& model, State& state, Precision precision);
Vec3 computeForcesFast(const Model& model, State& state, Precision precision, SimdTarget simd,
                       BondLayout layout = BondLayout::Best);
// The memory the fast kernel's scratch holds, per particle and per stored bond, from the sizes
// of its own buffers: the partner-list rows (`rows`) or the lattice stencil, in `precision`.
// For the memory estimate of a run before its model is built (core/run/memory_estimate.hpp).
struct KernelFootprint {
  double bytesPerParticle = 0;
  double bytesPerBond = 0;
};
KernelFootprint fastKernelFootprint(Precision precision, bool rows, bool plasticSets = false);
// The fast kernel's unbonded-pair list in `state` (empty before its first use), and the
// same list put back into a state whose scratch is fresh: a checkpoint needs it, since the
// list's order is the order its forces are summed in.
UnbondedPairs::Record unbondedPairsRecord(const State& state);
void restoreUnbondedPairs(const Model& model, State& state, UnbondedPairs::Record record);

// Whether computeForcesFast with BondLayout::Best walks `model`'s bonds as a lattice stencil;
// if not, `whyNot` says why.
bool usesLatticeStencil(const Model& model, std::string* whyNot = nullptr);

// One bond's force on particle i [N] for current separation d = x_j - x_i, reference length
// r0 and partial-volume factor beta; `stretch` receives s. Shared by the kernel and tests.
inline Vec3 pmbBondForce(const PmbMaterial& m, const Vec3& d, double r0, double beta,
                         double* stretch) {
  const double r = d.norm();
  double dr = r - r0;
  if (std::abs(dr) < 2.2204e-16) dr = 0;  // LAMMPS: avoid round-off forces at rest
  const double s = dr / r0;
  *stretch = s;
  if (r <= 0) return Vec3::Zero();
  return (m.micromodulus * s * beta * m.volume * m.volume / r) * d;
}

// The elastic energy 0.5 c beta V^2 |xi| s^2 [J] the bond from i to j (i < j, a row of
// model.bonds) holds at the current positions, s its elastic stretch: what breaking it
// dissipates (State::ledger.fracture).
double bondEnergy(const Model& model, const State& state, std::uint32_t i, std::uint32_t j);

// Short-range contact distance d_ij = min(0.9 |xi|, 1.35 dx) (LAMMPS peri/pmb).
inline double shortRangeDistance(double r0, double dx) {
  return std::min(0.9 * r0, 1.35 * dx);
}

}  // namespace propice
