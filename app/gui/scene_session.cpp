// Building a scene file into Scene + Model, and starting the worker of an opened scene.
#include "app/gui/scene_session.hpp"

#include "core/base/errors.hpp"
#include "core/run/probe_cache.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/stepping_plan.hpp"

namespace propice::gui {

namespace {

constexpr double kPublishEvery_s = 1.0 / 30;  // worker -> viewer snapshot cadence (wall)
// The cores the live view keeps busy: a frame took 20-33 ms at 20-30 frames/s (llvmpipe,
// 1440 x 860, the default scene; 2026-12-18), 0.6 of a core.
constexpr double kLiveViewCores = 0.6;

}  // namespace

BuildResult buildFromFile(const std::string& path, const std::vector<std::string>& overrides) {
  BuildResult r;
  try {
    r.scene = loadScene(path, overrides);
    // A scene that cannot fit is refused before the machine probe, which may take a second.
    refuseWhatCannotFit(r.scene, estimateRun(r.scene, requestedThreads(0)), availableMemoryBytes(),
                        false);
    r.probe = cachedProbe(probeKeyOf(r.scene), defaultProbeCacheOptions());
    // As the batch tool, before anything large is allocated (a dx typed in the parameter
    // editor can ask for terabytes); the GUI's runs go on past their end, so no time bound.
    const RunEstimate estimate = estimateRun(r.scene, requestedThreads(0), &r.probe);
    refuseWhatCannotFit(r.scene, estimate, availableMemoryBytes(), false);
    r.model = buildModel(r.scene, estimate.layout);
  } catch (const InputError& e) {
    r.error = e.what();
  } catch (const std::exception& e) {
    r.error = std::string("error: ") + e.what();
  }
  return r;
}

Session::Session(Scene s, std::shared_ptr<const Model> m, const ProbeFigures& probe, bool run,
                 std::optional<State> initial, int threadsAsked)
    : scene(std::move(s)), model(std::move(m)) {
  // As the batch tool: the thread count asked for (a checkpoint's), else OMP_NUM_THREADS when
  // set, else the thread count the probe finds faster for this model.
  // The live view keeps part of a core busy (llvmpipe and the UI): a team that needs that core
  // too waits for it at every barrier. Measured 2026-12-18 on the default scene, 2 cores:
  // 2 threads stepped 1350 steps/s at 21 frames/s, 1 thread 2390 steps/s at 30 frames/s.
  OutputLoad liveView;
  liveView.frontEndCores = kLiveViewCores;
  const int fixedThreads = requestedThreads(threadsAsked);
  const SteppingPlan plan =
      planStepping(probe, timedRunSizeOf(*model, probe, fixedThreads, liveView), fixedThreads,
                   liveView, model->bondLayout);
  threads = plan.threads;
  cost = plan.cost;
  why = plan.why;
  memoryEstimate_bytes = estimateRun(scene, threads).memoryBytes;
  WorkerOptions wo;
  wo.threads = threads;
  wo.fitTeamToFreeCores = fixedThreads == 0;
  wo.startRunning = run;
  wo.stopAtEnd = false;  // the viewer pauses at the end; the user may go on
  wo.publishEveryWall_s = kPublishEvery_s;
  worker = initial ? std::make_unique<SimulationWorker>(model, std::move(*initial), mailbox, wo)
                   : std::make_unique<SimulationWorker>(model, mailbox, wo);
  worker->start();
}

}  // namespace propice::gui
