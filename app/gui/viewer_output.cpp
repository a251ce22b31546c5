// Output: screenshots of the window and recorded frames of the 3D view (PNG), and the Output
// tab that sets their folder (and holds the checkpoint's controls, viewer_checkpoint.cpp).
#include <imgui.h>

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "app/gui/viewer_impl.hpp"
#include "render/frame_writer.hpp"

namespace propice::gui {

namespace {

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

}  // namespace

void Viewer::Impl::toggleRecording() {
  if (recording) {
    recording = false;
    log("record off");
    return;
  }
  recordDir = (std::filesystem::path(outputField) / ("frames-" + timestamp())).string();
  std::error_code ec;
  std::filesystem::create_directories(recordDir, ec);
  if (ec) {
    outputError = "cannot create " + recordDir + ": " + ec.message();
    return;
  }
  recordedFrames = 0;
  recording = true;
  log("record on " + recordDir);
}

void Viewer::Impl::drawOutput() {
  ImGui::TextUnformatted("Folder for screenshots and frames");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##out", outputField, sizeof outputField);
  if (ImGui::Button("Screenshot (c)")) screenshotRequested = true;
  ImGui::SameLine();
  if (ImGui::Button(recording ? "Stop recording (v)" : "Record frames (v)")) toggleRecording();
  if (!lastScreenshot.empty()) ImGui::TextWrapped("saved %s", lastScreenshot.c_str());
  if (recording || recordedFrames > 0) {
    ImGui::TextWrapped("%s %ld frames to %s", recording ? "recording:" : "recorded", recordedFrames,
                       recordDir.c_str());
  }
  ImGui::TextDisabled("Frames are the 3D view, one PNG per new simulation state.");
  if (!outputError.empty())
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", outputError.c_str());
  ImGui::Separator();
  drawCheckpoint();
}

void Viewer::Impl::writeOutputs() {
  if (screenshotRequested) {
    screenshotRequested = false;
    const std::string path =
        (std::filesystem::path(outputField) / ("propice-gui-" + timestamp() + ".png")).string();
    saveScreenshot(path);
  }
  if (recording && freshFrame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.png", recordedFrames);
    try {
      writePng(window.readPixels(sceneRect()), (std::filesystem::path(recordDir) / name).string());
      ++recordedFrames;
    } catch (const std::exception& e) {
      outputError = e.what();
      recording = false;
    }
  }
}

bool Viewer::Impl::saveScreenshot(const std::string& path) {
  try {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    writePng(window.readPixels(), path);
    lastScreenshot = path;
    outputError.clear();
    log("screenshot " + path);
    return true;
  } catch (const std::exception& e) {
    outputError = std::string("screenshot failed: ") + e.what();
    std::fprintf(stderr, "%s\n", outputError.c_str());
    return false;
  }
}

}  // namespace propice::gui
