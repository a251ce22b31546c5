// Explicit velocity Verlet for the ice, with contact resolved after the drift.
#pragma once
#include "core/contact.hpp"
#include "core/model.hpp"
#include "core/state.hpp"

namespace propice {

struct StepStats {
  ContactStepStats contact;
  bool sampled = false;  // a load sample was added this step
};

// Advances state by model.time.dt:
//   v += dt/2 a;  x += dt v;  contact;  a = F(x)/m;  v += dt/2 a.
StepStats step(const Model& model, State& state);

}  // namespace propice
