// Validation: Hertz contact of a slow rigid panel sphere pressed into a PD block, and the
// momentum and energy balance of the same contact run (docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/integrator.hpp"
#include "core/run_summary.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {

constexpr double kRadius = 0.01;   // sphere R [m]
constexpr double kSpeed = 5.0;     // indentation speed [m/s]: 0.2 % of the bar speed
constexpr double kDepth = 0.5e-3;  // final indentation below the top layer [m]
constexpr double kE = 5e9;         // [Pa]
constexpr double kNu = 0.25;       // bond-based PD

// A 24 x 24 x 12 mm block, bottom face held, top face at z = 0; the sphere's pole touches
// z = 0 at t = 0 and moves down at kSpeed. Nothing breaks (s00 = 1).
std::string hertzScene(double dx) {
  const double duration = (kDepth + 0.5 * dx) / kSpeed;
  return R"(
[ice]
size = [0.024, 0.024, 0.012]
center = [0.0, 0.0, -0.006]
dx = )" + std::to_string(dx) +
         R"(
youngs_modulus = 5e9
density = 900
critical_stretch = 1.0
short_range = false
[boundary]
held_face = "-z"
feed_whole_block = false
[[body]]
shape = "sphere"
radius = 0.01
resolution = 96
axis = [0, 0, 1]
center = [0.0, 0.0, 0.01]
velocity = [0.0, 0.0, -5.0]
[output]
load_interval = )" +
         std::to_string(duration / 60) +
         R"(
[time]
duration = )" +
         std::to_string(duration) + "\n";
}

struct HertzFit {
  double stiffness = 0;    // K in F = K (d - d0)^{3/2} [N/m^{3/2}]
  double offset = 0;       // d0 [m]
  double hertz = 0;        // 4/3 E* sqrt(R)
  double energyRatio = 0;  // ice energy gained / work done by the sphere
  double momentumResidual = 0;
  std::vector<std::pair<double, double>> curve;  // (d, F) samples
};

// Indentation d is measured from the top lattice layer (z = -dx/2); the fit of F^{2/3}
// against d over the upper 70 % of the stroke gives K and d0 (d0 absorbs where the PD
// surface "is", which is uncertain by about dx/2).
HertzFit runHertz(double dx) {
  const auto model = test::modelFromToml(hertzScene(dx));
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  HertzFit fit;
  double t0 = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const LoadSample& s : state.loads.history()) {
    const double tMid = 0.5 * (t0 + s.time_s);
    t0 = s.time_s;
    const double d = kSpeed * tMid - 0.5 * dx;
    const double f = s.bodies[0].total.force.z();
    fit.curve.push_back({d, f});
    if (d < 0.3 * kDepth || f <= 0) continue;
    const double y = std::pow(f, 2.0 / 3.0);
    sx += d;
    sy += y;
    sxx += d * d;
    sxy += d * y;
    ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / n;
  fit.stiffness = std::pow(slope, 1.5);
  fit.offset = -intercept / slope;
  fit.hertz = 4.0 / 3.0 * kE / (1 - kNu * kNu) * std::sqrt(kRadius);
  // The sphere moves at a constant velocity V, so its work on the ice is V . J_contact.
  const Vec3 v(0, 0, -kSpeed);
  const double work = v.dot(state.contactImpulseOnIce);
  const double gained = energy(*model, state).total();  // E(0) = 0: the block starts at rest
  fit.energyRatio = gained / work;
  fit.momentumResidual = momentumResidual(*model, state);
  return fit;
}

// Both tests share the runs (about 10 s on 2 idle cores for the pair of spacings).
const HertzFit& hertzRun(double dx) {
  static std::vector<std::pair<double, HertzFit>> cache;
  for (const auto& [d, fit] : cache) {
    if (d == dx) return fit;
  }
  cache.push_back({dx, runHertz(dx)});
  const HertzFit& fit = cache.back().second;
  std::printf(
      "hertz dx = %.3g mm: K = %.4g, K_Hertz = %.4g, K/K_Hertz = %.3f, d0 = %.3g mm, "
      "energy gained / work = %.4f, momentum residual %.2g\n",
      dx * 1e3, fit.stiffness, fit.hertz, fit.stiffness / fit.hertz, fit.offset * 1e3,
      fit.energyRatio, fit.momentumResidual);
  for (std::size_t k = 0; k < fit.curve.size(); k += 6) {
    if (fit.curve[k].second <= 0) continue;
    std::printf("  d = %.4f mm  F = %.4g N  Hertz %.4g N\n", fit.curve[k].first * 1e3,
                fit.curve[k].second,
                fit.hertz * std::pow(std::max(0.0, fit.curve[k].first - fit.offset), 1.5));
  }
  return fit;
}

}  // namespace

// Hertz (1882): F = 4/3 E* sqrt(R) d^{3/2}, E* = E / (1 - nu^2) for a rigid indenter.
// Measured (docs/validation.md): K/K_Hertz = 1.08 at dx = 1 mm and 1.12 at dx = 0.75 mm; the
// exponent 3/2 fits, the PD block is stiffer than the half-space. The block is finite (12 mm
// thick on a held base, contact radius a = sqrt(R d) = 2.2 mm, h/a ~ 5) and the panel sphere
// has a faceted pole, both of which stiffen it; the soft PD skin one horizon thick softens it
// and fades with dx, so the ratio rises toward the finite-block value, not toward 1.
// Tolerance: K within 15 % of Hertz at both spacings.
TEST(ValidationHertz, SphereIndentationFollowsHertzWithin15Percent) {
  for (double dx : {1.0e-3, 0.75e-3}) {
    const HertzFit& fit = hertzRun(dx);
    EXPECT_NEAR(fit.stiffness / fit.hertz, 1.0, 0.15) << "dx = " << dx;
    EXPECT_LT(std::abs(fit.offset), dx) << "the contact starts within a spacing of the surface";
  }
}

// Momentum: |P(t) - P(0) - J_contact - J_support| is round-off (the residual is relative to
// |J_contact| + |J_support|). Energy: the sphere moves at constant V, so its work is V . J;
// the ice's energy gain matches it to within the contact scheme's O(dt) error (the position
// projection onto the surface is not an impulse): 5.0 % at dx = 1 mm, 2.7 % at 0.75 mm.
TEST(ValidationBalance, MomentumAndEnergyInAContactRun) {
  const HertzFit& coarse = hertzRun(1.0e-3);
  const HertzFit& fine = hertzRun(0.75e-3);
  EXPECT_LT(coarse.momentumResidual, 1e-12);
  EXPECT_LT(fine.momentumResidual, 1e-12);
  EXPECT_NEAR(coarse.energyRatio, 1.0, 0.07);
  EXPECT_NEAR(fine.energyRatio, 1.0, 0.04);
  EXPECT_LT(std::abs(fine.energyRatio - 1), std::abs(coarse.energyRatio - 1))
      << "the energy error does not shrink with dx (and dt)";
}
