// Crushing at the panels (a body's crushing_pressure): a plate driven into a column faster
// than the column can be pushed crushes it at the crushing pressure over its face, at any dx,
// at a crushing energy of that pressure per unit volume, with the energy balance closed; the
// particles crushed through lose their bonds; the scene refuses what the law cannot do.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/base/errors.hpp"
#include "core/physics/integrator.hpp"
#include "core/run/run_summary.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

// A 40 x 20 x 20 mm column held at +x, its lateral faces free, met at -x by a 40 x 40 mm plate
// at 10 m/s: the elastic wave that would push the column at the plate's speed carries
// rho c v = 21 MPa, ten times the crushing pressure, so the plate crushes the column's end.
// The ice is elastic in compression and strong in tension (G0 = 2000 J/m^2), so that what the
// plate's face carries is the contact's doing, not the column's failure.
std::string plateScene(double dx, const std::string& bodyLines) {
  // The plate's face starts a tenth of dx before the column's first layer (x = dx/2).
  const double face = 0.4 * dx;
  return "[ice]\nsize = [0.04, 0.02, 0.02]\ncenter = [0.02, 0.0, 0.0]\ndx = " + std::to_string(dx) +
         "\nyoungs_modulus = 5e9\nfracture_energy = 2000.0\n"
         "[boundary]\nfeed_velocity = [0.0, 0.0, 0.0]\nheld_face = \"+x\"\n"
         "feed_whole_block = false\n"
         "[[body]]\nname = \"plate\"\nshape = \"box\"\nsize = [0.01, 0.04, 0.04]\n"
         "center = [" +
         std::to_string(face - 0.005) + ", 0.0, 0.0]\nvelocity = [10.0, 0.0, 0.0]\n" + bodyLines +
         "[time]\nduration = 6e-4\n[output]\nload_interval = 1e-5\n";
}

struct PlateRun {
  double meanForce = 0;      // |Fx| on the plate over the second half of the run [N]
  double peakForce = 0;      // largest |Fx| on the plate [N]
  double crushedVolume = 0;  // particles crushed through x dx^3 [m^3]
  double panelCrushing = 0;  // the ledger's crushing at the panels [J]
  double residual = 0;       // the energy balance's relative residual
  std::size_t crushed = 0;   // particles crushed through
  std::size_t bondless = 0;  // particles with every bond broken
  double largestDepth = 0;   // deepest particle below the plate's face at the end [m]
  double dx = 0;
};

PlateRun pushPlate(double dx, const std::string& bodyLines) {
  const auto model = test::modelFromToml(plateScene(dx, bodyLines));
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  PlateRun out;
  out.dx = dx;
  double sum = 0;
  int samples = 0;
  for (const LoadSample& s : state.loads.history()) {
    out.peakForce = std::max(out.peakForce, -s.bodies[0].total.force.x());
    if (s.time_s < 0.5 * state.time) continue;
    sum += -s.bodies[0].total.force.x();
    ++samples;
  }
  out.meanForce = samples > 0 ? sum / samples : 0;
  out.crushed = state.crushedThrough;
  out.crushedVolume = static_cast<double>(state.crushedThrough) * dx * dx * dx;
  out.panelCrushing = state.ledger.panelCrushing;
  out.residual = energyBalance(state, energy(*model, state)).relativeResidual;
  const double faceNow = 0.4 * dx + 10.0 * state.time;
  for (std::size_t i = 0; i < model->particleCount(); ++i) {
    if (model->bonds.family[i] > 0 && state.brokenCount[i] == model->bonds.family[i]) {
      ++out.bondless;
    }
    out.largestDepth = std::max(out.largestDepth, faceNow - state.position[i].x());
  }
  return out;
}

}  // namespace

TEST(PanelCrushing, PlateCrushesAtItsPressureWhateverDx) {
  const double pressure = 2e6, area = 0.02 * 0.02;
  const std::string crushing = "crushing_pressure = 2e6\n";
  const PlateRun coarse = pushPlate(0.0025, crushing);
  const PlateRun fine = pushPlate(0.00125, crushing);
  const PlateRun exchange = pushPlate(0.0025, "");
  for (const PlateRun* r : {&coarse, &fine}) {
    std::printf(
        "crushing plate: mean force %.1f N (p_c A = %.1f N), %zu particles crushed through "
        "(%zu without bonds), crushing %.4g J over %.4g m^3 = %.3g MPa, residual %.2f %%\n",
        r->meanForce, pressure * area, r->crushed, r->bondless, r->panelCrushing, r->crushedVolume,
        r->panelCrushing / r->crushedVolume / 1e6, 100 * r->residual);
    EXPECT_NEAR(r->meanForce, pressure * area, 0.1 * pressure * area);
    ASSERT_GT(r->crushed, 0u) << "the plate crushed nothing";
    // Each particle crushed through costs about p_c dx^3; those in the layer still in contact
    // at the end have paid part of theirs, so the ratio lies a little above p_c.
    EXPECT_NEAR(r->panelCrushing / r->crushedVolume, pressure, 0.25 * pressure);
    EXPECT_GE(r->bondless, r->crushed) << "a particle crushed through kept bonds";
    EXPECT_LT(r->residual, 1e-3);
    // At first contact the plate meets the column's whole end at once, and still carries p_c.
    EXPECT_LT(r->peakForce, 1.2 * pressure * area);
    // The particles crushed through are left inside the plate, more than dx behind its face.
    EXPECT_GT(r->largestDepth, r->dx);
  }
  // The two spacings carry the same force: the contact's pressure does not depend on dx.
  EXPECT_NEAR(fine.meanForce, coarse.meanForce, 0.1 * coarse.meanForce);
  // The momentum-exchange contact on the same column stops the particles it meets: its first
  // contact drives the 21 MPa wave into the column (some 8 kN over its end), which then
  // shatters under the reflections.
  std::printf("momentum-exchange plate: peak force %.1f N, mean in the second half %.1f N\n",
              exchange.peakForce, exchange.meanForce);
  EXPECT_GT(exchange.peakForce, 5 * pressure * area);
  EXPECT_EQ(exchange.crushed, 0u);
}

TEST(PanelCrushing, SceneRefusesWhatTheLawCannotDo) {
  const std::string base = plateScene(0.0025, "");
  const auto message = [&](const std::vector<std::string>& overrides) -> std::string {
    try {
      test::modelFromToml(base, overrides);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({"body.0.crushing_pressure=0"}).find("crushing_pressure"), std::string::npos);
  EXPECT_NE(message({"body.0.crushing_pressure=-1e6"}).find("crushing_pressure"),
            std::string::npos);
  const std::string endOfStep =
      message({"body.0.crushing_pressure=2e6", "body.0.contact=\"end_of_step\""});
  EXPECT_NE(endOfStep.find("continuous"), std::string::npos) << endOfStep;
  const std::string softening =
      message({"body.0.crushing_pressure=2e6", "ice.bond_law=\"softening\""});
  EXPECT_NE(softening.find("softening"), std::string::npos) << softening;
  EXPECT_EQ(message({"body.0.crushing_pressure=2e6"}), "");
}

TEST(PanelCrushing, OutputsNameTheContactLaw) {
  const auto crushing = test::modelFromToml(plateScene(0.0025, "crushing_pressure = 2e6\n"));
  const nlohmann::json a = modelFigures(*crushing, 1, nlohmann::json::object());
  EXPECT_EQ(a["bodies"][0]["contact"], "crushing at the panels");
  EXPECT_EQ(a["bodies"][0]["crushing_pressure_Pa"], 2e6);
  const auto exchange = test::modelFromToml(plateScene(0.0025, ""));
  const nlohmann::json b = modelFigures(*exchange, 1, nlohmann::json::object());
  EXPECT_EQ(b["bodies"][0]["contact"], "momentum exchange");
  EXPECT_FALSE(b["bodies"][0].contains("crushing_pressure_Pa"));
}
