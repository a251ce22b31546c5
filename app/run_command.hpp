// `propice run`: the batch tool's run of one scene, writing loads.csv, summary.json and
// whatever the exporters add.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/snapshot_exporter.hpp"
#include "core/model/model.hpp"
#include "core/run/checkpoint.hpp"
#include "core/run/machine_probe.hpp"
#include "core/run/stepping_plan.hpp"

namespace propice::app {

struct RunOptions {
  std::string scenePath;
  std::string outDir = "out";
  std::vector<std::string> overrides;
  int threads = 0;     // stepping threads; 0: the stepping plan's choice
  ProbeFigures probe;  // the machine probe's figures for the scene, for the plan and estimate
  bool quiet = false;
  // Wall seconds between checkpoints (OUT/checkpoint); 0: only when stopped by Ctrl-C.
  double checkpointEvery_s = 0;
  // The front end's settings, stored in each checkpoint for `propice resume`.
  nlohmann::json resumeOptions = nlohmann::json::object();
};

struct RunResult {
  bool complete = true;
  double wall_s = 0;
  std::string summaryPath;
};

// Runs the model with the exporters attached, from t = 0 or from `resume` (whose state it
// takes); returns the process exit code.
int runModel(const std::shared_ptr<const Model>& model, const RunOptions& options,
             std::vector<std::unique_ptr<SnapshotExporter>>& exporters, RunResult* result = nullptr,
             Checkpoint* resume = nullptr);

// OUT/checkpoint: where a run writes its checkpoint and `propice resume OUT` reads it.
std::string checkpointPath(const std::string& outDir);

// Prints the pre-run estimate (particles, bonds, dt, steps, expected wall time) and why the
// plan chose its layout and threads.
void printCostEstimate(const Model& model, const SteppingPlan& plan);

}  // namespace propice::app
