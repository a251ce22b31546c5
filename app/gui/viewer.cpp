// The viewer's frame loop: opening the scene given on the command line, one frame of input,
// panels and 3D view, the frame-rate cap, and the --bench-seconds report.
#include "app/gui/viewer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "app/gui/viewer_impl.hpp"

namespace propice::gui {

Viewer::Impl::Impl(GlfwWindow& w, ViewerOptions o) : window(w), options(std::move(o)) {
  teaching = options.teaching;
  frozen = options.freezeView;
  std::snprintf(outputField, sizeof outputField, "%s", options.outputDir.c_str());
  scanScenes();
}

Viewer::Viewer(GlfwWindow& window, ViewerOptions options)
    : impl_(std::make_unique<Impl>(window, std::move(options))) {}

Viewer::~Viewer() = default;

int Viewer::run() {
  Impl& m = *impl_;
  const ViewerOptions& o = m.options;
  const bool bench = o.benchSeconds > 0;
  if (!o.scenePath.empty()) m.openScene(o.scenePath, o.startRunning || bench);

  const double frameBudget = o.maxFps > 0 ? 1.0 / o.maxFps : 0;
  double benchStart = -1;
  long benchFrames = 0, benchRenders = 0, benchUpdates = 0;
  double benchUpdateSeconds = 0, benchRenderSeconds = 0;
  std::uint64_t benchSteps0 = 0;
  int exitCode = 0;
  while (!m.window.shouldClose()) {
    const double frameStart = m.window.time();
    m.window.pollEvents();
    m.pollParameterBuild(frameStart);
    m.pollCheckpointSave();
    m.takeSnapshot();

    m.window.beginUi();
    m.handle(m.window.takeEvents());
    m.drawPanel();
    m.drawStatusBar(m.uiRate.rate());
    m.drawHelp();
    m.drawErrorDialog();
    m.drawScene();
    m.window.endUi();
    m.writeOutputs();

    ++m.frames;
    const bool lastFrame = (o.quitAfterFrames > 0 && m.frames >= o.quitAfterFrames) ||
                           (bench && benchStart >= 0 && frameStart - benchStart >= o.benchSeconds);
    if (lastFrame && !o.screenshotPath.empty() && !m.saveScreenshot(o.screenshotPath)) {
      exitCode = 1;
    }
    m.window.swapBuffers();
    m.uiRate.tick(m.window.time());
    m.logStatus(m.window.time());

    // The bench starts after the first frame (shader compilation, surface mask).
    if (bench && benchStart < 0 && m.haveSnapshot && m.session) {
      benchStart = m.window.time();
      benchFrames = m.frames;
      benchRenders = m.sceneRenders;
      benchUpdates = m.viewUpdates;
      benchUpdateSeconds = m.updateSeconds;
      benchRenderSeconds = m.renderSeconds;
      benchSteps0 = m.session->worker->stepsDone();
    }
    if (lastFrame) {
      if (bench && m.session) {
        const double seconds = m.window.time() - benchStart;
        const std::uint64_t steps = m.session->worker->stepsDone() - benchSteps0;
        const double stepsPerSecond = static_cast<double>(steps) / seconds;
        std::printf(
            "{\"scene\": \"%s\", \"particles\": %zu, \"bonds\": %zu, \"visible_particles\": %zu, "
            "\"width\": %d, \"height\": %d, \"frozen_view\": %s, \"seconds\": %.3f, "
            "\"frames\": %ld, \"render_fps\": %.2f, \"scene_renders_per_s\": %.2f, "
            "\"worker_steps\": %llu, \"worker_steps_per_s\": %.2f, "
            "\"worker_bond_updates_per_s\": %.4g, \"omp_threads\": %d, "
            "\"mean_update_ms\": %.2f, \"mean_render_ms\": %.2f}\n",
            m.session->scene.name.c_str(), m.session->model->particleCount(),
            m.session->model->bonds.size(),
            m.view ? m.view->visibleParticleCount() : std::size_t{0}, m.window.framebufferWidth(),
            m.window.framebufferHeight(), m.frozen ? "true" : "false", seconds,
            m.frames - benchFrames, static_cast<double>(m.frames - benchFrames) / seconds,
            static_cast<double>(m.sceneRenders - benchRenders) / seconds,
            static_cast<unsigned long long>(steps), stepsPerSecond,
            stepsPerSecond * static_cast<double>(m.session->cost.bonds), m.session->threads,
            1e3 * (m.updateSeconds - benchUpdateSeconds) /
                static_cast<double>(std::max(1L, m.viewUpdates - benchUpdates)),
            1e3 * (m.renderSeconds - benchRenderSeconds) /
                static_cast<double>(std::max(1L, m.sceneRenders - benchRenders)));
        std::fflush(stdout);
      }
      break;
    }
    // A frozen view has nothing moving: 10 frames/s keep the controls responsive.
    const double budget = m.frozen ? std::max(frameBudget, 0.1) : frameBudget;
    const double spent = m.window.time() - frameStart;
    if (budget > spent) std::this_thread::sleep_for(std::chrono::duration<double>(budget - spent));
  }
  m.session.reset();
  m.view.reset();
  return exitCode;
}

}  // namespace propice::gui
