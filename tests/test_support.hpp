// Helpers shared by the core tests: build a model from an inline scene.
#pragma once
#include <memory>
#include <string>

#include "core/model/model.hpp"
#include "core/physics/integrator.hpp"
#include "core/scene/scene.hpp"

namespace propice::test {

inline std::shared_ptr<const Model> modelFromToml(const std::string& toml,
                                                  const std::vector<std::string>& overrides = {},
                                                  BondLayout layout = BondLayout::Best) {
  return buildModel(
      parseScene(toml, std::string(PROPICE_SOURCE_DIR) + "/tests/inline.toml", overrides), layout);
}

// A small milling scene: the default propeller, spun ten times faster (150 rev/s) so that a
// blade tip enters the lower edge of a small fed block within a few hundred steps.
// `ice` and `body` are extra lines for the [ice] and [[body]] tables.
inline std::string miniMillingScene(const std::string& ice, const std::string& body = "") {
  return R"(
[ice]
size = [0.03, 0.06, 0.03]
center = [0.021, 0.0, 0.145]
dx = 0.005
youngs_modulus = 5e9
fracture_energy = 2.0
)" + ice +
         R"(
[boundary]
feed_velocity = [-0.5, 0.0, 0.0]
held_face = "+x"
[[body]]
name = "propeller"
shape = "propeller"
geometry = "../assets/propellers/ice_class_4blade.toml"
radial_panels = 6
chordwise_panels = 6
axis = [1, 0, 0]
rotation_rate = 150.0
initial_angle = 0.6
)" + body +
         R"(
[time]
duration = 1.5e-3
safety_factor = 0.8
[output]
load_interval = 2e-5
)";
}

}  // namespace propice::test
