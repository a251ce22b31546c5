// Scene files: strict keys, clear errors for malformed or physically invalid input.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/base/errors.hpp"
#include "core/base/simd_target.hpp"
#include "core/bodies/propeller.hpp"
#include "kernel_test_support.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {
const std::string kValid = R"(
name = "tiny"
[ice]
size = [0.004, 0.004, 0.004]
dx = 0.001
youngs_modulus = 5e9
fracture_energy = 10
[time]
steps = 2
)";

std::string errorOf(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  try {
    test::modelFromToml(toml, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, ValidSceneLoads) {
  const auto model = test::modelFromToml(kValid);
  EXPECT_EQ(model->scene.name, "tiny");
  EXPECT_EQ(model->particleCount(), 64u);
}

TEST(Scene, MalformedTomlNamesTheLine) {
  const std::string e = errorOf("name = \"x\"\n[ice\nsize = 1\n");
  EXPECT_NE(e.find("inline.toml:2"), std::string::npos) << e;
}

TEST(Scene, UnknownKeyIsNamedWithTheAllowedOnes) {
  std::string toml = kValid;
  toml.replace(toml.find("dx ="), 2, "ddx = 0.001\ndx");
  const std::string e = errorOf(toml);
  EXPECT_NE(e.find("ice.ddx"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("youngs_modulus"), std::string::npos) << e;
}

TEST(Scene, PhysicallyInvalidValuesSayWhy) {
  EXPECT_NE(errorOf(kValid, {"ice.youngs_modulus=-1"}).find("ice.youngs_modulus"),
            std::string::npos);
  EXPECT_NE(errorOf(kValid, {"ice.dx=0.01"}).find("larger than the block"), std::string::npos);
  EXPECT_NE(errorOf(kValid, {"ice.horizon_factor=0.5"}).find("horizon_factor"), std::string::npos);
  EXPECT_NE(errorOf(kValid, {"time.dt=1"}).find("above the stable bound"), std::string::npos);
  EXPECT_NE(errorOf(kValid, {"output.camera=\"top\""}).find("allowed"), std::string::npos);
}

TEST(Scene, RenderCullingIsOnUnlessTheSceneTurnsItOff) {
  EXPECT_TRUE(test::modelFromToml(kValid)->scene.output.renderCulling);
  EXPECT_FALSE(
      test::modelFromToml(kValid, {"output.render_culling=false"})->scene.output.renderCulling);
  EXPECT_NE(errorOf(kValid, {"output.render_culling=3"}).find("output.render_culling"),
            std::string::npos);
}

TEST(Scene, UnstableDtIsAllowedOnlyWhenAsked) {
  const auto model = test::modelFromToml(kValid, {"time.dt=1e-5", "time.allow_unstable_dt=true"});
  EXPECT_GT(model->time.dt, model->time.stableBound);
}

TEST(Scene, BodyOverlappingTheIceIsRefused) {
  const std::string toml = kValid + R"(
[[body]]
shape = "sphere"
radius = 0.003
)";
  const std::string e = errorOf(toml);
  EXPECT_NE(e.find("overlaps the ice"), std::string::npos) << e;
  EXPECT_NE(e.find("body.0"), std::string::npos) << e;
}

TEST(Scene, OverridesReachNestedAndBodyKeys) {
  const std::string toml = kValid + R"(
[[body]]
shape = "sphere"
radius = 0.001
center = [0.01, 0, 0]
)";
  const auto model = test::modelFromToml(toml, {"body.0.radius=0.002", "ice.dx=0.002"});
  EXPECT_DOUBLE_EQ(model->scene.bodies[0].radius, 0.002);
  EXPECT_EQ(model->particleCount(), 8u);
}

// Inputs that once ended in something other than a result or an InputError, found by the
// fuzz target (tests/fuzz) or while writing it (docs/reliability.md lists them).
const std::string kPropeller = kValid + R"(
[[body]]
shape = "propeller"
geometry = "../assets/propellers/ice_class_4blade.toml"
center = [0.5, 0, 0]
)";

TEST(Scene, BodyIndexOfTwentyDigitsIsPastTheEntries) {
  // std::stoul threw std::out_of_range, which no caller catches.
  const std::string e = errorOf(kPropeller, {"body.99999999999999999999.rotation_rate=1"});
  EXPECT_NE(e.find("--set body.99999999999999999999.rotation_rate"), std::string::npos) << e;
  EXPECT_NE(e.find("past the 1 [[body]] entries"), std::string::npos) << e;
}

TEST(Scene, AnArrayOfHugeNumbersIsRefusedAtTheKey) {
  // A block centred 8.9e84 m up passed the reader, and the bond search's cell list turned
  // the coordinate into an integer that overflowed (UBSan, found by the fuzz target).
  const std::string e = errorOf(kValid, {"ice.center=[0.0, 0.0, 8.9e84]"});
  EXPECT_NE(e.find("ice.center"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 1e6"), std::string::npos) << e;
  EXPECT_NE(errorOf(kPropeller, {"body.0.velocity=[-2e6, 0, 0]"}).find("body.0.velocity"),
            std::string::npos);
}

TEST(Scene, TwoChordwisePanelsAreRefusedAtTheKey) {
  // The scene allowed 2; the mesh needs 3 and said so without naming the file or the key.
  const std::string e = errorOf(kPropeller, {"body.0.chordwise_panels=2"});
  EXPECT_NE(e.find("body.0.chordwise_panels"), std::string::npos) << e;
}

TEST(Scene, GeometryThatIsADeviceIsRefused) {
  // geometry = "/dev/zero" passed the existence check and was then read without end.
  const std::string e = errorOf(kPropeller, {"body.0.geometry=\"/dev/zero\""});
  EXPECT_NE(e.find("body.0.geometry"), std::string::npos) << e;
  EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
  EXPECT_THROW(loadPropellerGeometry("/dev/zero"), InputError);
}

TEST(Scene, ShippedScenesLoad) {
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(PROPICE_SOURCE_DIR) + "/assets/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(buildModel(loadScene(entry.path().string())));
  }
}

// The stepping-thread choice: an explicit request wins, then OMP_NUM_THREADS, then one thread
// per kBondsPerThread bonds (a small model steps on one thread).
TEST(Model, SteppingThreadsFollowRequestEnvironmentAndSize) {
  const auto model = test::modelFromToml(kValid);
  ASSERT_LT(model->bonds.size(), kBondsPerThread);
  const char* saved = std::getenv("OMP_NUM_THREADS");
  const std::string keep = saved ? saved : "";
  unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(steppingThreads(*model), 1);
  EXPECT_EQ(steppingThreads(*model, 3), 3);
  setenv("OMP_NUM_THREADS", "2", 1);
  EXPECT_EQ(steppingThreads(*model), omp_get_max_threads());
  if (saved) {
    setenv("OMP_NUM_THREADS", keep.c_str(), 1);
  } else {
    unsetenv("OMP_NUM_THREADS");
  }
}

// The scene's simd key: a name that is not an instruction set is refused when read; one this
// CPU or build does not run is refused when the model is built, naming the ones it runs.
TEST(Scene, SimdKeyIsCheckedAndResolved) {
  EXPECT_THROW(parseScene(test::kBlock, "block.toml", {"simd=\"avx9\""}), InputError);
  const Scene best = parseScene(test::kBlock, "block.toml", {"simd=\"best\""});
  EXPECT_EQ(best.simd, "best");
  const std::vector<SimdTarget> runnable = runnableSimdTargets();
  ASSERT_FALSE(runnable.empty());
  EXPECT_EQ(runnable.back(), SimdTarget::Scalar);
  std::printf("runnable SIMD targets: %s\n", runnableSimdTargetList().c_str());
  EXPECT_EQ(resolveSimdTarget("scalar", "block.toml: simd"), SimdTarget::Scalar);
  for (const std::string& name : simdTargetNames()) {
    if (name == "best") continue;
    bool runs = false;
    for (SimdTarget t : runnable) runs |= name == simdTargetName(t);
    if (runs) {
      EXPECT_STREQ(simdTargetName(resolveSimdTarget(name, "block.toml: simd")), name.c_str());
      continue;
    }
    try {
      resolveSimdTarget(name, "block.toml: simd");
      ADD_FAILURE() << name << " is not runnable here and was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("it runs: " + runnableSimdTargetList()),
                std::string::npos)
          << e.what();
    }
  }
}
