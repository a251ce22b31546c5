// Viewer: the interactive session behind propice-gui. UI state, the ImGui panels, what the 3D
// view draws, key and mouse handling, and the simulation worker it drives through commands.
// Knows nothing of GLFW: the window (glfw_window.hpp) hands it input events and a GL context.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/gui/glfw_window.hpp"

namespace propice::gui {

struct ViewerOptions {
  std::string scenePath;               // empty: start with the scene list
  std::vector<std::string> overrides;  // "key=value", applied to every scene opened
  std::string sceneDir;                // the scene list (assets/scenes)
  std::string outputDir = ".";         // screenshots and recorded frames go here
  std::string camera;                  // initial camera preset; empty: the scene's
  bool startRunning = false;           // run as soon as the scene is open
  bool logStatus = false;              // print commands and a status line to stdout
  bool freezeView = false;             // do not draw the 3D view (worker rate vs batch)
  bool teaching = true;                // show the scene's explanation panel
  long quitAfterFrames = 0;            // > 0: close after this many frames
  double benchSeconds = 0;             // > 0: run for this long, print JSON figures, close
  std::string screenshotPath;          // written at the last frame (quit or bench)
  double maxFps = 30;                  // frame-rate cap (Xvfb has no vertical sync); leaves
                                       // the CPU to the worker between frames
};

class Viewer {
 public:
  Viewer(GlfwWindow& window, ViewerOptions options);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  // The render loop; returns the process exit code.
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace propice::gui
