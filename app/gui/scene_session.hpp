// One opened scene in the viewer: its Scene, Model and the SimulationWorker that steps it, and
// building the first two from a scene file.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/model.hpp"
#include "core/run/cost_estimate.hpp"
#include "core/run/machine_probe.hpp"
#include "core/run/snapshot_channel.hpp"
#include "core/run/worker.hpp"
#include "core/scene/scene.hpp"

namespace propice::gui {

struct BuildResult {
  Scene scene;
  std::shared_ptr<const Model> model;
  ProbeFigures probe;  // the machine probe's figures for the scene (cached after the first)
  std::string error;   // non-empty: the InputError message (what the batch tool prints)
};

// Loads and builds a scene, with the bond layout the machine probe finds faster for it;
// errors come back in BuildResult::error, never as exceptions (it also runs on a background
// thread for parameter edits).
BuildResult buildFromFile(const std::string& path, const std::vector<std::string>& overrides);

// The mailbox must outlive the worker that publishes into it: members are destroyed in
// reverse order, so the worker (declared last) stops first.
struct Session {
  Scene scene;
  std::shared_ptr<const Model> model;
  CostEstimate cost;                // core/run/cost_estimate.hpp, at the plan's choice
  std::string why;                  // why the plan chose its layout and threads
  double memoryEstimate_bytes = 0;  // core/run/run_estimate.hpp, from the scene
  int threads = 1;
  LatestSnapshot mailbox;
  std::unique_ptr<SimulationWorker> worker;

  // Starts the worker, on the threads the probe's figures find faster (or `threadsAsked`, a
  // checkpoint's, when not 0), running at once when `run`; from `initial` (a checkpoint's
  // state) instead of t = 0 when given.
  Session(Scene s, std::shared_ptr<const Model> m, const ProbeFigures& probe, bool run,
          std::optional<State> initial = std::nullopt, int threadsAsked = 0);
  double duration_s() const { return model->time.dt * static_cast<double>(model->time.steps); }
  double rotationRate() const {
    return scene.bodies.empty() ? 0.0 : scene.bodies.front().rotationRate;
  }
};

}  // namespace propice::gui
