// Keyboard and mouse: shortcuts, orbit / pan / zoom of the 3D view, and the help window that
// lists them.
#include <imgui.h>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/viewer_impl.hpp"

namespace propice::gui {

namespace {

const char* const kShortcuts[][2] = {
    {"space", "run / pause"},
    {"s", "one step (shift+s: 10 steps)"},
    {"r", "reset to t = 0"},
    {"c", "screenshot (PNG of the window)"},
    {"v", "record frames on / off"},
    {"k", "save a checkpoint (Output tab's path)"},
    {"o", "open the checkpoint at that path"},
    {"t", "teaching panel on / off"},
    {"f", "freeze / unfreeze the 3D view"},
    {"h", "this help"},
    {"left drag", "orbit"},
    {"shift+left or middle drag", "pan"},
    {"right drag, wheel", "zoom"},
};

}  // namespace

void Viewer::Impl::handle(const std::vector<InputEvent>& events) {
  for (const InputEvent& e : events) {
    switch (e.kind) {
      case InputEvent::Kind::Key:
        key(e);
        break;
      case InputEvent::Kind::Drag:
        drag(e);
        break;
      case InputEvent::Kind::Scroll:
        if (view) {
          view->dolly(std::pow(1.1, e.scroll));
          renderDirty = true;
        }
        break;
    }
  }
}

void Viewer::Impl::key(const InputEvent& e) {
  switch (e.key) {
    case ' ':
      runPause();
      break;
    case 's':
      stepOnce(e.shift ? 10 : 1);
      break;
    case 'r':
      reset();
      break;
    case 'c':
      screenshotRequested = true;
      break;
    case 'v':
      toggleRecording();
      break;
    case 'k':
      saveCheckpoint();
      break;
    case 'o':
      if (checkpointField[0] == 0) {
        std::snprintf(checkpointField, sizeof checkpointField, "%s",
                      defaultCheckpointPath().c_str());
      }
      openCheckpoint(checkpointField);
      break;
    case 't':
      teaching = !teaching;
      break;
    case 'f':
      frozen = !frozen;
      renderDirty = true;
      break;
    case 'h':
      showHelp = !showHelp;
      break;
    case 27:
      showHelp = false;
      break;
    default:
      break;
  }
}

void Viewer::Impl::drag(const InputEvent& e) {
  if (!view) return;
  if (e.button == 2 || (e.button == 0 && e.shift)) {
    pan(e.dx, e.dy);
  } else if (e.button == 0) {
    view->orbit(-0.4 * e.dx, 0.4 * e.dy);
  } else if (e.button == 1) {
    view->dolly(std::pow(1.01, -e.dy));
  }
  renderDirty = true;
}

// Moves camera and focal point in the view plane so the scene follows the cursor.
void Viewer::Impl::pan(double dx_px, double dy_px) {
  vtkCamera* cam = view->camera();
  double pos[3], focal[3], up[3];
  cam->GetPosition(pos);
  cam->GetFocalPoint(focal);
  cam->GetViewUp(up);
  const Vec3 p(pos[0], pos[1], pos[2]), f(focal[0], focal[1], focal[2]);
  const Vec3 viewUp = Vec3(up[0], up[1], up[2]).normalized();
  const Vec3 forward = (f - p).normalized();
  const Vec3 right = forward.cross(viewUp).normalized();
  const double distance = (f - p).norm();
  const double worldPerPixel =
      2 * distance * std::tan(cam->GetViewAngle() * M_PI / 360) / std::max(1, window.height());
  const Vec3 shift = (-dx_px * right + dy_px * viewUp) * worldPerPixel;
  cam->SetPosition(pos[0] + shift.x(), pos[1] + shift.y(), pos[2] + shift.z());
  cam->SetFocalPoint(focal[0] + shift.x(), focal[1] + shift.y(), focal[2] + shift.z());
  view->sceneRenderer()->ResetCameraClippingRange();
}

void Viewer::Impl::drawHelp() {
  if (!showHelp) return;
  const ImVec2 center(kPanelWidth + (window.framebufferWidth() - kPanelWidth) / 2,
                      window.framebufferHeight() / 2.0f);
  ImGui::SetNextWindowPos(center, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin(
      "Keyboard and mouse (h closes)", &showHelp,
      ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse);
  if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const auto& k : kShortcuts) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(ImVec4(1, 0.85f, 0.4f, 1), "%s", k[0]);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(k[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

}  // namespace propice::gui
