// The fast PMB kernel against the plain reference kernel on a randomly deformed lattice:
// forces, broken bonds, s0 updates and energies equal to round-off in double, and within a
// stated tolerance in float.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/physics/pmb_vector_passes.hpp"
#include "core/physics/unbonded_pairs.hpp"
#include "kernel_test_support.hpp"
#include "test_support.hpp"

using namespace propice;
using propice::test::deform;
using propice::test::expectSameToRoundOff;
using propice::test::kBlock;
using propice::test::maxNorm;

TEST(PmbFast, DoubleKernelEqualsReferenceToRoundOff) {
  const auto model = test::modelFromToml(kBlock);
  ASSERT_GT(model->particleCount(), 1000u);
  State fast = makeInitialState(*model);
  // Stretches up to several s0: many bonds break, and s0 moves (alpha rule).
  deform(*model, fast, 2e-3, 7);
  State reference = fast;
  // Three evaluations at successively deformed states: broken flags and s0 carry over.
  for (int round = 0; round < 3; ++round) {
    computeForcesFast(*model, fast, Precision::Double);
    computeForcesReference(*model, reference);
    expectSameToRoundOff(*model, fast, reference);
    if (round == 0) {
      EXPECT_GT(reference.brokenBonds, 0u);
      EXPECT_GT(reference.shortRangeEnergy, 0);
    }
    deform(*model, fast, 5e-4, 11 + round);
    reference.position = fast.position;
  }
}

TEST(PmbFast, FloatKernelIsCloseToDouble) {
  // Small deformations (no breaking): the float kernel's force error relative to the
  // largest force is what the speed-vs-accuracy study reports.
  const auto model = test::modelFromToml(kBlock);
  State fast = makeInitialState(*model);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1e-5 * model->material.dx);
  for (Vec3& p : fast.position) p += Vec3(g(rng), g(rng), g(rng));
  State reference = fast;
  computeForcesFast(*model, fast, Precision::Float);
  computeForcesReference(*model, reference);
  const double scale = maxNorm(reference.force);
  double worst = 0;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    worst = std::max(worst, (fast.force[i] - reference.force[i]).norm());
  }
  EXPECT_LT(worst, 5e-2 * scale);
  EXPECT_EQ(fast.brokenBonds, reference.brokenBonds);
  std::printf("float kernel: max |dF| / max |F| = %.2e at strain ~1e-5\n", worst / scale);
}

TEST(PmbFast, ScratchIsNotSharedByCopies) {
  const auto model = test::modelFromToml(kBlock);
  State a = makeInitialState(*model);
  ASSERT_TRUE(a.work.fast.data);
  State b = a;
  EXPECT_FALSE(b.work.fast.data);
  deform(*model, b, 1e-4, 5);
  computeForces(*model, b);
  EXPECT_TRUE(b.work.fast.data);
  EXPECT_NE(a.work.fast.data.get(), b.work.fast.data.get());
}

// The vector row pass of every instruction set this CPU runs against the generic one, through
// the whole kernel in the partner-list layout (the stencil's passes: test_lattice_stencil.cpp):
// in double equal to round-off with the same bonds broken, in float within float round-off.
// Rows of every length occur (surface particles), so masked tails are used.
TEST(PmbFast, VectorRowPassesEqualGenericOne) {
  const auto model = test::modelFromToml(kBlock);
  int vectorTargets = 0;
  for (SimdTarget target : runnableSimdTargets()) {
    if (target == SimdTarget::Scalar) continue;
    ++vectorTargets;
    SCOPED_TRACE(simdTargetName(target));
    State vector = makeInitialState(*model);
    deform(*model, vector, 2e-3, 7);
    State generic = vector;
    for (int round = 0; round < 3; ++round) {
      computeForcesFast(*model, vector, Precision::Double, target, BondLayout::Rows);
      computeForcesFast(*model, generic, Precision::Double, SimdTarget::Scalar, BondLayout::Rows);
      expectSameToRoundOff(*model, vector, generic);
      if (round == 0) {
        EXPECT_GT(generic.brokenBonds, 0u);
      }
      deform(*model, vector, 5e-4, 11 + round);
      generic.position = vector.position;
    }

    // Float, below the breaking strain: the two float paths differ by float round-off only.
    State floatVector = makeInitialState(*model);
    deform(*model, floatVector, 5e-5, 3);
    State floatGeneric = floatVector;
    computeForcesFast(*model, floatVector, Precision::Float, target, BondLayout::Rows);
    computeForcesFast(*model, floatGeneric, Precision::Float, SimdTarget::Scalar, BondLayout::Rows);
    const double scale = maxNorm(floatGeneric.force);
    double worst = 0;
    for (std::size_t i = 0; i < model->particleCount(); ++i) {
      worst = std::max(worst, (floatVector.force[i] - floatGeneric.force[i]).norm());
    }
    EXPECT_LT(worst, 1e-5 * scale);  // measured 1e-7: a few float ulps of the largest force
    EXPECT_EQ(floatVector.broken, floatGeneric.broken);
    std::printf("%s (%u double lanes) row pass vs generic, float: max |dF| / max |F| = %.2e\n",
                simdTargetName(target), vectorDoubleLanes(target), worst / scale);
  }
  if (vectorTargets == 0) GTEST_SKIP() << "this build or CPU has no vector target";
}

// The unbonded short-range pairs come from a Verlet list (core/physics/unbonded_pairs.hpp), rebuilt
// only when a particle has moved half its skin and extended as particles get damaged. Under
// a random walk that crosses the skin many times and keeps breaking bonds, the forces must
// stay those of the reference kernel, which searches every pair at every evaluation.
TEST(PmbFast, UnbondedPairListMatchesPerStepSearch) {
  const auto model = test::modelFromToml(kBlock);
  State fast = makeInitialState(*model);
  deform(*model, fast, 2e-3, 21);
  State reference = fast;
  std::mt19937 rng(5);
  std::normal_distribution<double> walk(0, 0.05 * model->material.dx);
  UnbondedPairs list;  // fed the same states, to count its rebuilds
  std::vector<std::uint32_t> damaged;
  for (int round = 0; round < 16; ++round) {
    computeForcesFast(*model, fast, Precision::Double);
    computeForcesReference(*model, reference);
    expectSameToRoundOff(*model, fast, reference);
    damaged.clear();
    for (std::uint32_t i = 0; i < fast.position.size(); ++i) {
      if (fast.brokenCount[i] > 0) damaged.push_back(i);
    }
    list.update(*model, fast.position, damaged);
    // A third of the particles take a step each round (~0.05 dx per axis): over the rounds the
    // walk exceeds the skin, so the list is rebuilt, and more bonds break in between.
    for (std::size_t i = 0; i < fast.position.size(); i += 3) {
      fast.position[i] += Vec3(walk(rng), walk(rng), walk(rng));
    }
    reference.position = fast.position;
  }
  EXPECT_GT(reference.shortRangeEnergy, 0);
  std::printf("unbonded pair list: %zu rebuilds in 16 evaluations\n", list.rebuilds());
  EXPECT_GT(list.rebuilds(), 1u);   // the walk crossed the skin
  EXPECT_LT(list.rebuilds(), 16u);  // and the list outlived some rounds
}
