// Building a scene file into Scene + Model, and starting the worker of an opened scene.
#include "app/gui/scene_session.hpp"

#include "core/base/errors.hpp"
#include "core/run/run_estimate.hpp"

namespace propice::gui {

namespace {

constexpr double kPublishEvery_s = 1.0 / 30;  // worker -> viewer snapshot cadence (wall)

}  // namespace

BuildResult buildFromFile(const std::string& path, const std::vector<std::string>& overrides) {
  BuildResult r;
  try {
    r.scene = loadScene(path, overrides);
    // As the batch tool, before anything large is allocated (a dx typed in the parameter
    // editor can ask for terabytes); the GUI's runs go on past their end, so no time bound.
    refuseWhatCannotFit(r.scene, estimateRun(r.scene), availableMemoryBytes(), false);
    r.model = buildModel(r.scene);
  } catch (const InputError& e) {
    r.error = e.what();
  } catch (const std::exception& e) {
    r.error = std::string("error: ") + e.what();
  }
  return r;
}

Session::Session(Scene s, std::shared_ptr<const Model> m, bool run, std::optional<State> initial,
                 int requestedThreads)
    : scene(std::move(s)), model(std::move(m)) {
  // As the batch tool: OMP_NUM_THREADS when set, else by model size (a small scene steps
  // on one thread and leaves the other core to the renderer).
  threads = steppingThreads(*model, requestedThreads);
  cost = estimateCost(*model, threads);
  memoryEstimate_bytes = estimateRun(scene, threads).memoryBytes;
  WorkerOptions wo;
  wo.threads = threads;
  wo.startRunning = run;
  wo.stopAtEnd = false;  // the viewer pauses at the end; the user may go on
  wo.publishEveryWall_s = kPublishEvery_s;
  worker = initial ? std::make_unique<SimulationWorker>(model, std::move(*initial), mailbox, wo)
                   : std::make_unique<SimulationWorker>(model, mailbox, wo);
  worker->start();
}

}  // namespace propice::gui
