// The lattice stencil (core/ice/lattice_stencil.hpp) and the bond loop that walks it
// (core/physics/stencil_bond_loop.hpp): it must hold exactly the model's bonds, refuse particle
// sets that are not a full lattice, and give the forces, breaks and s0 of the reference kernel and
// of the partner-list rows to round-off.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <set>
#include <string>

#include "core/ice/lattice_stencil.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "kernel_test_support.hpp"
#include "test_support.hpp"

using namespace propice;
using propice::test::deform;
using propice::test::expectSameToRoundOff;
using propice::test::kBlock;

namespace {

// A LAMMPS-style disk (cylinder, lattice at the origin) of the block's material: rows of
// many lengths, one run each, and the thin axis is not the run axis.
std::shared_ptr<const Model> diskModel() {
  return test::modelFromToml(kBlock,
                             {"ice.shape=cylinder", "ice.cylinder_axis=z", "ice.lattice=origin",
                              "ice.size=[0.012, 0.012, 0.0025]", "ice.center=[0.0, 0.0, 0.00125]"});
}

// Every stencil bond is a model bond, and every model bond comes up exactly once.
void expectStencilHoldsTheBonds(const Model& model) {
  std::string whyNot;
  const auto stencil = buildLatticeStencil(model.reference, model.bonds, model.material.dx,
                                           model.material.horizon, &whyNot);
  ASSERT_TRUE(stencil) << whyNot;
  EXPECT_EQ(stencil->bonds, model.bonds.size());
  std::vector<int> seen(model.bonds.size(), 0);
  std::size_t expectedBond = 0;
  forEachStencilBond(*stencil, [&](std::size_t bond, std::uint32_t a, std::uint32_t b) {
    EXPECT_EQ(bond, expectedBond++);
    if (a > b) std::swap(a, b);
    const auto first = model.bonds.partner.begin() + model.bonds.offset[a];
    const auto last = model.bonds.partner.begin() + model.bonds.offset[a + 1];
    const auto it = std::lower_bound(first, last, b);
    ASSERT_TRUE(it != last && *it == b) << "stencil bond " << a << "-" << b << " is no model bond";
    const std::size_t k = static_cast<std::size_t>(it - model.bonds.partner.begin());
    ++seen[k];
    // Its class is the model bond's, so the kernels use the same |xi| and beta.
  });
  for (std::size_t k = 0; k < seen.size(); ++k) ASSERT_EQ(seen[k], 1) << "model bond " << k;
  // Runs tile the particles in kernel order, and the order is a permutation.
  std::set<std::uint32_t> particles(stencil->order.begin(), stencil->order.end());
  EXPECT_EQ(particles.size(), model.particleCount());
  std::uint32_t next = 0;
  for (const StencilRun& run : stencil->runs) {
    EXPECT_EQ(run.start, next);
    next += run.length;
  }
  EXPECT_EQ(next, model.particleCount());
}

// Three evaluations at successively deformed states (bonds break, s0 moves): the stencil
// loop against the reference kernel and against the rows, with the passes of `pass`.
void expectStencilKernelMatches(const Model& model, SimdTarget pass) {
  SCOPED_TRACE(simdTargetName(pass));
  ASSERT_TRUE(usesLatticeStencil(model));
  State stencil = makeInitialState(model);
  deform(model, stencil, 2e-3, 7);
  State rows = stencil;
  State reference = stencil;
  for (int round = 0; round < 3; ++round) {
    computeForcesFast(model, stencil, Precision::Double, pass, BondLayout::Best);
    computeForcesFast(model, rows, Precision::Double, pass, BondLayout::Rows);
    computeForcesReference(model, reference);
    expectSameToRoundOff(model, stencil, reference);
    expectSameToRoundOff(model, stencil, rows);
    if (round == 0) {
      EXPECT_GT(reference.brokenBonds, 0u);
      EXPECT_GT(reference.shortRangeEnergy, 0);
    }
    deform(model, stencil, 5e-4, 11 + round);
    rows.position = stencil.position;
    reference.position = stencil.position;
  }
}

}  // namespace

TEST(LatticeStencil, HoldsExactlyTheBondsOfABoxAndADisk) {
  expectStencilHoldsTheBonds(*test::modelFromToml(kBlock));
  expectStencilHoldsTheBonds(*diskModel());
}

TEST(LatticeStencil, RunsAlongTheLongestAxis) {
  const auto model = test::modelFromToml(kBlock);  // 8 x 6 x 5 mm: x is the longest
  const auto stencil = buildLatticeStencil(model->reference, model->bonds, model->material.dx,
                                           model->material.horizon, nullptr);
  ASSERT_TRUE(stencil);
  EXPECT_EQ(stencil->fastAxis, 0);
  EXPECT_EQ(stencil->runs.front().length, 16u);
}

TEST(LatticeStencil, RefusesParticlesOffTheLatticeAndMissingBonds) {
  const auto model = test::modelFromToml(kBlock);
  std::string whyNot;
  std::vector<Vec3> moved = model->reference;
  moved[5].x() += 0.01 * model->material.dx;
  EXPECT_FALSE(buildLatticeStencil(moved, model->bonds, model->material.dx, model->material.horizon,
                                   &whyNot));
  EXPECT_NE(whyNot.find("lattice"), std::string::npos) << whyNot;
  // A bond list with one bond missing (as a pre-crack would leave it) is not the stencil's.
  BondList fewer = buildBonds(model->reference, model->material.horizon, model->material.dx,
                              PartialVolume::LammpsTaper);
  ASSERT_EQ(fewer.size(), model->bonds.size());
  fewer.partner.pop_back();
  fewer.lengthClass.pop_back();
  fewer.offset.back() -= 1;
  whyNot.clear();
  EXPECT_FALSE(buildLatticeStencil(model->reference, fewer, model->material.dx,
                                   model->material.horizon, &whyNot));
  EXPECT_NE(whyNot.find("bonds"), std::string::npos) << whyNot;
}

TEST(LatticeStencil, KernelEqualsReferenceAndRowsToRoundOff) {
  // Every instruction set this CPU runs, the generic passes (scalar) among them.
  for (SimdTarget pass : runnableSimdTargets()) {
    expectStencilKernelMatches(*test::modelFromToml(kBlock), pass);
    expectStencilKernelMatches(*diskModel(), pass);
  }
}

// Bonds broken by another kernel on the same State (the record is State::broken) are seen by
// the stencil's own flags at its next evaluation.
TEST(LatticeStencil, FollowsBondsBrokenElsewhere) {
  const auto model = test::modelFromToml(kBlock);
  State state = makeInitialState(*model);
  computeForcesFast(*model, state, Precision::Double);  // at rest: builds the stencil's flags
  ASSERT_EQ(state.brokenBonds, 0u);
  deform(*model, state, 2e-3, 9);
  computeForcesReference(*model, state);  // breaks bonds in State::broken only
  ASSERT_GT(state.brokenBonds, 0u);
  State reference = state;
  computeForcesFast(*model, state, Precision::Double);
  computeForcesReference(*model, reference);
  expectSameToRoundOff(*model, state, reference);
}

TEST(LatticeStencil, FloatKernelIsCloseToDoubleRows) {
  const auto model = diskModel();
  State stencil = makeInitialState(*model);
  deform(*model, stencil, 5e-5, 3);
  State rows = stencil;
  computeForcesFast(*model, stencil, Precision::Float, model->simd, BondLayout::Best);
  computeForcesFast(*model, rows, Precision::Double, model->simd, BondLayout::Rows);
  double scale = 0, worst = 0;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    scale = std::max(scale, rows.force[i].norm());
    worst = std::max(worst, (stencil.force[i] - rows.force[i]).norm());
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(worst, 1e-3 * scale);
  EXPECT_EQ(stencil.broken, rows.broken);
  std::printf("float stencil vs double rows: max |dF| / max |F| = %.2e\n", worst / scale);
}

// The bond loop's chunks are taken by whichever thread comes free; each sums into its own
// accumulators, merged in chunk order. On a block long enough for eight chunks at 2, 3 and 4
// threads, the forces, the broken bonds and s0 are therefore the same to the bit however the
// chunks fell to the threads.
TEST(LatticeStencil, ChunkedLoopGivesTheSameForcesOnAnyNumberOfThreads) {
  const auto model = test::modelFromToml(kBlock, {"ice.size=[0.06, 0.05, 0.0015]"});
  ASSERT_TRUE(usesLatticeStencil(*model));
  const int before = omp_get_max_threads();
  std::vector<State> results;
  for (int threads : {2, 3, 4}) {
    omp_set_num_threads(threads);
    State s = makeInitialState(*model);
    for (int round = 0; round < 2; ++round) {
      deform(*model, s, round == 0 ? 2e-3 : 5e-4, 7 + static_cast<unsigned>(round));
      computeForcesFast(*model, s, Precision::Double, model->simd, BondLayout::Best);
    }
    results.push_back(std::move(s));
  }
  omp_set_num_threads(before);
  EXPECT_GT(results[0].brokenBonds, 0u);
  for (std::size_t k = 1; k < results.size(); ++k) {
    SCOPED_TRACE(k + 2);
    EXPECT_EQ(results[k].brokenBonds, results[0].brokenBonds);
    EXPECT_TRUE(results[k].broken == results[0].broken);
    EXPECT_TRUE(results[k].stretchLimit == results[0].stretchLimit);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < model->particleCount(); ++i) {
      if (results[k].force[i] != results[0].force[i]) ++differing;
    }
    EXPECT_EQ(differing, 0u);
  }
}
