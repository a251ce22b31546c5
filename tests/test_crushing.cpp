// Ice that crushes (ice.compressive_strength) and crushed ice as a granular medium
// (ice.crushed_damping_ratio, ice.crushed_friction): the law of one grain pair, every kernel
// path against the reference, a uniaxial compression test, and the energy balance of a
// milling run that crushes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/physics/granular_contact.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/run/run_summary.hpp"
#include "kernel_test_support.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

GranularLaw lawOf(double zeta, double mu) {
  GranularLaw law;
  law.stiffness = 1e6;
  const double critical = 2.0 * std::sqrt(law.stiffness * 0.5 * 1e-4);
  law.normalDamping = zeta * critical;
  law.friction = mu;
  law.tangentialDamping = mu > 0 ? 0.25 * critical : 0;
  return law;
}

}  // namespace

TEST(GranularContact, ElasticWithoutDampingOrFriction) {
  const GranularLaw law = lawOf(0, 0);
  const Vec3 d(0.9e-3, 0, 0);
  const GranularForce g = granularForce(d, Vec3(-3, 1, 0), 1e-3, law);
  ASSERT_TRUE(g.touching);
  EXPECT_NEAR(g.onJ.x(), law.stiffness * 0.1e-3, 1e-9);
  EXPECT_EQ(g.onJ.y(), 0);
  EXPECT_EQ(g.power, 0);
  EXPECT_NEAR(g.energy, 0.5 * law.stiffness * 1e-8, 1e-12);
  EXPECT_FALSE(granularForce(Vec3(1.1e-3, 0, 0), Vec3::Zero(), 1e-3, law).touching);
}

TEST(GranularContact, DashpotResistsClosingAndNeverPulls) {
  const GranularLaw law = lawOf(0.5, 0);
  const Vec3 d(0.95e-3, 0, 0);
  const double elastic = law.stiffness * 0.05e-3;
  const GranularForce closing = granularForce(d, Vec3(-1, 0, 0), 1e-3, law);
  EXPECT_GT(closing.onJ.x(), elastic);  // pushes harder while the grains close
  EXPECT_GT(closing.power, 0);
  // Separating fast: the dashpot would pull; the push is clipped at zero instead.
  const GranularForce opening = granularForce(d, Vec3(50, 0, 0), 1e-3, law);
  EXPECT_EQ(opening.onJ.x(), 0);
  EXPECT_GE(opening.power, 0);
}

TEST(GranularContact, FrictionOpposesSlipAndIsBoundedByCoulomb) {
  const GranularLaw law = lawOf(0, 0.4);
  const Vec3 d(0.9e-3, 0, 0);
  const double push = law.stiffness * 0.1e-3;
  const GranularForce fast = granularForce(d, Vec3(0, 100, 0), 1e-3, law);
  EXPECT_NEAR(fast.onJ.y(), -0.4 * push, 1e-9) << "sliding: mu times the normal force";
  EXPECT_NEAR(fast.power, 0.4 * push * 100, 1e-6);
  const GranularForce slow = granularForce(d, Vec3(0, 1e-6, 0), 1e-3, law);
  EXPECT_LT(std::abs(slow.onJ.y()), 0.4 * push) << "near sticking: the viscous branch";
  EXPECT_LT(slow.onJ.y(), 0);
}

// The short-range repulsion, which is all that resists compaction once bonds have yielded or
// broken, gives a medium of grains dx apart the stiffness k / dx. With Silling's k = 15 c V^2
// / delta that stiffness falls as m^-5 at a fixed horizon; with ice.short_range_modulus it is
// the same at every m. Measured as the repulsion's energy per unit volume of a block squeezed
// uniformly to 0.85 of its size (each lattice pair then inside its contact distance).
double squeezedRepulsionPerVolume(double horizonFactor, const std::string& modulus) {
  std::vector<std::string> overrides = {"ice.horizon_factor=" + std::to_string(horizonFactor)};
  if (!modulus.empty()) overrides.push_back("ice.short_range_modulus=" + modulus);
  const auto model = test::modelFromToml(R"(
[ice]
size = [0.008, 0.008, 0.008]
dx = 0.001
youngs_modulus = 5e9
fracture_energy = 2.0
[time]
steps = 1
)",
                                         overrides);
  State state = makeInitialState(*model);
  for (Vec3& p : state.position) p *= 0.85;  // about the block centre, the origin
  computeForces(*model, state);
  return state.shortRangeEnergy /
         (static_cast<double>(model->particleCount()) * model->material.volume);
}

TEST(GranularContact, ShortRangeModulusKeepsTheMediumStiffnessAtAnyM) {
  const double silling4 = squeezedRepulsionPerVolume(4.0, "");
  const double silling72 = squeezedRepulsionPerVolume(7.2, "");
  ASSERT_GT(silling72, 0);
  // Silling's k: the same squeeze stores (7.2 / 4)^5 = 18.9 times less at m = 7.2.
  EXPECT_NEAR(silling4 / silling72, std::pow(7.2 / 4.0, 5), 1e-6 * std::pow(7.2 / 4.0, 5));
  const double modulus4 = squeezedRepulsionPerVolume(4.0, "6.33e7");
  const double modulus72 = squeezedRepulsionPerVolume(7.2, "6.33e7");
  ASSERT_GT(modulus72, 0);
  EXPECT_NEAR(modulus4 / modulus72, 1.0, 1e-9);
  // And the medium is as stiff as asked: k = 6.33e7 Pa x dx.
  const auto small = test::modelFromToml(
      "[ice]\nsize = [0.004, 0.004, 0.004]\ndx = 0.001\nyoungs_modulus = 5e9\n"
      "fracture_energy = 2\nshort_range_modulus = 6.33e7\n[time]\nsteps = 1\n");
  EXPECT_NEAR(pmbShortRangeStiffness(small->material), 6.33e7 * 0.001, 1e-3);
}

// The worst-case bound with the repulsion tends to the bonds' own as the medium softens, and
// its 1/dt^2 excess over it scales with the medium's modulus.
TEST(GranularContact, BoundWithRepulsionFollowsTheMediumStiffness) {
  const std::string block =
      "[ice]\nsize = [0.004, 0.004, 0.004]\ndx = 0.001\nyoungs_modulus = 5e9\n"
      "fracture_energy = 2\n[boundary]\nheld_face = \"+x\"\n[time]\nsteps = 1\n";
  const auto soft = test::modelFromToml(block, {"ice.short_range_modulus=1"});
  const auto stiff = test::modelFromToml(block, {"ice.short_range_modulus=1e9"});
  const auto tenth = test::modelFromToml(block, {"ice.short_range_modulus=1e8"});
  const double bound = stiff->time.stableBound;
  EXPECT_NEAR(stableTimeStepWithRepulsion(*soft), bound, 1e-6 * bound);
  const double excessStiff =
      std::pow(stableTimeStepWithRepulsion(*stiff), -2) - std::pow(bound, -2);
  const double excessTenth =
      std::pow(stableTimeStepWithRepulsion(*tenth), -2) - std::pow(bound, -2);
  EXPECT_GT(excessStiff, 0);
  EXPECT_NEAR(excessTenth / excessStiff, 0.1, 1e-9);
  // The held face's list is the held flags in ascending order.
  std::vector<std::uint32_t> held;
  for (std::uint32_t i = 0; i < stiff->held.size(); ++i) {
    if (stiff->held[i]) held.push_back(i);
  }
  ASSERT_FALSE(held.empty());
  EXPECT_EQ(stiff->heldIndex, held);
}

// Every kernel path yields as the reference (test::expectEveryKernelPathAsReference).
TEST(Crushing, EveryKernelPathYieldsAsTheReference) {
  const auto brittle = test::modelFromToml(test::kBlock);
  // s_y = 1e-3 on this block (E about 3.6e10 Pa from its micromodulus).
  const double strength = 1e-3 * kUniaxialYieldFactor * brittle->material.youngsModulus;
  const auto model =
      test::modelFromToml(test::kBlock, {"ice.compressive_strength=" + std::to_string(strength)});
  ASSERT_TRUE(model->material.crushes());
  ASSERT_NEAR(model->material.yieldStretch, 1e-3, 1e-6);
  State start = makeInitialState(*model);
  ASSERT_EQ(start.plasticSet.size(), model->bonds.size());
  test::deform(*model, start, 2e-3, 7);
  const State reference = test::expectEveryKernelPathAsReference(*model, start, 5e-4);
  EXPECT_GT(reference.ledger.crushing, 0) << "no bond yielded";
  // The yield caps the compressed bonds' stretch: the same deformation stores less energy.
  State plastic = start, elastic = start;
  computeForcesReference(*model, plastic);
  computeForcesReference(*brittle, elastic);
  EXPECT_LT(plastic.elasticEnergy, elastic.elasticEnergy);
}

namespace {

// A 40 x 20 x 20 mm column, held at +x, pushed at -x by a rigid plate moving at 0.02 m/s:
// quasi-static (about 50 wave transits to the failure strain, dynamic stress rho c v = 2 % of
// the strength). The lateral faces are free: a uniaxial stress test.
std::string compressionScene(const std::string& iceLines) {
  return R"(
[ice]
size = [0.04, 0.02, 0.02]
center = [0.02, 0.0, 0.0]
dx = 0.0025
youngs_modulus = 5e9
)" + iceLines +
         R"(
[boundary]
feed_velocity = [0.0, 0.0, 0.0]
held_face = "+x"
feed_whole_block = false
[[body]]
name = "plate"
shape = "box"
size = [0.01, 0.04, 0.04]
center = [-0.003752, 0.0, 0.0]
velocity = [0.02, 0.0, 0.0]
[time]
duration = 7e-3
[output]
load_interval = 2e-5
)";
}

struct CompressionCurve {
  double strainAtPeak = 0;
  double peakStress = 0;    // [Pa]
  double finalStrain = 0;   // the plate's travel into the column / its length
  double maxAfterPeak = 0;  // largest stress once the strain is past twice the peak's
  double minAfterPeak = 0;  // smallest stress then
  double largestSet = 0;    // |s_p| of the most compressed bond at the end
  std::size_t brokenBonds = 0;
};

CompressionCurve compress(const std::string& iceLines) {
  const auto model = test::modelFromToml(compressionScene(iceLines));
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  const double area = 0.02 * 0.02, length = 0.04;
  // The plate's face reaches the first particles (x = dx/2) after gap / v.
  const double gap = 0.00125 - (-0.003752 + 0.005), speed = 0.02;
  CompressionCurve c;
  for (const LoadSample& s : state.loads.history()) {
    const double stress = -s.bodies[0].total.force.x() / area;
    const double strain = std::max(0.0, (s.time_s - gap / speed) * speed / length);
    if (stress > c.peakStress) {
      c.peakStress = stress;
      c.strainAtPeak = strain;
    }
    c.finalStrain = strain;
  }
  for (const LoadSample& s : state.loads.history()) {
    const double strain = std::max(0.0, (s.time_s - gap / speed) * speed / length);
    if (strain > 2 * c.strainAtPeak) {
      const double stress = -s.bodies[0].total.force.x() / area;
      c.maxAfterPeak = std::max(c.maxAfterPeak, stress);
      c.minAfterPeak = c.minAfterPeak > 0 ? std::min(c.minAfterPeak, stress) : stress;
    }
  }
  for (double set : state.plasticSet) c.largestSet = std::max(c.largestSet, -set);
  c.brokenBonds = state.brokenBonds;
  return c;
}

}  // namespace

// Uniaxial compression, the compressive law on its own: with a tensile strength high enough
// that the free lateral faces do not split the column first (G0 = 2000 J/m^2), the column
// reaches the scene's compressive strength within 10 % and then flows at it (the stress
// stays within 10 % of sigma_c above and 15 % below while the plate goes on three times as far)
// instead of loading on elastically as the elastic-brittle column does. With ice's own G0 = 2 J/m^2
// the column splits in tension below sigma_c (reported, not asserted: that is bond-based PD's
// uniaxial compressive strength, 4 E s0 in theory, lower at the loaded face).
TEST(Crushing, UniaxialCompressionReachesTheStrengthThenCrushes) {
  const double strength = 2e6;
  const CompressionCurve crushing =
      compress("fracture_energy = 2000.0\ncompressive_strength = 2e6\n");
  std::printf(
      "crushing: peak %.3f MPa at strain %.2e; after 2x that strain at most %.3f MPa; "
      "final strain %.2e; plastic set of the most compressed bond %.2e\n",
      crushing.peakStress / 1e6, crushing.strainAtPeak, crushing.maxAfterPeak / 1e6,
      crushing.finalStrain, crushing.largestSet);
  EXPECT_NEAR(crushing.peakStress, strength, 0.1 * strength);
  EXPECT_GT(crushing.finalStrain, 3 * crushing.strainAtPeak) << "the stroke went past failure";
  EXPECT_LT(crushing.maxAfterPeak, 1.1 * strength) << "crushed ice carried more than sigma_c";
  // The flow stress ripples as the plate meets the column's particle layers: its minimum has
  // measured 0.898 and 0.90 sigma_c for the same model summed in two particle orders. A column
  // that sprang back or stopped flowing would fall far below 0.85.
  EXPECT_GT(crushing.minAfterPeak, 0.85 * strength) << "the column stopped flowing at sigma_c";
  EXPECT_GT(crushing.largestSet, crushing.strainAtPeak) << "no permanent set: it would spring back";

  const CompressionCurve brittle = compress("fracture_energy = 2000.0\n");
  std::printf("elastic-brittle: peak %.3f MPa at strain %.2e\n", brittle.peakStress / 1e6,
              brittle.finalStrain);
  EXPECT_GT(brittle.peakStress, 2 * strength) << "without crushing the column kept loading";

  const CompressionCurve ice = compress("fracture_energy = 2.0\ncompressive_strength = 2e6\n");
  std::printf(
      "with G0 = 2 J/m^2: peak %.3f MPa at strain %.2e (split in tension), %zu bonds "
      "broken\n",
      ice.peakStress / 1e6, ice.strainAtPeak, ice.brokenBonds);
}

// A milling run that crushes, with the crushed ice damped and frictional: the bodies' and
// supports' work equals what the ice gained plus what it dissipated within 5 %, and the work
// from the load history (what a user integrates from loads.csv) equals the ledger's.
TEST(Crushing, EnergyBalanceOfAMillingRunCloses) {
  const auto model = test::modelFromToml(test::miniMillingScene(
      "compressive_strength = 5e6\ncrushed_damping_ratio = 0.5\ncrushed_friction = 0.3\n"));
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  const EnergyBalance b = energyBalance(state, energy(*model, state));
  std::printf(
      "input %.4g J (impulses %.4g, placement %.4g, supports %.4g), gained %.4g J, "
      "dissipated %.4g J (fracture %.3g, contact %.3g, layers %.3g, granular %.3g, yield %.3g); "
      "residual %.2f %%\n",
      b.input, state.ledger.bodyWork, state.ledger.placementWork, state.ledger.supportWork,
      b.gained, b.dissipated, state.ledger.fracture, state.ledger.contactLoss,
      state.ledger.layerLoss, state.ledger.granularLoss, state.ledger.crushing,
      100 * b.relativeResidual);
  ASSERT_GT(state.contactEvents, 0u);
  ASSERT_GT(state.ledger.crushing, 0) << "no bond yielded";
  EXPECT_LT(b.relativeResidual, 0.05);
  EXPECT_NEAR(bodyWorkFromLoads(*model, state), state.ledger.bodyWork,
              1e-3 * std::abs(state.ledger.bodyWork));
}
