// Makes a Snapshot (render copy) from the live State.
#pragma once
#include "core/model.hpp"
#include "core/snapshot.hpp"
#include "core/state.hpp"

namespace propice {

// Copies positions, damage, speed, fragments, body poses and the load history.
// `stats` carries the worker's rates; counts and damage figures are filled in here.
Snapshot makeSnapshot(const Model& model, const State& state, RunStats stats);

}  // namespace propice
