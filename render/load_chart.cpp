// The load chart: its plots, axes and legend, and each update's rows and axis ranges.
#include "render/load_chart.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkContextScene.h>
#include <vtkFloatArray.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace propice {
namespace {

constexpr std::size_t kMaxChartSamples = 1500;

}  // namespace

void LoadChart::build(vtkRenderer* renderer) {
  // Fx on the left axis, Mx on the right, current time as a dashed marker.
  vtkNew<vtkFloatArray> t, fx, mx;
  t->SetName("time");
  fx->SetName("Fx [N]");
  mx->SetName("Mx [N m]");
  loads_->AddColumn(t);
  loads_->AddColumn(fx);
  loads_->AddColumn(mx);
  vtkNew<vtkFloatArray> mt, my;
  mt->SetName("marker time");
  my->SetName("now");
  marker_->AddColumn(mt);
  marker_->AddColumn(my);
  loads_->SetNumberOfRows(0);
  marker_->SetNumberOfRows(0);

  fxPlot_ = chart_->AddPlot(vtkChart::LINE);
  fxPlot_->SetInputData(loads_, 0, 1);
  fxPlot_->SetColor(0, 114, 178, 255);  // Okabe–Ito blue
  fxPlot_->SetWidth(2.0);
  mxPlot_ = chart_->AddPlot(vtkChart::LINE);
  mxPlot_->SetInputData(loads_, 0, 2);
  mxPlot_->SetColor(230, 159, 0, 255);  // Okabe–Ito orange
  mxPlot_->SetWidth(2.0);
  chart_->SetPlotCorner(mxPlot_, 1);
  markerPlot_ = chart_->AddPlot(vtkChart::LINE);
  markerPlot_->SetInputData(marker_, 0, 1);
  markerPlot_->SetColor(60, 60, 60, 255);
  markerPlot_->SetWidth(1.5);
  markerPlot_->GetPen()->SetLineType(vtkPen::DASH_LINE);
  markerPlot_->SetLabel("now");
  // Outside the plot, right of the Mx axis: inside it, the legend hid the newest samples
  // whenever the run was half done (the "now" line crossed under it mid-run).
  chart_->SetShowLegend(true);
  chart_->GetLegend()->SetInline(false);
  chart_->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart_->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart_->GetAxis(vtkAxis::LEFT)->SetTitle("Fx [N]");
  chart_->GetAxis(vtkAxis::RIGHT)->SetTitle("Mx [N m]");
  chart_->GetAxis(vtkAxis::BOTTOM)->SetTitle("time [ms]");
  chart_->SetAutoSize(true);
  actor_->GetScene()->AddItem(chart_);
  renderer->AddActor(actor_);
}

void LoadChart::applyFontScale(double scale) {
  for (int a : {vtkAxis::LEFT, vtkAxis::RIGHT, vtkAxis::BOTTOM}) {
    vtkAxis* axis = chart_->GetAxis(a);
    axis->GetTitleProperties()->SetFontSize(static_cast<int>(std::lround(15 * scale)));
    axis->GetLabelProperties()->SetFontSize(static_cast<int>(std::lround(13 * scale)));
  }
  chart_->GetLegend()->SetLabelSize(static_cast<int>(std::lround(14 * scale)));
}

void LoadChart::setVisibility(bool visible) {
  actor_->SetVisibility(visible);
}

void LoadChart::update(const Snapshot& s, const ViewOptions& options) {
  if (!options.showChart) return;
  const auto& h = s.loadHistory;
  const std::size_t total = h.size();
  double tMax = std::max(s.time_s, total ? h.back().time_s : 0.0);
  // A rolling window starts at the first sample inside it; the whole history at 0.
  const bool rolling = options.chartWindow_s > 0;
  const double windowStart = rolling ? tMax - options.chartWindow_s : -1e300;
  const auto first = static_cast<std::size_t>(
      std::lower_bound(h.begin(), h.end(), windowStart,
                       [](const LoadSample& a, double t) { return a.time_s < t; }) -
      h.begin());
  const std::size_t shown = total - first;
  const std::size_t stride =
      std::max<std::size_t>(1, (shown + kMaxChartSamples - 1) / kMaxChartSamples);
  const bool ms = std::max(tMax, rolling ? 0.0 : options.chartDuration_s) < 1.0;
  const double tScale = ms ? 1e3 : 1.0;
  chart_->GetAxis(vtkAxis::BOTTOM)->SetTitle(ms ? "time [ms]" : "time [s]");

  std::vector<std::size_t> rows;
  for (std::size_t i = first; i < total; i += stride) rows.push_back(i);
  if (shown && rows.back() != total - 1) rows.push_back(total - 1);
  loads_->SetNumberOfRows(static_cast<vtkIdType>(rows.size()));
  auto* t = vtkFloatArray::SafeDownCast(loads_->GetColumn(0));
  auto* fx = vtkFloatArray::SafeDownCast(loads_->GetColumn(1));
  auto* mx = vtkFloatArray::SafeDownCast(loads_->GetColumn(2));
  double fxLo = 0, fxHi = 0, mxLo = 0, mxHi = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const LoadSample& sample = h[rows[r]];
    Wrench w;
    if (!sample.bodies.empty()) w = sample.bodies.front().total;
    const auto row = static_cast<vtkIdType>(r);
    t->SetValue(row, static_cast<float>(sample.time_s * tScale));
    fx->SetValue(row, static_cast<float>(w.force.x()));
    mx->SetValue(row, static_cast<float>(w.moment.x()));
    fxLo = std::min(fxLo, w.force.x());
    fxHi = std::max(fxHi, w.force.x());
    mxLo = std::min(mxLo, w.moment.x());
    mxHi = std::max(mxHi, w.moment.x());
  }
  if (fxHi - fxLo <= 0) fxHi = fxLo + 1;
  if (mxHi - mxLo <= 0) mxHi = mxLo + 1;
  // Both value axes span their data (and zero) with a margin; VTK's automatic range does
  // not follow data that change after the first render.
  auto fitAxis = [&](int which, double lo, double hi) {
    vtkAxis* axis = chart_->GetAxis(which);
    const double pad = 0.08 * (hi - lo);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(lo - pad, hi + pad);
  };
  fitAxis(vtkAxis::LEFT, fxLo, fxHi);
  fitAxis(vtkAxis::RIGHT, mxLo, mxHi);
  loads_->Modified();
  fxPlot_->SetVisible(rows.size() >= 2);
  mxPlot_->SetVisible(rows.size() >= 2);

  marker_->SetNumberOfRows(2);
  auto* mt = vtkFloatArray::SafeDownCast(marker_->GetColumn(0));
  auto* my = vtkFloatArray::SafeDownCast(marker_->GetColumn(1));
  mt->SetValue(0, static_cast<float>(s.time_s * tScale));
  mt->SetValue(1, static_cast<float>(s.time_s * tScale));
  my->SetValue(0, static_cast<float>(fxLo));
  my->SetValue(1, static_cast<float>(fxHi));
  marker_->Modified();
  markerPlot_->SetVisible(rows.size() >= 2);

  // Fixed range from 0 to the current time (at least one sample interval) keeps the marker
  // at the right edge as the run advances.
  vtkAxis* bottom = chart_->GetAxis(vtkAxis::BOTTOM);
  bottom->SetBehavior(vtkAxis::FIXED);
  const double tFirst = shown ? h[first].time_s : 0.0;
  double lo = std::min(rolling ? std::max(windowStart, tFirst) : tFirst, s.time_s) * tScale;
  double hi = (rolling ? tMax : std::max(tMax, options.chartDuration_s)) * tScale;
  if (hi - lo <= 0) hi = lo + 1e-3 * tScale;
  bottom->SetRange(lo, hi);
  chart_->Update();
}

std::array<double, 2> LoadChart::timeAxis() const {
  vtkAxis* bottom = chart_->GetAxis(vtkAxis::BOTTOM);
  return {bottom->GetMinimum(), bottom->GetMaximum()};
}

}  // namespace propice
