// The bond law with a softening tail in tension (ice.bond_law = "softening",
// core/physics/bond_tail.hpp): one bond's law, every kernel path against the reference, the
// scene's checks, and a bar pulled apart: the tail keeps the brittle bar's strength and
// dissipates the scene's fracture energy, at two horizons.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/base/errors.hpp"
#include "core/physics/bond_tail.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/run/run_summary.hpp"
#include "kernel_test_support.hpp"
#include "test_support.hpp"

using namespace propice;

// Pulled on from zero in small steps, one bond traces the triangle: its force (the elastic
// stretch) rises to s0, falls linearly to zero at k s0, and the tail's work adds up to the
// triangle's whole area s0 (k s0) / 2 (in units of c beta V^2 |xi|): the elastic energy the
// bond held at its peak is given up along the tail, and it ends holding none.
// Unloaded on the way, it springs back along the elastic slope from its set, and reloaded it
// rejoins the tail where it left it.
TEST(Softening, OneBondTracesTheTriangleAndUnloadsElastically) {
  const double s0 = 1e-4, k = 4;
  const TensionTail<double> tail = tensionTail<double>(k);
  double set = 0, work = 0, peak = 0;
  bool ended = false;
  const int steps = 4000;
  for (int n = 1; n <= steps && !ended; ++n) {
    const double total = 5e-4 * n / steps;
    const TailStep<double> step = tensionTailStep(total - set, set, s0, tail);
    const double force = step.softens ? step.stretch : total - set;
    peak = std::max(peak, force);
    if (step.softens) {
      work += step.work;
      set = step.set;
      ended = step.ends;
      if (!ended) {
        EXPECT_NEAR(force, s0 * (k * s0 - total) / (k * s0 - s0), 1e-12) << "off the tail";
      }
    }
    if (total > s0 + 1e-12) {
      EXPECT_TRUE(step.softens) << "loading past the peak: on the tail";
    }
  }
  ASSERT_TRUE(ended) << "the tail never ended";
  EXPECT_NEAR(peak, s0, 1e-12);
  EXPECT_NEAR(work, 0.5 * s0 * k * s0, 1e-9 * s0 * s0);
  EXPECT_NEAR(set, k * s0, 2e-7) << "a bond that ends keeps its total stretch";

  // Half way down the tail, unloaded and reloaded.
  set = 0;
  const TailStep<double> half = tensionTailStep(2.5e-4, 0.0, s0, tail);
  ASSERT_TRUE(half.softens);
  ASSERT_FALSE(half.ends);
  set = half.set;
  const double onTail = half.stretch;
  EXPECT_NEAR(onTail, s0 * (4e-4 - 2.5e-4) / 3e-4, 1e-12);
  const TailStep<double> back = tensionTailStep(2.0e-4 - set, set, s0, tail);
  EXPECT_FALSE(back.softens) << "unloading must be elastic";
  const TailStep<double> again = tensionTailStep(2.5e-4 - set, set, s0, tail);
  EXPECT_FALSE(again.softens) << "reloaded to where it left: still on the cap, not past it";
  EXPECT_NEAR(2.5e-4 - set, onTail, 1e-15);

  // A crushed bond (set below zero) pulled flows at s0 until its set is back at zero.
  const TailStep<double> crushed = tensionTailStep(1.5e-4, -1e-4, s0, tail);
  ASSERT_TRUE(crushed.softens);
  EXPECT_NEAR(crushed.stretch, s0, 1e-15);
  EXPECT_NEAR(crushed.set, -5e-5, 1e-15);
  EXPECT_NEAR(crushed.work, s0 * 5e-5, 1e-18);
}

// Every kernel path softens as the reference (test::expectEveryKernelPathAsReference), with
// the tail alone and with crushing beside it.
TEST(Softening, EveryKernelPathSoftensAsTheReference) {
  // kBlock's brittle bond holds about 10 J/m^2 at s0 = 5e-4: 40 J/m^2 gives k of about 4.
  const std::string softening = "ice.bond_law=\"softening\"";
  for (const std::vector<std::string>& keys :
       {std::vector<std::string>{softening, "ice.fracture_energy=40"},
        std::vector<std::string>{softening, "ice.fracture_energy=40",
                                 "ice.compressive_strength=3e7"}}) {
    const auto model = test::modelFromToml(test::kBlock, keys);
    SCOPED_TRACE(keys.back());
    ASSERT_TRUE(model->material.softens());
    ASSERT_NEAR(model->material.softeningRatio, 4, 0.1);
    State start = makeInitialState(*model);
    ASSERT_EQ(start.plasticSet.size(), model->bonds.size());
    test::deform(*model, start, 7e-4, 7);
    const State reference = test::expectEveryKernelPathAsReference(*model, start, 3e-4);
    EXPECT_GT(reference.ledger.softening, 0) << "no bond softened";
    EXPECT_GT(reference.brokenBonds, 0u) << "no tail ended";
  }
}

// The float kernel (the milling scenes' precision) softens as the double one, each of its
// passes: the forces within 0.1 % of the largest, the tail's work within 0.1 %, the same
// bonds at the tail's end but for a few whose end falls within float round-off.
TEST(Softening, FloatKernelSoftensAsTheDoubleOne) {
  const auto model =
      test::modelFromToml(test::kBlock, {"ice.bond_law=\"softening\"", "ice.fracture_energy=40"});
  State start = makeInitialState(*model);
  test::deform(*model, start, 7e-4, 7);
  State reference = start;
  computeForcesReference(*model, reference);
  ASSERT_GT(reference.ledger.softening, 0);
  for (BondLayout layout : {BondLayout::Rows, BondLayout::Best}) {
    for (SimdTarget pass : runnableSimdTargets()) {
      SCOPED_TRACE(simdTargetName(pass));
      State single = start;
      computeForcesFast(*model, single, Precision::Float, pass, layout);
      const double scale = test::maxNorm(reference.force);
      double worst = 0;
      for (std::size_t i = 0; i < model->particleCount(); ++i) {
        worst = std::max(worst, (single.force[i] - reference.force[i]).norm());
      }
      EXPECT_LT(worst, 1e-3 * scale);
      EXPECT_NEAR(single.ledger.softening, reference.ledger.softening,
                  1e-3 * reference.ledger.softening);
      const double broken = static_cast<double>(reference.brokenBonds);
      EXPECT_NEAR(static_cast<double>(single.brokenBonds), broken, 1e-3 * broken + 2);
    }
  }
}

// A tail of no length is the brittle law bit for bit; a fracture energy below the brittle
// bond's is refused, naming the key; the tail needs both of its parameters.
TEST(Softening, SceneChecks) {
  // kBlock's brittle G0 at s0 = 5e-4, from the same formula the material uses.
  const auto brittle = test::modelFromToml(test::kBlock);
  const double g0 = brittle->material.fractureEnergy;
  char exact[64];
  std::snprintf(exact, sizeof exact, "ice.fracture_energy=%.17g", g0);
  const auto noTail = test::modelFromToml(test::kBlock, {"ice.bond_law=\"softening\"", exact});
  EXPECT_FALSE(noTail->material.softens());
  State a = makeInitialState(*brittle), b = makeInitialState(*noTail);
  test::deform(*brittle, a, 2e-3, 3);
  b.position = a.position;
  computeForcesFast(*brittle, a, Precision::Double, SimdTarget::Scalar, BondLayout::Best);
  computeForcesFast(*noTail, b, Precision::Double, SimdTarget::Scalar, BondLayout::Best);
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.broken, b.broken);

  try {
    test::modelFromToml(test::kBlock, {"ice.bond_law=\"softening\"", "ice.fracture_energy=5"});
    FAIL() << "a tail that dissipates less than none was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ice.fracture_energy"), std::string::npos) << e.what();
  }
  const std::string noStretch =
      "[ice]\nsize = [0.004, 0.004, 0.004]\ndx = 0.001\nfracture_energy = 2\n"
      "bond_law = \"softening\"\n[time]\nsteps = 1\n";
  try {
    test::modelFromToml(noStretch);
    FAIL() << "softening without critical_stretch was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bond_law"), std::string::npos) << e.what();
  }
  try {
    test::modelFromToml(test::kBlock, {"ice.bond_law=\"ductile\""});
    FAIL() << "an unknown bond law was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("softening"), std::string::npos) << e.what();
  }
}

namespace {

// A slab split in two along x = 0: the halves are moved apart rigidly, in small steps of the
// opening, until every bond across the plane has broken, so that only those bonds stretch and
// what the bonds dissipate (fracture plus the tail) per unit of the cross-section is the
// energy of a crack plane, G0 in the continuum. The section is 24 x 24 dx; the bonds near its
// free edges are fewer, which takes some per cent off at both horizons alike.
struct Split {
  double dissipated = 0;  // [J/m^2]
  double lawG0 = 0;       // the material's G0 [J/m^2]
  std::size_t broken = 0;
  std::size_t crossing = 0;  // bonds across the plane
};

Split splitApart(double horizonFactor, const std::string& law) {
  const double dx = 0.001, width = 24 * dx;
  const double length = 2 * (std::ceil(horizonFactor) + 1) * dx;
  char ice[512];
  std::snprintf(ice, sizeof ice,
                "[ice]\nsize = [%g, %g, %g]\ndx = %g\nhorizon_factor = %g\n"
                "youngs_modulus = 5e9\ncritical_stretch = 2e-4\nfracture_energy = 4\n"
                "bond_law = \"%s\"\nshort_range = false\n[time]\nsteps = 1\n",
                length, width, width, dx, horizonFactor, law.c_str());
  const auto model = test::modelFromToml(ice);
  State state = makeInitialState(*model);
  Split r;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    for (std::uint32_t b = model->bonds.offset[i]; b < model->bonds.offset[i + 1]; ++b) {
      const double xi = model->reference[i].x(), xj = model->reference[model->bonds.partner[b]].x();
      if ((xi < 0) != (xj < 0)) ++r.crossing;
    }
  }
  // A crossing bond of length |xi| and x-extent xi_x stretches by about w xi_x / |xi|^2: the
  // least steep (xi_x = dx, |xi| = delta) has ended once w = k s0 delta m. The opening grows
  // geometrically, by 0.5 % a step, so that each bond passes its peak and its end by at most
  // that much of its stretch (the brittle bond's energy at its break is taken there).
  const PmbMaterial& mat = model->material;
  const double ratio = std::max(1.0, mat.softeningRatio);
  const double last = 1.5 * ratio * mat.criticalStretch * mat.horizon * horizonFactor;
  for (double w = 0.5 * mat.criticalStretch * dx; w < last; w *= 1.005) {
    for (std::size_t i = 0; i < model->particleCount(); ++i) {
      const double side = model->reference[i].x() < 0 ? -0.5 : 0.5;
      state.position[i] = model->reference[i] + Vec3(side * w, 0, 0);
    }
    computeForces(*model, state);
  }
  r.dissipated = (state.ledger.fracture + state.ledger.softening) / (width * width);
  r.lawG0 = model->material.fractureEnergy;
  r.broken = state.brokenBonds;
  return r;
}

}  // namespace

// The fracture energy is the scene's at any horizon with the tail, and the brittle law's
// 9 kappa delta s0^2 / 5 (proportional to delta at a fixed s0) without it. At m = 3 and 4 on
// the same dx and s0, a crack plane opened through the slab breaks every bond across it and
// no other, and with the tail it costs k = G0 / G0_brittle times what it costs with the
// brittle law (within 1 %: the brittle bond's energy is taken a step past its peak): the
// same fraction of the scene's G0 = 4 J/m^2 as the brittle plane is of the brittle law's G0,
// a fraction the lattice's sum over the crossing bonds and the section's edges set (printed;
// within 20 % of 1 here).
TEST(Softening, ACrackPlaneCostsTheScenesFractureEnergyAtAnyHorizon) {
  for (double m : {3.0, 4.0}) {
    const Split brittle = splitApart(m, "brittle"), soft = splitApart(m, "softening");
    std::printf(
        "m = %.0f: brittle %.3f J/m^2 (its law's G0 %.3f, %.2f of it), softening %.3f J/m^2 "
        "(G0 %.1f, %.2f of it); %zu of %zu crossing bonds broken\n",
        m, brittle.dissipated, brittle.lawG0, brittle.dissipated / brittle.lawG0, soft.dissipated,
        soft.lawG0, soft.dissipated / soft.lawG0, soft.broken, soft.crossing);
    for (const Split* s : {&brittle, &soft}) {
      EXPECT_EQ(s->broken, s->crossing) << "a bond across the plane was left, or one off it broke";
    }
    const double k = soft.lawG0 / brittle.lawG0;
    EXPECT_NEAR(soft.dissipated / brittle.dissipated, k, 0.01 * k);
    EXPECT_NEAR(soft.dissipated, soft.lawG0, 0.2 * soft.lawG0);
  }
}

// A milling run whose bonds soften (and crush): the bodies' and supports' work equals what the
// ice gained plus what it dissipated within 5 %, the tail's work one of the items.
TEST(Softening, EnergyBalanceOfAMillingRunCloses) {
  // Half the brittle s0 of G0 = 2 J/m^2 at this horizon: k of about 4.
  const auto model = test::modelFromToml(test::miniMillingScene(
      "critical_stretch = 7.5e-5\nbond_law = \"softening\"\ncompressive_strength = 5e6\n"
      "crushed_damping_ratio = 0.5\ncrushed_friction = 0.3\n"));
  ASSERT_TRUE(model->material.softens());
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  const EnergyBalance b = energyBalance(state, energy(*model, state));
  std::printf(
      "input %.4g J, gained %.4g J, dissipated %.4g J (fracture %.3g, softening %.3g, contact "
      "%.3g, layers %.3g, granular %.3g, yield %.3g); residual %.2f %%\n",
      b.input, b.gained, b.dissipated, state.ledger.fracture, state.ledger.softening,
      state.ledger.contactLoss, state.ledger.layerLoss, state.ledger.granularLoss,
      state.ledger.crushing, 100 * b.relativeResidual);
  ASSERT_GT(state.contactEvents, 0u);
  ASSERT_GT(state.ledger.softening, 0) << "no bond softened";
  EXPECT_LT(b.relativeResidual, 0.05);
}
