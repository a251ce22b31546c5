// PMB forces, the plain reference kernel: the bond loop over compressed rows, then unbonded
// short-range pairs among particles that have lost a bond (only there can fragments meet).
// The fast kernels (pmb_forces_fast.cpp) are tested against this one.
#include "core/physics/pmb_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/ice/cell_list.hpp"
#include "core/physics/bond_tail.hpp"
#include "core/physics/granular_contact.hpp"

namespace propice {

namespace {

void prepareWorkspace(const Model& model, State& state, int threads) {
  Workspace& w = state.work;
  const std::size_t n = model.particleCount();
  if (static_cast<int>(w.threadForce.size()) != threads) {
    w.threadForce.assign(static_cast<std::size_t>(threads), std::vector<Vec3>(n, Vec3::Zero()));
    w.threadBroken.assign(static_cast<std::size_t>(threads), {});
    if (model.material.alpha > 0) {
      w.threadStretchFloor.assign(static_cast<std::size_t>(threads), std::vector<double>(n));
    }
  }
}

// Collects particles with at least one broken bond, in index order.
void collectDamaged(const State& state, std::vector<std::uint32_t>& damaged) {
  damaged.clear();
  for (std::size_t i = 0; i < state.brokenCount.size(); ++i) {
    if (state.brokenCount[i] > 0) damaged.push_back(static_cast<std::uint32_t>(i));
  }
}

}  // namespace

Vec3 computeForcesReference(const Model& model, State& state) {
  const int threads = omp_get_max_threads();
  prepareWorkspace(model, state, threads);
  const PmbMaterial& mat = model.material;
  const BondList& bonds = model.bonds;
  const std::size_t n = model.particleCount();
  const double volume2 = mat.volume * mat.volume;
  const double s00 = mat.criticalStretch;
  const double alpha = mat.alpha;
  const bool shortRange = model.scene.ice.shortRange;
  const double srStiffness = pmbShortRangeStiffness(mat);  // [N/m]
  const double horizon2 = mat.horizon * mat.horizon;

  // Unbonded pairs can only come close where bonds have broken.
  collectDamaged(state, state.work.damaged);
  const bool searchUnbonded = shortRange && !state.work.damaged.empty();
  CellList cells;
  if (searchUnbonded) cells.build(state.position, 1.35 * mat.dx);

  const GranularLaw granular = granularLaw(mat, model.scene.ice, model.particleMass);
  const bool plasticSets = mat.hasPlasticSets();
  const TensionTail<double> tailLaw =
      mat.softens() ? tensionTail<double>(mat.softeningRatio) : TensionTail<double>{};
  const TensionTail<double>* tail = mat.softens() ? &tailLaw : nullptr;
  double elastic = 0, repulsion = 0, fracture = 0, granularPower = 0, plasticWork = 0;
  double tailWork = 0;
#pragma omp parallel num_threads(threads) reduction(+ : elastic, repulsion, fracture, granularPower, \
                                                        plasticWork, tailWork)
  {
    const int t = omp_get_thread_num();
    std::vector<Vec3>& f = state.work.threadForce[static_cast<std::size_t>(t)];
    std::fill(f.begin(), f.end(), Vec3::Zero());
    std::vector<std::uint32_t>& brokenNow = state.work.threadBroken[static_cast<std::size_t>(t)];
    brokenNow.clear();
    std::vector<double>* floorBuf =
        alpha > 0 ? &state.work.threadStretchFloor[static_cast<std::size_t>(t)] : nullptr;
    if (floorBuf) std::fill(floorBuf->begin(), floorBuf->end(), -1e300);

#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 xi = state.position[i];
      Vec3 fi = Vec3::Zero();
      const double s0i = state.stretchLimit[i];
      for (std::uint32_t b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b) {
        const std::uint32_t j = bonds.partner[b];
        const Vec3 d = state.position[j] - xi;
        const double r0 = bonds.classLength[bonds.lengthClass[b]];
        if (!state.broken[b]) {
          const double beta = bonds.classFactor[bonds.lengthClass[b]];
          double s = 0;
          Vec3 fb = pmbBondForce(mat, d, r0, beta, &s);
          const double s0Smaller = std::min(s0i, state.stretchLimit[j]);
          bool tailEnds = false;
          if (plasticSets) {
            // Elastic-perfectly-plastic in compression: the elastic stretch is s - s_p and
            // never below -s_y; past it the set follows and the bond flows at its yield force.
            const double set = state.plasticSet[b];
            double elasticStretch = s - set;
            if (elasticStretch < -mat.yieldStretch) {
              const double newSet = s + mat.yieldStretch;
              state.plasticSet[b] = newSet;
              plasticWork +=
                  mat.micromodulus * beta * volume2 * mat.yieldStretch * r0 * (set - newSet);
              elasticStretch = -mat.yieldStretch;
            } else if (tail) {
              // The softening tail in tension (bond_tail.hpp).
              const TailStep<double> step = tensionTailStep(elasticStretch, set, s0Smaller, *tail);
              if (step.softens) {
                state.plasticSet[b] = step.set;
                tailWork += mat.micromodulus * beta * volume2 * r0 * step.work;
                elasticStretch = step.stretch;
                tailEnds = step.ends;
              }
            }
            const double r = d.norm();
            fb = r > 0 ? Vec3((mat.micromodulus * elasticStretch * beta * volume2 / r) * d)
                       : Vec3(Vec3::Zero());
            s = elasticStretch;
          }
          fi += fb;
          f[j] -= fb;
          const double bondElastic = 0.5 * mat.micromodulus * s * s * r0 * beta * volume2;
          elastic += bondElastic;
          // LAMMPS: the bond breaks after this step's force, against s0 of the last step; with
          // a softening tail, when the tail ends.
          if (tail ? tailEnds : s > s0Smaller) {
            state.broken[b] = 1;
            brokenNow.push_back(b);
            fracture += bondElastic;
          }
          if (floorBuf) {
            const double floor = s00 - alpha * s;
            (*floorBuf)[i] = std::max((*floorBuf)[i], floor);
            (*floorBuf)[j] = std::max((*floorBuf)[j], floor);
          }
        }
        if (shortRange) {
          const double contact = shortRangeDistance(r0, mat.dx);
          const double r = d.norm();
          if (r < contact && r > 0) {
            const Vec3 push = (srStiffness * (contact - r) / r) * d;  // on j, away from i
            fi -= push;
            f[j] += push;
            repulsion += 0.5 * srStiffness * (contact - r) * (contact - r);
          }
        }
      }
      f[i] += fi;
    }

    if (searchUnbonded) {
      const std::vector<std::uint32_t>& damaged = state.work.damaged;
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < damaged.size(); ++k) {
        const std::uint32_t i = damaged[k];
        const Vec3 xi = state.position[i];
        cells.forEachNear(xi, [&](std::uint32_t j) {
          if (j == i) return;
          // A pair of two damaged particles is taken once, from its lower index.
          if (state.brokenCount[j] > 0 && j < i) return;
          if ((model.reference[j] - model.reference[i]).squaredNorm() <= horizon2) return;
          const double r0 = (model.reference[j] - model.reference[i]).norm();
          const GranularForce g =
              granularForce(state.position[j] - xi, state.velocity[j] - state.velocity[i],
                            shortRangeDistance(r0, mat.dx), granular);
          if (g.touching) {
            f[i] -= g.onJ;
            f[j] += g.onJ;
            repulsion += g.energy;
            granularPower += g.power;
          }
        });
      }
    }

    // Sum the thread buffers in thread order (deterministic), one slice per thread.
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 sum = Vec3::Zero();
      for (const auto& buf : state.work.threadForce) sum += buf[i];
      state.force[i] = sum;
    }
    if (alpha > 0) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        double best = -1e300;
        for (const auto& buf : state.work.threadStretchFloor) best = std::max(best, buf[i]);
        // Particles with no intact bond keep their last limit.
        if (best > -1e299) state.stretchLimit[i] = best;
      }
    }
  }

  for (const auto& list : state.work.threadBroken) {
    for (std::uint32_t b : list) {
      ++state.brokenCount[bonds.partner[b]];
      ++state.brokenBonds;
    }
  }
  // The owner row of each broken bond: found by binary search on the row offsets.
  for (const auto& list : state.work.threadBroken) {
    for (std::uint32_t b : list) {
      const auto it = std::upper_bound(bonds.offset.begin(), bonds.offset.end(), b);
      ++state.brokenCount[static_cast<std::size_t>(it - bonds.offset.begin() - 1)];
    }
  }
  state.elasticEnergy = elastic;
  state.shortRangeEnergy = repulsion;
  state.ledger.fracture += fracture;
  state.ledger.granularLoss += granularPower * model.time.dt;
  state.ledger.crushing += plasticWork;
  state.ledger.softening += tailWork;

  return heldForceSum(model, state);
}

double bondEnergy(const Model& model, const State& state, std::uint32_t i, std::uint32_t j) {
  const PmbMaterial& mat = model.material;
  const double r0 = (model.reference[j] - model.reference[i]).norm();
  const double beta = partialVolumeFactor(r0, mat.horizon, mat.dx, model.scene.ice.partialVolume);
  double s = 0;
  pmbBondForce(mat, state.position[j] - state.position[i], r0, beta, &s);
  if (!state.plasticSet.empty()) {  // the elastic stretch of a bond that has yielded
    // The bond is stored in the row of its lower end (the stencil names its ends either way).
    const BondList& bonds = model.bonds;
    const std::uint32_t low = std::min(i, j), high = std::max(i, j);
    for (std::uint32_t k = bonds.offset[low]; k < bonds.offset[low + 1]; ++k) {
      if (bonds.partner[k] == high) s -= state.plasticSet[k];
    }
  }
  return 0.5 * mat.micromodulus * s * s * r0 * beta * mat.volume * mat.volume;
}

Vec3 heldForceSum(const Model& model, const State& state) {
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t i : model.heldIndex) sum += state.force[i];
  return sum;
}

Vec3 computeForces(const Model& model, State& state) {
  return computeForcesFast(model, state, model.scene.precision, model.simd, model.bondLayout);
}

}  // namespace propice
