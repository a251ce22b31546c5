// Checkpoints: the scene as run, the propice version, everything of a State that the next
// steps read (so that a resumed run continues bit-identically at the same thread count), how
// the run was started, and a checksum, in one file written atomically.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/model/model.hpp"
#include "core/model/state.hpp"

namespace propice {

// The build of propice that wrote a checkpoint; another one is refused, since its steps may
// differ in the last bit.
std::string propiceVersion();

// How the run was started, for resuming it the same way.
struct CheckpointRun {
  int threads = 1;  // stepping threads: the same count sums forces in the same order
  // How the bonds were walked (the machine probe's choice at the start; written from the
  // Model's): the stencil and the rows sum the forces in different orders, so the resumed
  // run keeps it.
  BondLayout layout = BondLayout::Best;
  // The front end's own settings (outputs, cadences, wall time so far), kept as they are.
  nlohmann::json options = nlohmann::json::object();
};

// Writes `path` through `path`.part, fsync'd and renamed over it: a crash while writing
// leaves the previous checkpoint whole. Throws InputError when the file cannot be written.
void writeCheckpoint(const std::string& path, const Model& model, const State& state,
                     const CheckpointRun& run);

struct Checkpoint {
  std::shared_ptr<const Model> model;  // built again from the scene as run, with run.layout
  State state;
  CheckpointRun run;
};

// Reads and checks the whole file before using any of it. Throws InputError naming the file
// when it is not a checkpoint, was written by another propice version, is truncated or
// damaged (checksum), or does not fit the model its scene builds; never returns half a state.
Checkpoint readCheckpoint(const std::string& path);

}  // namespace propice
