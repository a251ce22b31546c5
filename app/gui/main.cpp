// propice-gui: the interactive viewer. Parses the command line, opens the window and hands
// both to the Viewer, which starts the simulation worker and runs the render loop.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/gui/glfw_window.hpp"
#include "app/gui/viewer.hpp"

int main(int argc, char** argv) {
  propice::gui::ViewerOptions options;
  options.sceneDir = PROPICE_ASSET_DIR "/scenes";
  int width = 1440, height = 860;

  CLI::App cli("propice-gui: watch peridynamic ice fracture interactively");
  cli.add_option("scene", options.scenePath, "scene file (TOML) to open; else pick one in the UI");
  cli.add_option("--set", options.overrides,
                 "override a scene key: --set ice.dx=0.004 (repeatable)");
  cli.add_option("--width", width, "window width [px]")->capture_default_str();
  cli.add_option("--height", height, "window height [px]")->capture_default_str();
  cli.add_option("--scene-dir", options.sceneDir, "folder listed in the scene picker")
      ->capture_default_str();
  cli.add_option("--out", options.outputDir, "folder for screenshots and recorded frames")
      ->capture_default_str();
  cli.add_option("--camera", options.camera, "camera preset: iso, side, shaft, cut");
  cli.add_flag("--run", options.startRunning, "start running as soon as the scene is open");
  cli.add_flag("--freeze-view", options.freezeView, "do not draw the 3D view (worker rate)");
  cli.add_flag("!--no-teaching", options.teaching, "hide the scene's explanation panel");
  cli.add_flag("--log-status", options.logStatus,
               "print commands and a status line (state, step) to stdout");
  cli.add_option("--quit-after-frames", options.quitAfterFrames, "close after N frames");
  cli.add_option("--bench-seconds", options.benchSeconds,
                 "run the scene for S seconds, print render fps and steps/s as JSON, close");
  cli.add_option("--screenshot", options.screenshotPath,
                 "write a PNG of the window at the last frame (with --quit-after-frames or "
                 "--bench-seconds)");
  cli.add_option("--max-fps", options.maxFps, "frame-rate cap, 0: none")->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  try {
    propice::gui::GlfwWindow window(width, height, "propice-gui");
    if (window.fittedToScreen() && (cli.count("--width") > 0 || cli.count("--height") > 0)) {
      std::fprintf(stderr,
                   "propice-gui: the screen's work area is smaller than %dx%d; the window "
                   "opens at the screen's size\n",
                   window.requestedWidth(), window.requestedHeight());
    }
    propice::gui::Viewer viewer(window, options);
    return viewer.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "propice-gui: %s\n", e.what());
    return 1;
  }
}
