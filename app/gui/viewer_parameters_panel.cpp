// The Parameters tab: editing the scene's main parameters before a run, and the cost estimate
// of the model they give.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "app/gui/figure_format.hpp"
#include "app/gui/imgui_widgets.hpp"
#include "app/gui/viewer_impl.hpp"
#include "core/run/run_estimate.hpp"
#include "core/run/stepping_plan.hpp"

namespace propice::gui {

bool Viewer::Impl::editDouble(const char* label, double* v, double step, const char* format,
                              double lo, double hi) {
  ImGui::SetNextItemWidth(150);
  const bool changed = ImGui::InputDouble(label, v, step, step * 10, format);
  if (changed) {
    *v = std::clamp(*v, lo, hi);
    parametersDirty = true;
    parametersEditedAt = window.time();
  }
  return changed;
}

void Viewer::Impl::drawParameters() {
  if (!session) return;
  const bool editable = atStart();
  ImGui::BeginDisabled(!editable);
  editDouble("dx [mm]", &parameters.dx_mm, 0.1, "%.3f", 0.05, 100);
  helpMarker(
      "Lattice spacing of the ice particles. Halving dx gives 8x the particles and "
      "halves the stable time step: 16x the cost.");
  editDouble("horizon m = delta/dx", &parameters.horizonFactor, 0.1, "%.3f", 1.0, 6.0);
  helpMarker(
      "Peridynamic horizon in lattice spacings; 3.015 keeps the third shell of "
      "neighbours despite round-off.");
  editDouble("V_ice [m/s]", &parameters.iceSpeed_mps, 0.05, "%.3f", 0, 1e3);
  helpMarker("Feed speed of the ice block (along the scene's feed direction, -x for milling).");
  if (frame.hasBody) {
    editDouble("n [rev/s]", &parameters.rotationRate_rps, 1, "%.2f", -1e3, 1e3);
    helpMarker("Rotation rate of body 0 about its axis.");
  }
  if (frame.hasDepth) {
    editDouble("depth of cut h [mm]", &parameters.depth_mm, 1, "%.2f", -1e3, 1e3);
    helpMarker(
        "How far the blade tips reach into the block: tip radius minus the height "
        "of the block's lower face (moves ice.center.z).");
  }
  editDouble("dt safety factor", &parameters.safetyFactor, 0.05, "%.2f", 0.05, 1.0);
  helpMarker("dt = factor x the Silling-Askari stable step.");
  if (ImGui::Button("Back to the scene's values")) {
    parameters = baseParameters;
    parametersDirty = true;
    parametersEditedAt = window.time();
  }
  ImGui::EndDisabled();
  if (!editable) ImGui::TextDisabled("Reset (r) to edit the parameters.");
  if (parametersDirty || pendingBuild.valid()) ImGui::TextDisabled("rebuilding the model...");
  if (!parameterError.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(ImVec4(1, 0.45f, 0.4f, 1), "%s", parameterError.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Separator();
  drawCost();
}

void Viewer::Impl::drawCost() {
  const CostEstimate& c = session->cost;
  const double duration = session->duration_s();
  const double n = session->rotationRate();
  ImGui::TextUnformatted("Cost estimate");
  if (ImGui::BeginTable("cost", 2, ImGuiTableFlags_SizingStretchProp)) {
    auto row = [](const char* k, const std::string& v) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextUnformatted(k);
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(v.c_str());
    };
    row("particles", count(static_cast<double>(c.particles)));
    row("bonds", count(static_cast<double>(c.bonds)));
    row("dt", siTime(c.dt) + "  (bound " + siTime(session->model->time.stableBound) + ")");
    row("steps", count(static_cast<double>(c.steps)) + "  (" + siTime(duration) + " simulated)");
    row("bond updates", count(c.bondUpdates));
    row("expected wall time", siTime(c.expectedWallTime));
    row("memory", formatBytes(session->memoryEstimate_bytes));
    if (n != 0 && duration > 0) {
      row("per revolution", siTime(c.expectedWallTime / std::abs(n) / duration));
      const double measured = session->worker->stepsPerSecond();
      if (measured > 0) {
        row("measured / rev", siTime(1 / std::abs(n) / c.dt / measured));
      }
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("at %s bond updates/s (%d thread%s, %s)", count(c.assumedRate).c_str(),
                      session->threads, session->threads == 1 ? "" : "s", layoutName(c.stencil));
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("%s", session->why.c_str());
  ImGui::PopTextWrapPos();
}

}  // namespace propice::gui
