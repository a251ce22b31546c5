// Charts: ChartSpec -> vtkChartXY in a vtkContextActor, rendered through a RenderContext.
#include "render/charts.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkContextScene.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/render_context.hpp"
#include "render/vtk_messages.hpp"

namespace propice {

namespace {

// Points that also draw a text label beside each marker. The painter's transform maps plot
// coordinates (log10 of the data on a log axis) to pixels; text is drawn unscaled there.
class LabelledPoints : public vtkPlotPoints {
 public:
  static LabelledPoints* New();
  vtkTypeMacro(LabelledPoints, vtkPlotPoints);

  bool Paint(vtkContext2D* painter) override {
    if (!vtkPlotPoints::Paint(painter)) return false;
    vtkNew<vtkTextProperty> text;
    text->SetFontSize(fontSize);
    text->SetColor(0.15, 0.15, 0.15);
    text->SetJustificationToLeft();
    text->SetVerticalJustificationToBottom();
    painter->ApplyTextProp(text);
    const bool logX = GetXAxis() && GetXAxis()->GetLogScaleActive();
    const bool logY = GetYAxis() && GetYAxis()->GetLogScaleActive();
    for (std::size_t i = 0; i < labels.size() && i < xs.size(); ++i) {
      const double x = logX ? std::log10(xs[i]) : xs[i];
      const double y = logY ? std::log10(ys[i]) : ys[i];
      painter->DrawString(static_cast<float>(x), static_cast<float>(y), "  " + labels[i]);
    }
    return true;
  }

  std::vector<std::string> labels;
  std::vector<double> xs, ys;
  int fontSize = 14;

 protected:
  LabelledPoints() = default;
  ~LabelledPoints() override = default;
};
vtkStandardNewMacro(LabelledPoints);

vtkSmartPointer<vtkTable> makeTable(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::string& name) {
  vtkNew<vtkDoubleArray> cx, cy;
  cx->SetName("x");
  cy->SetName(name.empty() ? "y" : name.c_str());
  auto table = vtkSmartPointer<vtkTable>::New();
  table->AddColumn(cx);
  table->AddColumn(cy);
  table->SetNumberOfRows(static_cast<vtkIdType>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    table->SetValue(static_cast<vtkIdType>(i), 0, x[i]);
    table->SetValue(static_cast<vtkIdType>(i), 1, y[i]);
  }
  return table;
}

// Breaks note lines that would run past the right edge: at the last "; " or space before the
// limit, else hard. The limit is a conservative character count for the 16 px notes font
// (about 8 px a character, 16 px margin each side).
std::vector<std::string> wrapNotes(const std::vector<std::string>& notes, int width) {
  const std::size_t limit = static_cast<std::size_t>(std::max(20, (width - 32) / 8));
  std::vector<std::string> out;
  for (std::string rest : notes) {
    while (rest.size() > limit) {
      std::size_t cut = rest.rfind("; ", limit);
      std::size_t skip = 2;
      if (cut == std::string::npos || cut < limit / 2) {
        cut = rest.rfind(' ', limit);
        skip = 1;
      }
      if (cut == std::string::npos || cut <= 2) {  // not inside the continuation indent
        cut = limit;
        skip = 0;
      }
      out.push_back(rest.substr(0, skip == 2 ? cut + 1 : cut));  // keep the ';'
      const std::size_t next = rest.find_first_not_of(' ', cut + skip);
      rest = next == std::string::npos ? std::string() : rest.substr(next);
      if (!rest.empty()) rest = "  " + rest;  // continuation indent
    }
    out.push_back(rest);
  }
  return out;
}

}  // namespace

std::array<unsigned char, 3> chartColor(std::size_t index) {
  static const std::array<std::array<unsigned char, 3>, 7> palette = {{{0, 114, 178},
                                                                       {213, 94, 0},
                                                                       {0, 158, 115},
                                                                       {204, 121, 167},
                                                                       {230, 159, 0},
                                                                       {86, 180, 233},
                                                                       {0, 0, 0}}};
  return palette[index % palette.size()];
}

Image drawChart(const ChartSpec& spec, RenderContext& context) {
  installVtkMessageFilter();
  context.resize(spec.width, spec.height);
  context.makeCurrent();

  vtkNew<vtkGenericOpenGLRenderWindow> window;
  window->SetOwnContext(false);
  window->SetMultiSamples(0);
  window->SetOffScreenRendering(false);
  window->SetSize(spec.width, spec.height);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  window->AddRenderer(renderer);

  const std::vector<std::string> noteLines = wrapNotes(spec.notes, spec.width);
  const int notesHeight = noteLines.empty() ? 0 : 12 + 20 * static_cast<int>(noteLines.size());
  vtkNew<vtkContextActor> actor;
  vtkNew<vtkChartXY> chart;
  chart->SetAutoSize(false);
  chart->SetSize(vtkRectf(0, static_cast<float>(notesHeight), static_cast<float>(spec.width),
                          static_cast<float>(spec.height - notesHeight)));
  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(22);
  chart->GetTitleProperties()->SetBold(true);
  chart->SetShowLegend(true);
  chart->GetLegend()->SetLabelSize(16);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);

  vtkAxis* xAxis = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* yAxis = chart->GetAxis(vtkAxis::LEFT);
  xAxis->SetTitle(spec.xLabel);
  yAxis->SetTitle(spec.yLabel);
  for (vtkAxis* a : {xAxis, yAxis}) {
    a->GetTitleProperties()->SetFontSize(18);
    a->GetLabelProperties()->SetFontSize(15);
  }
  xAxis->SetLogScale(spec.logX);
  yAxis->SetLogScale(spec.logY);

  std::vector<vtkSmartPointer<vtkTable>> tables;  // kept alive until the render
  for (const ChartSeries& s : spec.series) {
    std::vector<double> x, y;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((spec.logX && s.x[i] <= 0) || (spec.logY && s.y[i] <= 0)) continue;
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
      labels.push_back(i < s.labels.size() ? s.labels[i] : std::string());
    }
    if (x.empty()) continue;
    tables.push_back(makeTable(x, y, s.name));
    vtkSmartPointer<vtkPlotPoints> plot;
    // A line of one point (the others off a log axis) is drawn as a marker: vtkPlotLine
    // would print "Attempted to paint a line with <2 points" and draw nothing.
    if (s.style == ChartSeries::Style::Points || x.size() < 2) {
      auto labelled = vtkSmartPointer<LabelledPoints>::New();
      if (!s.labels.empty()) {
        labelled->labels = labels;
        labelled->xs = x;
        labelled->ys = y;
      }
      plot = labelled;
    } else {
      plot = vtkSmartPointer<vtkPlotLine>::New();
    }
    chart->AddPlot(plot);
    plot->SetInputData(tables.back(), 0, 1);
    plot->SetColor(s.color[0], s.color[1], s.color[2], 255);
    plot->SetWidth(static_cast<float>(s.lineWidth));
    plot->SetLabel(s.name);
    plot->SetLegendVisibility(!s.name.empty());
    plot->SetMarkerSize(static_cast<float>(s.markerSize));
    plot->SetMarkerStyle(s.style == ChartSeries::Style::Line ? vtkPlotPoints::NONE : s.marker);
    if (s.dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
  }
  if (spec.xRange) {
    xAxis->SetBehavior(vtkAxis::FIXED);
    xAxis->SetUnscaledRange((*spec.xRange)[0], (*spec.xRange)[1]);
  }
  if (spec.yRange) {
    yAxis->SetBehavior(vtkAxis::FIXED);
    yAxis->SetUnscaledRange((*spec.yRange)[0], (*spec.yRange)[1]);
  }
  actor->GetScene()->AddItem(chart);
  renderer->AddActor(actor);

  vtkNew<vtkTextActor> notes;
  if (!noteLines.empty()) {
    std::string text;
    for (const std::string& line : noteLines) text += (text.empty() ? "" : "\n") + line;
    notes->SetInput(text.c_str());
    notes->GetTextProperty()->SetFontSize(16);
    notes->GetTextProperty()->SetColor(0.2, 0.2, 0.2);
    notes->GetTextProperty()->SetVerticalJustificationToBottom();
    notes->SetDisplayPosition(16, 8);
    renderer->AddActor2D(notes);
  }

  window->SetReadyForRendering(true);
  window->SetIsCurrent(true);
  window->InitializeFromCurrentContext();
  window->SetIsCurrent(true);
  window->SetFrameBlitModeToNoBlit();
  chart->Update();
  window->Render();
  FrameWriter writer;
  Image image = writer.capture(window);
  window->Finalize();
  return image;
}

Image composeMontage(const std::vector<Image>& tiles, int columns, int gap,
                     std::array<unsigned char, 3> background) {
  if (tiles.empty()) throw std::runtime_error("composeMontage: no tiles");
  columns = std::max(1, std::min<int>(columns, static_cast<int>(tiles.size())));
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  int cellW = 0, cellH = 0;
  for (const Image& t : tiles) {
    cellW = std::max(cellW, t.width);
    cellH = std::max(cellH, t.height);
  }
  Image out;
  out.width = columns * cellW + (columns + 1) * gap;
  out.height = rows * cellH + (rows + 1) * gap;
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  for (std::size_t p = 0; p < out.rgb.size(); p += 3) {
    out.rgb[p] = background[0];
    out.rgb[p + 1] = background[1];
    out.rgb[p + 2] = background[2];
  }
  for (std::size_t k = 0; k < tiles.size(); ++k) {
    const Image& t = tiles[k];
    const int col = static_cast<int>(k) % columns, row = static_cast<int>(k) / columns;
    const int x0 = gap + col * (cellW + gap), y0 = gap + row * (cellH + gap);
    for (int y = 0; y < t.height; ++y) {
      const std::uint8_t* src = t.pixel(0, y);
      std::uint8_t* dst = &out.rgb[3 * (static_cast<std::size_t>(y0 + y) * out.width +
                                        static_cast<std::size_t>(x0))];
      std::copy(src, src + 3 * static_cast<std::size_t>(t.width), dst);
    }
  }
  return out;
}

}  // namespace propice
