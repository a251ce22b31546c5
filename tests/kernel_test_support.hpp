// Helpers shared by the force-kernel tests: a block that uses every branch of the kernel, a
// random deformation, the round-off comparison of two evaluated states, and every kernel path
// run against the reference over successive deformations.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/pmb_forces.hpp"

namespace propice::test {

// A LAMMPS-material block with alpha > 0, short-range forces and the partial-volume taper,
// so every branch of the kernel is used.
inline constexpr const char* kBlock = R"(
[ice]
size = [0.008, 0.006, 0.005]
dx = 0.0005
horizon_factor = 3.0002
density = 2200
micromodulus = 1.6863e22
critical_stretch = 0.0005
alpha = 0.25
partial_volume = "lammps"
short_range = true
[time]
dt = 1e-7
steps = 1
)";

// Random displacements of `amplitude` dx, plus a few particles pushed hard into a neighbour
// so that bonded and unbonded short-range forces act.
inline void deform(const Model& model, State& state, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, amplitude * model.material.dx);
  for (Vec3& p : state.position) p += Vec3(g(rng), g(rng), g(rng));
  for (std::size_t i = 0; i + 1 < state.position.size(); i += 97) {
    state.position[i] = 0.5 * (state.position[i] + state.position[i + 1]);
  }
}

inline double maxNorm(const std::vector<Vec3>& v) {
  double m = 0;
  for (const Vec3& x : v) m = std::max(m, x.norm());
  return m;
}

// Two evaluations of the same state agree to round-off in double: forces, s0, broken bonds
// and energies.
inline void expectSameToRoundOff(const Model& model, const State& got, const State& want) {
  const double scale = maxNorm(want.force);
  ASSERT_GT(scale, 0);
  for (std::size_t i = 0; i < model.particleCount(); ++i) {
    ASSERT_LE((got.force[i] - want.force[i]).norm(), 1e-12 * scale) << "particle " << i;
    ASSERT_NEAR(got.stretchLimit[i], want.stretchLimit[i], 1e-15) << "particle " << i;
    ASSERT_EQ(got.brokenCount[i], want.brokenCount[i]) << "particle " << i;
  }
  EXPECT_EQ(got.broken, want.broken);
  EXPECT_EQ(got.brokenBonds, want.brokenBonds);
  EXPECT_NEAR(got.elasticEnergy, want.elasticEnergy, 1e-11 * want.elasticEnergy);
  EXPECT_NEAR(got.shortRangeEnergy, want.shortRangeEnergy, 1e-11 * want.shortRangeEnergy + 1e-300);
}

// Every kernel path against the reference from `start`: the partner-list rows and the lattice
// stencil, each with the generic pass and the vector pass of every instruction set this CPU
// runs, in double, over three evaluations with a deformation of `amplitude` between them (the
// plastic sets carry over, in the stencil's own order and written back to State::plasticSet);
// this checks the dispatch and the write-back as much as the arithmetic. Returns the
// reference's state after the last path.
inline State expectEveryKernelPathAsReference(const Model& model, const State& start,
                                              double amplitude) {
  State reference;
  for (BondLayout layout : {BondLayout::Rows, BondLayout::Best}) {
    for (SimdTarget pass : runnableSimdTargets()) {
      SCOPED_TRACE(simdTargetName(pass));
      reference = start;
      State fast = start;
      for (int round = 0; round < 3; ++round) {
        computeForcesReference(model, reference);
        computeForcesFast(model, fast, Precision::Double, pass, layout);
        expectSameToRoundOff(model, fast, reference);
        for (std::size_t b = 0; b < model.bonds.size(); ++b) {
          // A bond whose softening tail ended keeps its total stretch, which may be large.
          const double want = reference.plasticSet[b], got = fast.plasticSet[b];
          if (std::abs(got - want) > 1e-15 + 1e-14 * std::abs(want)) {
            ADD_FAILURE() << "bond " << b << ": plastic set " << got << ", the reference's "
                          << want;
            break;
          }
        }
        EXPECT_NEAR(fast.ledger.crushing, reference.ledger.crushing,
                    1e-9 * reference.ledger.crushing + 1e-300);
        EXPECT_NEAR(fast.ledger.softening, reference.ledger.softening,
                    1e-9 * reference.ledger.softening + 1e-300);
        deform(model, fast, amplitude, 11 + static_cast<unsigned>(round));
        reference.position = fast.position;
      }
    }
  }
  return reference;
}

}  // namespace propice::test
