// Absorbing faces of the block (boundary.absorbing_faces): a graded layer inside each named
// face damps velocities toward the rigid motion, so that a stress wave leaves the block there
// as it would leave into a larger floe, instead of reflecting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/errors.hpp"
#include "core/ice/boundary.hpp"
#include "core/physics/integrator.hpp"
#include "core/physics/pmb_forces.hpp"
#include "test_support.hpp"

using namespace propice;

// The layer lies only inside the named faces, rises toward them to the graded layer's peak
// rate on the outermost particles, and leaves the held face alone.
TEST(AbsorbingFaces, LayerLiesInsideTheNamedFacesOnly) {
  const auto model = test::modelFromToml(
      test::miniMillingScene(""),
      {"ice.size=[0.06, 0.12, 0.06]", "ice.center=[0.036, 0.0, 0.16]",
       "boundary.absorbing_faces=[\"+y\", \"+z\"]", "boundary.absorbing_horizons=2"});
  ASSERT_EQ(model->absorbRate.size(), model->particleCount());
  const double horizon = model->material.horizon, thickness = 2 * horizon;
  double yMax = -1e9, zMax = -1e9;
  for (const Vec3& p : model->reference) {
    yMax = std::max(yMax, p.y());
    zMax = std::max(zMax, p.z());
  }
  const float peak = static_cast<float>(gradedLayerPeakRate(model->scene.ice, thickness, 0.01));
  float largest = 0;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    const Vec3& p = model->reference[i];
    const float rate = model->absorbRate[i];
    largest = std::max(largest, rate);
    const bool inLayer = yMax - p.y() < thickness - 1e-9 || zMax - p.z() < thickness - 1e-9;
    if (model->held[i] || !inLayer) {
      EXPECT_EQ(rate, 0.0f) << "particle " << i;
    } else {
      EXPECT_GT(rate, 0.0f) << "particle " << i;
    }
    // The -y and -z faces are not named: nothing there unless the +y/+z layers reach it.
  }
  EXPECT_FLOAT_EQ(largest, peak);

  // Deeper into the +y layer (away from +z and the held face), the rate only rises.
  std::vector<std::pair<double, float>> row;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    const Vec3& p = model->reference[i];
    if (std::abs(p.x() - model->reference[0].x()) < 1e-9 && zMax - p.z() > thickness + 1e-9 &&
        !model->held[i]) {
      row.push_back({p.y(), model->absorbRate[i]});
    }
  }
  std::sort(row.begin(), row.end());
  ASSERT_GT(row.size(), 4u);
  for (std::size_t k = 1; k < row.size(); ++k) EXPECT_GE(row[k].second, row[k - 1].second);
  EXPECT_EQ(row.front().second, 0.0f);
  EXPECT_GT(row.back().second, 0.5f * peak);

  // Without the key, no layer at all.
  EXPECT_TRUE(test::modelFromToml(test::miniMillingScene(""))->absorbRate.empty());
}

TEST(AbsorbingFaces, BadFacesAreRefusedByName) {
  const auto build = [](const std::string& faces) {
    return test::modelFromToml(test::miniMillingScene(""), {"boundary.absorbing_faces=" + faces});
  };
  EXPECT_THROW(build("[\"+w\"]"), InputError);
  EXPECT_THROW(build("[\"+y\", \"+y\"]"), InputError);
  EXPECT_THROW(build("[\"+x\"]"), InputError);  // the held face
  EXPECT_THROW(build("\"+y\""), InputError);    // not an array
  try {
    build("[\"+x\"]");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary.absorbing_faces"), std::string::npos);
  }
}

// absorbing_thickness fixes the layer in metres: the same particles at two spacings' worth of
// horizons, where absorbing_horizons would scale it with dx. Given with absorbing_horizons, it
// is refused by name.
TEST(AbsorbingFaces, ThicknessInMetresHoldsAcrossSpacings) {
  const auto layerDepth = [](const std::string& dx, const std::string& layer) {
    const auto model = test::modelFromToml(
        test::miniMillingScene(""), {"ice.size=[0.06, 0.12, 0.06]", "ice.center=[0.036, 0.0, 0.16]",
                                     "ice.dx=" + dx, "boundary.absorbing_faces=[\"+y\"]", layer});
    double yMax = -1e9, deepest = 0;
    for (const Vec3& p : model->reference) yMax = std::max(yMax, p.y());
    for (std::size_t i = 0; i < model->particleCount(); ++i) {
      if (model->absorbRate[i] > 0) deepest = std::max(deepest, yMax - model->reference[i].y());
    }
    return deepest;  // the innermost damped particle's depth below the +y face
  };
  const double coarse = layerDepth("0.005", "boundary.absorbing_thickness=0.02");
  const double fine = layerDepth("0.0025", "boundary.absorbing_thickness=0.02");
  EXPECT_LT(coarse, 0.02);
  EXPECT_GT(coarse, 0.02 - 0.005 - 1e-9);
  EXPECT_LT(fine, 0.02);
  EXPECT_GT(fine, 0.02 - 0.0025 - 1e-9);
  // In horizons, the layer halves with dx.
  const double coarseHorizons = layerDepth("0.005", "boundary.absorbing_horizons=1");
  const double fineHorizons = layerDepth("0.0025", "boundary.absorbing_horizons=1");
  EXPECT_LT(fineHorizons, 0.6 * coarseHorizons);
  try {
    test::modelFromToml(test::miniMillingScene(""),
                        {"boundary.absorbing_faces=[\"+y\"]", "boundary.absorbing_horizons=2",
                         "boundary.absorbing_thickness=0.02"});
    ADD_FAILURE() << "both keys accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary.absorbing_thickness"), std::string::npos);
  }
}

namespace {
// A Gaussian velocity pulse from the middle of an elastic bar: its two halves run to the end
// faces and, if those reflect, back through the bar. Returns the energy left in the bar after
// 120 us (the pulse's front has crossed the bar's half-length ~5 times), as a fraction of the
// energy at t = 0.
double energyLeftAfterTheEnds(const std::string& faces) {
  const auto model = test::modelFromToml(R"(
[ice]
size = [0.12, 0.006, 0.006]
dx = 0.001
youngs_modulus = 5e9
critical_stretch = 1.0
short_range = false
[initial_pulse]
amplitude = 0.01
center = 0.0
width = 0.005
[time]
duration = 1.2e-4
)",
                                         {"boundary.absorbing_faces=" + faces});
  State state = makeInitialState(*model);
  const double initial = energy(*model, state).total();
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  return energy(*model, state).total() / initial;
}
}  // namespace

// The bar's ends: free, they keep the pulse's energy in the bar; absorbing (the default 3
// horizons), they let it out. Measured: 7.6 % left at 120 us, 21 % at 80 us: the dispersive
// tail of the pulse in a 6 mm bar arrives late, and a layer of 10 horizons leaves 2.6 %.
TEST(AbsorbingFaces, PulseLeavesThroughAbsorbingEnds) {
  const double free = energyLeftAfterTheEnds("[]");
  const double absorbing = energyLeftAfterTheEnds("[\"+x\", \"-x\"]");
  EXPECT_GT(free, 0.99);
  EXPECT_LT(absorbing, 0.1);
}

// The auto domain names the block faces it cuts away; the free ones among them reflect in
// the full block but not in the auto domain, unless the block declares them absorbing.
TEST(AbsorbingFaces, AutoDomainNamesTheFreeFacesItCutsAway) {
  const std::vector<std::string> large = {"ice.size=[0.1, 0.4, 0.1]",
                                          "ice.center=[0.056, 0.0, 0.18]", "ice.extent=auto"};
  const auto cut = test::modelFromToml(test::miniMillingScene(""), large);
  const auto has = [](const std::vector<std::string>& v, const std::string& f) {
    return std::find(v.begin(), v.end(), f) != v.end();
  };
  for (const char* face : {"+y", "-y", "+z"}) {
    EXPECT_TRUE(has(cut->removedFaces, face)) << face;
    EXPECT_TRUE(has(removedReflectingFaces(*cut), face)) << face;
  }
  // The blades cut the lower face and enter through the front: both are kept.
  EXPECT_FALSE(has(cut->removedFaces, "-z"));
  EXPECT_FALSE(has(cut->removedFaces, "-x"));
  // The held face (+x) does not reflect a wave as a free face would, whether kept or not.
  EXPECT_FALSE(has(removedReflectingFaces(*cut), "+x"));

  std::vector<std::string> absorbing = large;
  absorbing.push_back("boundary.absorbing_faces=[\"+y\", \"-y\", \"+z\"]");
  const auto open = test::modelFromToml(test::miniMillingScene(""), absorbing);
  EXPECT_TRUE(removedReflectingFaces(*open).empty());
  // The whole block has no removed faces.
  EXPECT_TRUE(test::modelFromToml(test::miniMillingScene(""))->removedFaces.empty());
}
