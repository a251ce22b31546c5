// Viewer::Impl: the viewer's state, and the members each part of the viewer defines in its own
// viewer_*.cpp (scenes, run controls, input, panels, status, output, 3D view).
#pragma once
#include <array>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/glfw_window.hpp"
#include "app/gui/rate_meter.hpp"
#include "app/gui/scene_parameters.hpp"
#include "app/gui/scene_session.hpp"
#include "app/gui/viewer.hpp"
#include "render/scene_view.hpp"

namespace propice::gui {

inline constexpr float kPanelWidth = 390;   // left control panel [px]
inline constexpr float kStatusHeight = 28;  // status bar [px]

// Where the run was when the worker wrote a checkpoint (set on the worker thread, read once
// the save's future is ready).
struct SavedCheckpoint {
  std::uint64_t step = 0;
  double time = 0;
};

struct Viewer::Impl {
  GlfwWindow& window;
  ViewerOptions options;

  std::vector<std::string> sceneFiles;
  char pathField[1024] = {0};

  std::unique_ptr<Session> session;
  std::unique_ptr<SceneView> view;
  ViewOptions viewOptions;
  Snapshot current;
  std::uint64_t version = 0;
  bool haveSnapshot = false;
  bool viewDirty = false;   // SceneView::update needed (new snapshot or options)
  bool renderDirty = true;  // VTK render needed (update, camera, size)
  bool freshFrame = false;  // the last render showed a new snapshot (recording)
  GlRect lastRect;
  std::string lastOverlayStatus;

  // Parameter editor.
  ParameterFrame frame;
  Parameters baseParameters, parameters;
  std::string openedPath;
  bool parametersDirty = false;
  double parametersEditedAt = 0;
  std::future<BuildResult> pendingBuild;
  std::string parameterError;

  // Run state.
  bool runRequested = false;   // Run posted; parameters locked until reset
  bool runningWanted = false;  // the last run/pause request
  bool selectedLoadsOnce = false;
  bool pauseAtEnd = true;
  bool pausedAtEnd = false;
  bool limitSpeed = false;
  float speedLimit = 1e-3f;  // simulated s per wall s

  // Panels.
  bool showHelp = false;
  bool teaching = true;
  bool frozen = false;
  bool rollingWindow = true;
  float rollingWindow_s = 0;  // 0: one revolution or a quarter of the run
  bool fixedChartAxis = true;
  std::string errorTitle;    // the modal dialog's title ("Cannot open the scene" when empty)
  std::string errorMessage;  // shown in the modal dialog
  bool openErrorPopup = false;
  bool selectLoadsTab = false;

  // Output.
  char outputField[1024] = {0};
  bool screenshotRequested = false;
  std::string lastScreenshot;
  bool recording = false;
  std::string recordDir;
  long recordedFrames = 0;
  std::string outputError;

  // Checkpoints (viewer_checkpoint.cpp).
  char checkpointField[1024] = {0};
  std::future<void> pendingSave;  // the worker writes between two steps
  std::shared_ptr<SavedCheckpoint> savedAt;
  std::string savingTo;
  std::string checkpointStatus;
  std::string checkpointError;

  // Load plots: body 0's wrench components, rebuilt when a snapshot arrives.
  std::array<std::vector<float>, 6> loadSeries;
  double loadInterval_s = 0;
  bool loadSeriesDirty = true;

  // Measurements.
  long frames = 0;
  RateMeter uiRate, sceneRate;
  double lastStatusLog = -1;
  std::string lastStatusLine;
  long viewUpdates = 0;
  long sceneRenders = 0;
  double updateSeconds = 0;  // in SceneView::update
  double renderSeconds = 0;  // in SceneView::render

  Impl(GlfwWindow& w, ViewerOptions o);

  // Scenes (viewer_scenes.cpp).
  void scanScenes();
  void openScene(const std::string& path, bool run);
  // `initial`: a checkpoint's state (and `threads`, its thread count) instead of t = 0.
  void install(BuildResult r, bool run, std::optional<State> initial = std::nullopt,
               int threads = 0);
  bool atStart() const;
  void pollParameterBuild(double now);
  void drawScenePicker();
  void drawErrorDialog();

  // Run controls (viewer_run_controls.cpp).
  void post(const Command& c, const char* name);
  void runPause();
  void stepOnce(long n);
  void reset();
  void applySpeedLimit();
  void takeSnapshot();
  void drawRunControls();

  // Keyboard and mouse (viewer_input.cpp).
  void handle(const std::vector<InputEvent>& events);
  void key(const InputEvent& e);
  void drag(const InputEvent& e);
  void pan(double dx_px, double dy_px);
  void drawHelp();

  // The left column and where the 3D view goes beside it (viewer_panel.cpp).
  GlRect sceneRect() const;
  void drawPanel();

  // Parameters tab: the editor and the cost estimate (viewer_parameters_panel.cpp).
  bool editDouble(const char* label, double* v, double step, const char* format, double lo,
                  double hi);
  void drawParameters();
  void drawCost();

  // Loads tab and the 3D view's chart window (viewer_loads_panel.cpp).
  void rebuildLoadSeries();
  double defaultRollingWindow() const;
  void syncChartWindow();
  void drawLoads();

  // View tab (viewer_view_panel.cpp).
  void drawViewOptions();

  // Teaching panel at the bottom of the column (viewer_teaching_panel.cpp).
  float teachingHeight(float windowHeight) const;
  void drawTeaching();

  // Checkpoints: save the running scene, open one in its place (viewer_checkpoint.cpp).
  std::string defaultCheckpointPath() const;
  void saveCheckpoint();
  void pollCheckpointSave();
  void openCheckpoint(const std::string& path);
  void drawCheckpoint();

  // Screenshots and recorded frames (viewer_output.cpp).
  void toggleRecording();
  void drawOutput();
  void writeOutputs();
  bool saveScreenshot(const std::string& path);

  // Status bar and the status log on stdout (viewer_status.cpp).
  void log(const std::string& line);
  void drawStatusBar(double uiFps);
  const char* stateName() const;
  void logStatus(double now);

  // The 3D view (viewer_3d_view.cpp).
  OverlayText overlay() const;
  void drawScene();
};

}  // namespace propice::gui
