// Checkpoints from the viewer: saving the running scene's state (written by the worker between
// two steps, through the batch tool's writeCheckpoint) and opening one in place of the scene
// (readCheckpoint), with the path field and buttons of the Output tab. A checkpoint that
// cannot be read leaves the opened scene as it was and shows why.
#include <imgui.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/gui/viewer_impl.hpp"
#include "core/base/errors.hpp"
#include "core/run/checkpoint.hpp"
#include "core/run/probe_cache.hpp"

namespace propice::gui {

std::string Viewer::Impl::defaultCheckpointPath() const {
  // `propice resume FOLDER` reads FOLDER/checkpoint: the same name.
  return (std::filesystem::path(outputField) / "checkpoint").string();
}

void Viewer::Impl::saveCheckpoint() {
  if (!session || pendingSave.valid()) return;
  if (checkpointField[0] == 0) {
    std::snprintf(checkpointField, sizeof checkpointField, "%s", defaultCheckpointPath().c_str());
  }
  const std::string path = checkpointField;
  CheckpointRun run;
  run.threads = session->threads;
  run.options = {{"written_by", "propice-gui"}};
  auto at = std::make_shared<SavedCheckpoint>();
  savedAt = at;
  savingTo = path;
  pendingSave =
      session->worker->visit([path, run, at](const Model& model, const State& state, double) {
        const std::filesystem::path parent = std::filesystem::path(path).parent_path();
        if (!parent.empty()) std::filesystem::create_directories(parent);
        writeCheckpoint(path, model, state, run);
        at->step = state.step;
        at->time = state.time;
      });
  log("command checkpoint-save");
}

void Viewer::Impl::pollCheckpointSave() {
  if (!pendingSave.valid() ||
      pendingSave.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    return;
  }
  try {
    pendingSave.get();
    const SavedCheckpoint* at = savedAt.get();
    char line[1200];
    std::snprintf(line, sizeof line, "saved %s at step %llu, t = %.6g s", savingTo.c_str(),
                  static_cast<unsigned long long>(at->step), at->time);
    checkpointStatus = line;
    checkpointError.clear();
    log("checkpoint saved " + savingTo + " step=" + std::to_string(at->step));
  } catch (const std::exception& e) {
    checkpointError = std::string("cannot save the checkpoint: ") + e.what();
    std::fprintf(stderr, "%s\n", checkpointError.c_str());
    log("error " + checkpointError);
  }
}

// The checkpoint's scene replaces the opened one, paused at the checkpoint's step; anything
// wrong with the file (not a checkpoint, truncated, damaged, another version) keeps the
// opened scene and shows readCheckpoint's message in the dialog.
void Viewer::Impl::openCheckpoint(const std::string& path) {
  Checkpoint c;
  try {
    c = readCheckpoint(path);
  } catch (const std::exception& e) {
    errorTitle = "Cannot open the checkpoint";
    errorMessage = e.what();
    openErrorPopup = true;
    checkpointError = errorMessage;
    std::fprintf(stderr, "%s\n", errorMessage.c_str());
    log("error " + errorMessage);
    return;
  }
  const std::uint64_t step = c.state.step;
  const double time = c.state.time;
  BuildResult r;
  r.scene = c.model->scene;
  r.model = c.model;
  r.probe = cachedProbe(probeKeyOf(r.scene), defaultProbeCacheOptions());  // its cost estimate
  openedPath = r.scene.sourcePath;  // a parameter edit after Reset rebuilds from the file
  frame = frameOf(*r.model);
  baseParameters = parametersOf(r.scene, frame);
  parameters = baseParameters;
  parameterError.clear();
  parametersDirty = false;
  // The thread count it was stepped with continues it bit for bit (as `propice resume`);
  // OMP_NUM_THREADS chooses another.
  const char* env = std::getenv("OMP_NUM_THREADS");
  install(std::move(r), false, std::move(c.state), env && *env ? 0 : c.run.threads);
  runRequested = true;  // parameters stay locked: the model is the checkpoint's
  char line[1200];
  std::snprintf(line, sizeof line, "opened %s at step %llu, t = %.6g s", path.c_str(),
                static_cast<unsigned long long>(step), time);
  checkpointStatus = line;
  checkpointError.clear();
  log("checkpoint opened " + path + " step=" + std::to_string(step));
}

void Viewer::Impl::drawCheckpoint() {
  ImGui::TextUnformatted("Checkpoint");
  if (checkpointField[0] == 0) {
    std::snprintf(checkpointField, sizeof checkpointField, "%s", defaultCheckpointPath().c_str());
  }
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##checkpoint", checkpointField, sizeof checkpointField);
  ImGui::BeginDisabled(!session || pendingSave.valid());
  if (ImGui::Button("Save checkpoint (k)")) saveCheckpoint();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Open checkpoint (o)") && checkpointField[0] != 0) {
    openCheckpoint(checkpointField);
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("propice resume FOLDER continues FOLDER/checkpoint.");
  ImGui::PopTextWrapPos();
  if (!checkpointStatus.empty()) ImGui::TextWrapped("%s", checkpointStatus.c_str());
  if (!checkpointError.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", checkpointError.c_str());
    ImGui::PopTextWrapPos();
  }
}

}  // namespace propice::gui
