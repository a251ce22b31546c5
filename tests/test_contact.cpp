// Contact: continuous detection against tunnelling, and exact momentum exchange.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/physics/contact.hpp"
#include "core/physics/integrator.hpp"
#include "test_support.hpp"

using namespace propice;

namespace {
// A soft 2x2x2 cluster fired in -x at a 0.5 mm thick plate. Default blade-tip speed of the
// milling scene is pi * 0.3 m * 15 rev/s = 14.1 m/s; ten times that is 141 m/s. With
// dt = 1e-5 s the cluster moves 1.4 mm a step: three plate thicknesses.
std::string firedAtPlate(const std::string& detection) {
  return R"(
[ice]
size = [0.002, 0.002, 0.002]
center = [0.004, 0, 0]
dx = 0.001
youngs_modulus = 1e3
density = 900
critical_stretch = 1.0
initial_velocity = [-141.4, 0, 0]
short_range = false
[[body]]
shape = "box"
size = [0.0005, 0.02, 0.02]
resolution = 4
contact = ")" +
         detection + R"("
[time]
steps = 10
dt = 1e-5
)";
}
}  // namespace

TEST(Contact, ContinuousDetectionStopsAFastParticleThatEndOfStepLetsThrough) {
  for (const std::string mode : {"continuous", "end_of_step"}) {
    const auto model = test::modelFromToml(firedAtPlate(mode));
    State state = makeInitialState(*model);
    std::size_t everInside = 0;
    for (int k = 0; k < 10; ++k) {
      step(*model, state);
      everInside += countParticlesInside(*model, state, state.time);
    }
    double minX = 1;
    for (const Vec3& p : state.position) minX = std::min(minX, p.x());
    if (mode == "continuous") {
      EXPECT_EQ(everInside, 0u);
      EXPECT_GT(minX, 0.00025) << "a particle got through the plate";
      EXPECT_GT(state.contactEvents, 0u);
    } else {
      EXPECT_LT(minX, -0.00025) << "end-of-step detection was expected to tunnel";
    }
  }
}

TEST(Contact, BodyImpulseEqualsMinusIceMomentumChange) {
  // A block thrown at a spinning sphere with friction: normal and tangential exchange.
  const auto model = test::modelFromToml(R"(
[ice]
size = [0.006, 0.006, 0.006]
center = [0.0075, 0, 0.001]
dx = 0.001
youngs_modulus = 1e8
density = 900
critical_stretch = 0.02
initial_velocity = [-20, 0, 0]
[[body]]
shape = "sphere"
radius = 0.004
resolution = 24
rotation_rate = 50
axis = [0, 0, 1]
friction = 0.3
[output]
load_interval = 1e-6
[time]
duration = 4e-4
)");
  State state = makeInitialState(*model);
  while (static_cast<long>(state.step) < model->time.steps) step(*model, state);
  ASSERT_GT(state.contactEvents, 10u);
  const Vec3 iceChange = iceMomentum(*model, state) - state.initialMomentum;
  const Vec3 bodyImpulse = state.loads.totalImpulse();
  EXPECT_LT((iceChange + bodyImpulse).norm(), 1e-10 * bodyImpulse.norm())
      << "ice dp " << iceChange.transpose() << " body J " << bodyImpulse.transpose();
  // The sampled loads integrate to the same impulse.
  Vec3 sampled = Vec3::Zero();
  double t0 = 0;
  for (const LoadSample& s : state.loads.history()) {
    sampled += s.bodies[0].total.force * (s.time_s - t0);
    t0 = s.time_s;
  }
  sampled += state.loads.pendingImpulse(0);
  EXPECT_LT((sampled - bodyImpulse).norm(), 1e-6 * bodyImpulse.norm() + 1e-12);
}

namespace {
// A cylinder (a 64-sided prism, so its faces lie within 0.03 mm of the bounding cylinder)
// spinning about +x, and a block fed at 5 m/s into its side or its end cap: every hit lies at
// the edge of the contact's bounding cylinder, radially or axially.
std::string spinningCylinderScene(bool side, const std::string& culling) {
  const std::string block = side ? R"(size = [0.02, 0.02, 0.01]
center = [0.0, 0.0, 0.0265]
dx = 0.002
[boundary]
feed_velocity = [0.0, 0.0, -5.0]
held_face = "+z"
)"
                                 : R"(size = [0.01, 0.02, 0.02]
center = [0.0265, 0.0, 0.0]
dx = 0.002
[boundary]
feed_velocity = [-5.0, 0.0, 0.0]
held_face = "+x"
)";
  return "[ice]\nyoungs_modulus = 5e9\nfracture_energy = 2.0\n" + block + R"([[body]]
shape = "cylinder"
radius = 0.02
length = 0.04
resolution = 64
axis = [1, 0, 0]
rotation_rate = 50.0
friction = 0.1
)" + culling +
         R"(
[time]
duration = 1e-3
safety_factor = 0.8
[output]
load_interval = 2e-5
)";
}
}  // namespace

TEST(Contact, GroupCullingChangesNothing) {
  // The culling (the bounding cylinder about the spin axis, then the per-group spheres) on and
  // off: a propeller blade milling a small fed block, and a spinning cylinder whose hits all lie
  // at the edge of its bounding cylinder, on its side and on its end cap.
  using Scene = std::function<std::string(const std::string&)>;
  const std::vector<std::pair<std::string, Scene>> scenes = {
      {"milling", [](const std::string& c) { return test::miniMillingScene("", c); }},
      {"cylinder side", [](const std::string& c) { return spinningCylinderScene(true, c); }},
      {"cylinder end", [](const std::string& c) { return spinningCylinderScene(false, c); }}};
  for (const auto& [name, scene] : scenes) {
    SCOPED_TRACE(name);
    const auto on = test::modelFromToml(scene("group_culling = true"));
    const auto off = test::modelFromToml(scene("group_culling = false"));
    ASSERT_EQ(on->bodies[0].groupSpheres.size(), on->bodies[0].mesh.groupNames.size());
    State a = makeInitialState(*on), b = makeInitialState(*off);
    while (static_cast<long>(a.step) < on->time.steps) {
      step(*on, a);
      step(*off, b);
    }
    ASSERT_GT(a.contactEvents, 0u) << "the body never reached the ice";
    EXPECT_EQ(a.contactEvents, b.contactEvents);
    for (std::size_t i = 0; i < a.position.size(); ++i) {
      ASSERT_EQ(a.position[i], b.position[i]) << "particle " << i;
      ASSERT_EQ(a.velocity[i], b.velocity[i]) << "particle " << i;
    }
    ASSERT_EQ(a.loads.history().size(), b.loads.history().size());
    for (std::size_t k = 0; k < a.loads.history().size(); ++k) {
      EXPECT_EQ(a.loads.history()[k].bodies[0].total.force,
                b.loads.history()[k].bodies[0].total.force);
      EXPECT_EQ(a.loads.history()[k].bodies[0].total.moment,
                b.loads.history()[k].bodies[0].total.moment);
    }
  }
}
