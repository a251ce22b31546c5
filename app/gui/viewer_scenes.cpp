// Opening scenes: the scene folder's list and the picker, building and installing a scene,
// rebuilding it for edited parameters, and the dialog for a scene that cannot be opened.
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>

#include "app/gui/figure_format.hpp"
#include "app/gui/viewer_impl.hpp"
#include "core/base/errors.hpp"

namespace propice::gui {

namespace {

constexpr double kRebuildDelay_s = 0.3;  // debounce of parameter edits

}  // namespace

void Viewer::Impl::scanScenes() {
  sceneFiles.clear();
  std::error_code ec;
  if (options.sceneDir.empty() || !std::filesystem::is_directory(options.sceneDir, ec)) return;
  for (const auto& entry : std::filesystem::directory_iterator(options.sceneDir, ec)) {
    if (entry.path().extension() == ".toml") sceneFiles.push_back(entry.path().string());
  }
  std::sort(sceneFiles.begin(), sceneFiles.end());
}

// Opens a scene file; a bad one leaves the opened scene alone and shows the message.
void Viewer::Impl::openScene(const std::string& path, bool run) {
  BuildResult r = buildFromFile(path, options.overrides);
  if (!r.error.empty()) {
    std::snprintf(pathField, sizeof pathField, "%s", path.c_str());  // to fix and retry
    errorTitle = "Cannot open the scene";
    errorMessage = r.error;
    openErrorPopup = true;
    std::fprintf(stderr, "%s\n", r.error.c_str());
    log("error " + r.error);
    return;
  }
  openedPath = path;
  std::snprintf(pathField, sizeof pathField, "%s", path.c_str());
  frame = frameOf(*r.model);
  baseParameters = parametersOf(r.scene, frame);
  parameters = baseParameters;
  parameterError.clear();
  parametersDirty = false;
  install(std::move(r), run);
  if (run) selectLoadsTab = selectedLoadsOnce = true;
  log("open " + path);
}

// Replaces the opened scene; a rebuild of the same scene keeps the view options and camera
// preset.
void Viewer::Impl::install(BuildResult r, bool run, std::optional<State> initial, int threads) {
  const bool sameScene = session && session->scene.sourcePath == r.scene.sourcePath;
  session.reset();  // stops the old worker before its mailbox goes
  view.reset();
  ViewOptions vo = viewOptions;
  vo.title = r.scene.name;
  if (!sameScene) {
    vo.camera = options.camera.empty() ? r.scene.output.camera : options.camera;
    vo.cullHidden = r.scene.output.renderCulling;
  }
  const GlRect rect = sceneRect();
  vo.width = std::max(16, rect.width);
  vo.height = std::max(16, rect.height);
  session = std::make_unique<Session>(std::move(r.scene), std::move(r.model), r.probe, run,
                                      std::move(initial), threads);
  vo.chartDuration_s = fixedChartAxis ? session->duration_s() : 0;
  std::vector<PanelMesh> meshes;
  for (const RigidBody& b : session->model->bodies) meshes.push_back(b.mesh);
  try {
    view = std::make_unique<SceneView>(std::move(meshes), vo);
  } catch (const InputError& e) {  // an unknown camera preset in the scene
    vo.camera = "iso";
    meshes.clear();
    for (const RigidBody& b : session->model->bodies) meshes.push_back(b.mesh);
    view = std::make_unique<SceneView>(std::move(meshes), vo);
    errorTitle = "Cannot open the scene";
    errorMessage = e.what();
    openErrorPopup = true;
  }
  viewOptions = vo;
  version = 0;
  haveSnapshot = false;
  runRequested = run;
  runningWanted = run;
  pausedAtEnd = false;
  loadSeriesDirty = true;
  if (limitSpeed) session->worker->post({CommandKind::SetSpeedLimit, 1, speedLimit});
  window.setTitle("propice-gui - " + session->scene.name);
}

bool Viewer::Impl::atStart() const {
  return session && !runRequested && session->worker->stepsDone() == 0;
}

// Rebuilds the model for edited parameters off the render thread, debounced.
void Viewer::Impl::pollParameterBuild(double now) {
  if (pendingBuild.valid() &&
      pendingBuild.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    BuildResult r = pendingBuild.get();
    if (!r.error.empty()) {
      parameterError = r.error;
    } else if (atStart()) {
      parameterError.clear();
      install(std::move(r), false);
      log("rebuilt " + count(static_cast<double>(session->cost.particles)) + " particles");
    }
  }
  if (parametersDirty && !pendingBuild.valid() && now - parametersEditedAt >= kRebuildDelay_s &&
      !openedPath.empty()) {
    parametersDirty = false;
    std::vector<std::string> o = options.overrides;
    for (std::string& s : overridesFor(parameters, baseParameters, frame)) o.push_back(s);
    pendingBuild = std::async(std::launch::async, buildFromFile, openedPath, std::move(o));
  }
}

void Viewer::Impl::drawScenePicker() {
  ImGui::TextUnformatted("Scene");
  const std::string current =
      session ? session->scene.name + "  (" +
                    std::filesystem::path(session->scene.sourcePath).filename().string() + ")"
              : std::string("(none open)");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##scenes", current.c_str())) {
    if (sceneFiles.empty()) ImGui::TextDisabled("no scenes in %s", options.sceneDir.c_str());
    for (const std::string& f : sceneFiles) {
      const std::string label = std::filesystem::path(f).filename().string();
      if (ImGui::Selectable(label.c_str(), session && session->scene.sourcePath == f)) {
        openScene(f, false);
      }
    }
    ImGui::Separator();
    if (ImGui::Selectable("rescan the scene folder", false, ImGuiSelectableFlags_DontClosePopups)) {
      scanScenes();
    }
    ImGui::EndCombo();
  }
  ImGui::SetNextItemWidth(-60);
  const bool enter =
      ImGui::InputTextWithHint("##path", "path to a scene .toml", pathField, sizeof pathField,
                               ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open", ImVec2(-1, 0)) || enter) && pathField[0] != 0) {
    openScene(pathField, false);
  }
}

void Viewer::Impl::drawErrorDialog() {
  // One dialog for every title: ImGui names a popup by its title, with the "###" part as id.
  const std::string title =
      (errorTitle.empty() ? std::string("Cannot open the scene") : errorTitle) + "###error";
  if (openErrorPopup) {
    ImGui::OpenPopup(title.c_str());
    openErrorPopup = false;
  }
  const ImVec2 center(window.framebufferWidth() / 2.0f, window.framebufferHeight() / 2.0f);
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(760, 600));
  if (ImGui::BeginPopupModal(title.c_str(), nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 44);
    ImGui::TextUnformatted(errorMessage.c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    if (ImGui::Button("OK", ImVec2(120, 0)) ||
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace propice::gui
