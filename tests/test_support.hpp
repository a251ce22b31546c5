// Helpers shared by the core tests: build a model from an inline scene.
#pragma once
#include <memory>
#include <string>

#include "core/integrator.hpp"
#include "core/model.hpp"
#include "core/scene.hpp"

namespace propice::test {

inline std::shared_ptr<const Model> modelFromToml(const std::string& toml,
                                                  const std::vector<std::string>& overrides = {}) {
  return buildModel(
      parseScene(toml, std::string(PROPICE_SOURCE_DIR) + "/tests/inline.toml", overrides));
}

}  // namespace propice::test
