// The batch run: worker thread steps the model, the observer writes loads.csv rows and the
// progress line, the main thread feeds exporters with snapshots at their cadence.
#include "app/run_command.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <thread>

#include "app/progress.hpp"
#include "app/signals.hpp"
#include "core/base/errors.hpp"
#include "core/run/load_csv.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/run_summary.hpp"
#include "core/run/snapshot_builder.hpp"
#include "core/run/stepping_plan.hpp"
#include "core/run/worker.hpp"

namespace propice::app {

void printCostEstimate(const Model& model, const SteppingPlan& plan) {
  const CostEstimate& c = plan.cost;
  const int threads = plan.threads;
  std::fprintf(
      stderr,
      "%s: %zu particles, %zu bonds, dt = %.3g s (bound %.3g s), %.0f steps, "
      "%.3g bond updates\n"
      "  expected wall time about %s on %d thread%s (%s, %.2g bond updates/s%s)\n"
      "  %s\n",
      model.scene.name.c_str(), model.particleCount(), model.bonds.size(), c.dt,
      model.time.stableBound, c.steps, c.bondUpdates, formatDuration(c.expectedWallTime).c_str(),
      threads, threads == 1 ? "" : "s", layoutName(c.stencil), c.assumedRate,
      c.output_s > 0 ? (", frames " + formatDuration(c.output_s)).c_str() : "", plan.why.c_str());
  const double available = availableMemoryBytes();
  std::fprintf(stderr, "  memory about %s (estimate from the scene) of %s available\n",
               formatBytes(estimateRun(model.scene, threads).memoryBytes).c_str(),
               std::isfinite(available) ? formatBytes(available).c_str() : "unknown");
  const std::vector<std::string> reflecting = removedReflectingFaces(model);
  if (!reflecting.empty()) {
    std::string faces;
    for (const std::string& f : reflecting) faces += (faces.empty() ? "" : ", ") + f;
    std::fprintf(stderr,
                 "  note: extent = \"auto\" cuts away the block's free face%s %s: waves leave "
                 "there instead of reflecting, as from a larger floe; to compare with the full "
                 "block, name %s in boundary.absorbing_faces (docs/model-no-more.md)\n",
                 reflecting.size() == 1 ? "" : "s", faces.c_str(),
                 reflecting.size() == 1 ? "it" : "them");
  }
}

std::string checkpointPath(const std::string& outDir) {
  return (std::filesystem::path(outDir) / "checkpoint").string();
}

int runModel(const std::shared_ptr<const Model>& model, const RunOptions& options,
             std::vector<std::unique_ptr<SnapshotExporter>>& exporters, RunResult* result,
             Checkpoint* resume) {
  std::filesystem::create_directories(options.outDir);

  State initial = resume ? std::move(resume->state) : makeInitialState(*model);
  // A resumed run's loads.csv is its history so far, then the rows it adds.
  LoadCsvWriter csv((std::filesystem::path(options.outDir) / "loads.csv").string(), *model,
                    initial.loads.history());
  ProgressBar progress(model->time.steps, static_cast<double>(model->bonds.size()), initial.step);
  const double wallBefore = resume ? resume->run.options.value("wall_s", 0.0) : 0.0;

  // Exporters settle their cadence from the model in begin().
  for (auto& e : exporters) e->begin(*model);
  double publishEvery = 0;
  for (const auto& e : exporters) {
    const double i = e->interval();
    if (i > 0) publishEvery = publishEvery > 0 ? std::min(publishEvery, i) : i;
  }
  // The thread count, from the probe and the outputs' measured cost: a renderer that needs a
  // core of its own can make one thread faster than two. The layout is the model's.
  RunSize size = timedRunSizeOf(*model, options.probe, requestedThreads(options.threads));
  size.steps = std::max(0.0, size.steps - static_cast<double>(initial.step));
  OutputLoad outputs;
  if (!exporters.empty()) {
    const Snapshot first = makeSnapshot(*model, initial, RunStats{});
    const double simulated = size.steps * model->time.dt;
    for (const auto& e : exporters) {
      const double cost = e->timeOneOutput(first);
      if (cost <= 0 || e->interval() <= 0) continue;
      const double count = std::floor(simulated / e->interval()) + 1;
      outputs.perOutput_s =
          (outputs.perOutput_s * outputs.outputs + cost * count) / (outputs.outputs + count);
      outputs.outputs += count;
    }
  }
  // The frames overlap the stepping only on a core no one else is using (idleCores).
  const SteppingPlan plan = planStepping(options.probe, size, requestedThreads(options.threads),
                                         outputs, model->bondLayout, idleCores());
  const int threads = plan.threads;
  if (!options.quiet) printCostEstimate(*model, plan);
  // A resumed run's exporters go on with the numbers and cadence they had.
  std::vector<double> nextDue(exporters.size(), 0.0);
  const nlohmann::json saved =
      resume ? resume->run.options.value("exporters", nlohmann::json::array()) : nlohmann::json();
  if (resume && saved.size() == exporters.size()) {
    for (std::size_t k = 0; k < exporters.size(); ++k) {
      nextDue[k] = saved[k].value("next_due_s", 0.0);
      exporters[k]->resume(saved[k].value("progress", nlohmann::json::object()));
    }
  }
  WorkerOptions wo;
  wo.publishEverySim_s = publishEvery;
  wo.threads = threads;
  // Threads the plan chose follow the cores others leave free; a count asked for stays.
  wo.fitTeamToFreeCores = requestedThreads(options.threads) == 0;
  const nlohmann::json lastPublish =
      resume ? resume->run.options.value("last_publish_sim_s", nlohmann::json()) : nlohmann::json();
  if (lastPublish.is_number()) wo.resumedLastPublishSim_s = lastPublish.get<double>();
  // Without exporters, snapshots are only the first and last state: nothing waits on them.
  SnapshotQueue queue(3);
  std::size_t samplesWritten = initial.loads.history().size();
  const bool quiet = options.quiet;
  const auto start = std::chrono::steady_clock::now();
  auto secondsSinceStart = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  CheckpointRun checkpointRun;
  checkpointRun.threads = threads;
  checkpointRun.options = options.resumeOptions;
  const std::string checkpointFile = checkpointPath(options.outDir);
  // Snapshots the main thread has handed to the exporters: a checkpoint waits for all that
  // were published, so that the exporters' progress it stores matches its state.
  std::atomic<std::uint64_t> snapshotsHandled{0};
  // `lastPublishSim`: the worker's cadence (NaN before its first publish).
  auto saveCheckpoint = [&](const State& s, double lastPublishSim) {
    while (snapshotsHandled.load(std::memory_order_acquire) < queue.published()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    nlohmann::json progressOfExporters = nlohmann::json::array();
    for (std::size_t k = 0; k < exporters.size(); ++k) {
      progressOfExporters.push_back(
          {{"next_due_s", nextDue[k]}, {"progress", exporters[k]->progress()}});
    }
    checkpointRun.options["exporters"] = progressOfExporters;
    checkpointRun.options["last_publish_sim_s"] =
        std::isnan(lastPublishSim) ? nlohmann::json() : nlohmann::json(lastPublishSim);
    checkpointRun.options["wall_s"] = wallBefore + secondsSinceStart();
    try {
      writeCheckpoint(checkpointFile, *model, s, checkpointRun);
    } catch (const InputError& e) {
      // The run goes on: its outputs are still written, only resuming is lost.
      std::fprintf(stderr, "\npropice: warning: %s\n", e.what());
    }
  };
  double lastCheckpoint_s = 0;
  const SimulationWorker* self = nullptr;  // the worker, for its cadence, from its own thread
  SimulationWorker worker(
      model, std::move(initial), queue, wo, [&](const Model&, const State& s, const StepStats&) {
        const auto& history = s.loads.history();
        for (; samplesWritten < history.size(); ++samplesWritten) {
          csv.write(history[samplesWritten]);
        }
        if (!quiet) progress.update(s.step, s.time);
        if (stopRequested()) {
          saveCheckpoint(s, self->lastPublishSim());  // Ctrl-C: resumable from here
          return false;
        }
        if (options.checkpointEvery_s > 0 &&
            secondsSinceStart() - lastCheckpoint_s >= options.checkpointEvery_s) {
          saveCheckpoint(s, self->lastPublishSim());
          lastCheckpoint_s = secondsSinceStart();
        }
        return true;
      });
  self = &worker;
  // One checkpoint before the first step, so that a run killed at any moment has one.
  if (options.checkpointEvery_s > 0)
    saveCheckpoint(worker.finalState(), wo.resumedLastPublishSim_s);
  worker.start();
  Snapshot snap;
  while (queue.pop(snap)) {
    for (std::size_t k = 0; k < exporters.size(); ++k) {
      const double interval = exporters[k]->interval();
      const bool last = static_cast<long>(snap.step) >= model->time.steps;
      if (snap.time_s + 1e-12 >= nextDue[k] || last) {
        exporters[k]->write(snap);
        nextDue[k] = snap.time_s + interval * (1 - 1e-6);
      }
    }
    snapshotsHandled.fetch_add(1, std::memory_order_release);
  }
  worker.join();
  const State& state = worker.finalState();
  const double wall = wallBefore + secondsSinceStart();
  if (!quiet) progress.finish(state.step, state.time);

  RunTiming timing;
  timing.wall_s = wall;
  timing.threads = threads;
  timing.stepping = steppingJson(plan, options.probe);
  timing.stepping["team_fitted_to_free_cores"] = wo.fitTeamToFreeCores;
  nlohmann::json stepsByThreads = nlohmann::json::object();
  const auto& byTeam = worker.stepsByTeamSize();
  for (std::size_t t = 1; t < byTeam.size(); ++t) {
    if (byTeam[t] > 0) stepsByThreads[std::to_string(t)] = byTeam[t];
  }
  timing.stepping["steps_by_threads"] = stepsByThreads;
  timing.complete = !worker.stoppedEarly();
  if (!timing.complete) {
    timing.note = "interrupted at step " + std::to_string(state.step) + " of " +
                  std::to_string(model->time.steps) +
                  "; outputs are valid up to t = " + std::to_string(state.time) + " s";
  }
  for (auto& e : exporters) e->end(timing.complete);
  const std::string summaryPath = (std::filesystem::path(options.outDir) / "summary.json").string();
  writeJsonFile(summaryPath, runSummary(*model, state, timing));
  if (!quiet) {
    std::fprintf(stderr, "%s: %s in %s; wrote %s and %s\n", model->scene.name.c_str(),
                 timing.complete ? "done" : "interrupted", formatDuration(wall).c_str(),
                 csv.path().c_str(), summaryPath.c_str());
    if (!timing.complete) std::fprintf(stderr, "  %s\n", timing.note.c_str());
  }
  if (result) {
    result->complete = timing.complete;
    result->wall_s = wall;
    result->summaryPath = summaryPath;
  }
  return timing.complete ? 0 : 130;
}

}  // namespace propice::app
