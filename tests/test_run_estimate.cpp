// The run estimate: counts and time step equal to the built model's, memory above what the
// model and state hold, and refusals that name the key to change.
#include <gtest/gtest.h>

#include <string>

#include "core/base/errors.hpp"
#include "core/model/state.hpp"
#include "core/run/run_estimate.hpp"
#include "probe_test_support.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

Scene sceneOf(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  return parseScene(toml, std::string(PROPICE_SOURCE_DIR) + "/tests/inline.toml", overrides);
}

const std::string kPlate = R"(
[ice]
size = [0.012, 0.009, 0.005]
dx = 0.001
youngs_modulus = 5e9
fracture_energy = 3
[time]
steps = 3
)";

template <class Vector>
double heldBytes(const Vector& v) {
  return static_cast<double>(v.capacity() * sizeof(typename Vector::value_type));
}

// What the model's and state's per-particle and per-bond arrays hold after a few steps.
double modelAndStateBytes(const Model& model, const State& s) {
  const BondList& b = model.bonds;
  return heldBytes(model.reference) + heldBytes(model.held) + heldBytes(model.absorbRate) +
         heldBytes(model.absorbHalfStepDecay) + heldBytes(b.offset) + heldBytes(b.partner) +
         heldBytes(b.lengthClass) + heldBytes(b.family) + heldBytes(s.position) +
         heldBytes(s.velocity) + heldBytes(s.force) + heldBytes(s.broken) +
         heldBytes(s.brokenCount) + heldBytes(s.stretchLimit) + heldBytes(s.plasticSet) +
         heldBytes(s.layerDetached) + heldBytes(s.work.previousPosition) +
         heldBytes(s.work.damaged);
}

void expectEstimateMatchesModel(const std::string& toml, const std::vector<std::string>& overrides,
                                double countTolerance, bool interiorExists = false) {
  const Scene scene = sceneOf(toml, overrides);
  const RunEstimate e = estimateRun(scene, 1);
  const auto model = buildModel(scene);
  EXPECT_NEAR(e.particles, static_cast<double>(model->particleCount()),
              countTolerance * model->particleCount());
  EXPECT_NEAR(e.bonds, static_cast<double>(model->bonds.size()),
              countTolerance * model->bonds.size());
  // The bound of an interior particle: the model's where it has one, a little below it on a
  // block too thin for any (a step count that errs long).
  if (interiorExists) {
    EXPECT_NEAR(e.dt_s, model->time.dt, 1e-12 * model->time.dt);
    EXPECT_EQ(e.steps, static_cast<double>(model->time.steps));
  } else {
    EXPECT_LE(e.dt_s, model->time.dt);
    EXPECT_GT(e.dt_s, 0.9 * model->time.dt);
    EXPECT_GE(e.steps, static_cast<double>(model->time.steps));
  }
  State state = makeInitialState(*model);
  for (int k = 0; k < 3; ++k) step(*model, state);
  EXPECT_GT(e.memoryBytes, modelAndStateBytes(*model, state));
}

// refuseUnfitRun's message, or "" when it lets the run start.
std::string refusal(const Scene& scene, const RunEstimate& e, double available, bool force) {
  try {
    refuseUnfitRun(scene, e, available, force);
  } catch (const InputError& err) {
    return err.what();
  }
  return "";
}

}  // namespace

TEST(RunEstimate, BoxCountsAndStepAreTheModels) {
  expectEstimateMatchesModel(kPlate, {}, 0);
  expectEstimateMatchesModel(kPlate, {"ice.lattice=\"origin\"", "ice.horizon_factor=4.1"}, 0);
  expectEstimateMatchesModel(kPlate, {"ice.partial_volume=\"lammps\"", "precision=\"float\""}, 0);
}

TEST(RunEstimate, StepOfABlockWithAnInteriorIsTheModels) {
  expectEstimateMatchesModel(kPlate, {"ice.size=[0.008, 0.008, 0.008]"}, 0, true);
}

TEST(RunEstimate, CylinderCountsWithinAFewPercent) {
  expectEstimateMatchesModel(kPlate, {"ice.shape=\"cylinder\"", "ice.size=[0.02, 0.02, 0.006]"},
                             0.15);
}

TEST(RunEstimate, MillingSceneCountsAreTheModels) {
  expectEstimateMatchesModel(test::miniMillingScene("compressive_strength = 5e6"), {}, 0);
}

TEST(RunEstimate, MemoryGrowsAsOneOverDxCubed) {
  const RunEstimate coarse = estimateRun(sceneOf(kPlate, {"ice.size=[0.2, 0.2, 0.2]"}), 1);
  const RunEstimate fine =
      estimateRun(sceneOf(kPlate, {"ice.size=[0.2, 0.2, 0.2]", "ice.dx=0.0005"}), 1);
  EXPECT_NEAR(fine.particles / coarse.particles, 8, 1e-9);
  EXPECT_NEAR(fine.memoryBytes / coarse.memoryBytes, 8, 0.3);
}

TEST(RunEstimate, RefusesWhatCannotFitNamingTheKey) {
  const Scene huge = sceneOf(kPlate, {"ice.size=[1, 1, 1]", "ice.dx=0.002"});
  const RunEstimate e = estimateRun(huge, 1);
  ASSERT_GT(e.memoryBytes, 1e9);
  const std::string m = refusal(huge, e, 1e9, false);
  EXPECT_NE(m.find("ice.dx"), std::string::npos) << m;
  EXPECT_NE(m.find("1.0 GB are available"), std::string::npos) << m;
  EXPECT_NE(m.find("--force"), std::string::npos) << m;
  EXPECT_EQ(refusal(huge, e, 1e9, true), "");
  EXPECT_EQ(refusal(huge, e, 2 * e.memoryBytes, false), "");
}

TEST(RunEstimate, RefusesMoreParticlesThanAModelHoldsEvenWithForce) {
  const Scene scene = sceneOf(kPlate, {"ice.size=[0.1, 0.18, 0.04]", "ice.dx=1e-5"});
  const RunEstimate e = estimateRun(scene, 1);
  EXPECT_GT(e.particles, 7e11);
  EXPECT_NE(refusal(scene, e, 1e20, true).find("more than a model can hold"), std::string::npos);
}

// A body's mesh is counted before it is built: a cylinder of radius 1e-9 m and length 1 m at
// near-square panels would need some 4e9 of them (its int panel counts overflowed), and a
// sphere at resolution 512 on a tiny block took 54 MB that the estimate did not count.
TEST(RunEstimate, CountsTheBodiesAndRefusesAMeshOfBillionsOfPanels) {
  const std::string body =
      "body = [{shape = \"sphere\", radius = 0.01, center = [0.1, 0, 0], resolution = 512}]\n" +
      kPlate;
  const RunEstimate sphere = estimateRun(sceneOf(body), 1);
  EXPECT_EQ(sphere.bodyPanels, 512.0 * 256);
  EXPECT_GT(sphere.bodyBytes, 50e6);
  EXPECT_GT(sphere.memoryBytes, kProcessBaseBytes + sphere.bodyBytes);
  const Scene thin = sceneOf(body, {"body.0.shape=\"cylinder\"", "body.0.radius=1e-9",
                                    "body.0.length=1", "body.0.resolution=24"});
  const RunEstimate e = estimateRun(thin, 1);
  EXPECT_GT(e.largestBodyPanels, kMaxBodyPanels);
  const std::string m = refusal(thin, e, 1e20, true);
  EXPECT_NE(m.find("body.0"), std::string::npos) << m;
  EXPECT_NE(m.find("more than a body can hold"), std::string::npos) << m;
}

TEST(RunEstimate, RefusesARunOfYearsNamingTheStepCount) {
  const Scene scene = sceneOf(kPlate, {"time.steps=1000000000000"});
  const ProbeFigures probe = test::fakeProbeFigures(1e-8, 2e-8, 1e-4, 3e-4);
  const RunEstimate e = estimateRun(scene, 1, &probe);
  EXPECT_GT(e.expectedWallTime_s, kLongestRunWithoutForce_s);
  const std::string m = refusal(scene, e, 1e20, false);
  EXPECT_NE(m.find("time.steps"), std::string::npos) << m;
  EXPECT_NE(m.find("years"), std::string::npos) << m;
  EXPECT_EQ(refusal(scene, e, 1e20, true), "");
}
