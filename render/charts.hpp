// Charts: off-screen 2-D charts (vtkChartXY) for studies: scatter with point labels, lines,
// log axes, legend; and image montages. Draws only what it is given; no physics here.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/frame_writer.hpp"

namespace propice {

class RenderContext;

struct ChartSeries {
  enum class Style { Points, Line, LinePoints };
  std::string name;  // legend entry; empty: not in the legend
  std::vector<double> x, y;
  std::vector<std::string> labels;  // optional, one per point, drawn beside it
  Style style = Style::Points;
  std::array<unsigned char, 3> color = {0, 114, 178};  // Okabe–Ito blue
  int marker = 4;                                      // vtkPlotPoints: 1 cross .. 5 diamond
  double markerSize = 10;                              // [px]
  double lineWidth = 2;                                // [px]
  bool dashed = false;
};

struct ChartSpec {
  std::string title;
  std::string xLabel, yLabel;
  bool logX = false, logY = false;
  std::optional<std::array<double, 2>> xRange, yRange;  // data units (not log10)
  std::vector<ChartSeries> series;
  std::vector<std::string> notes;  // text lines in the lower right corner
  int width = 1200, height = 800;  // [px]
};

// Okabe–Ito palette (colour-vision-deficiency safe), cycled by index.
std::array<unsigned char, 3> chartColor(std::size_t index);

// Renders `spec` through `context` (made current and resized to the chart) and returns it.
Image drawChart(const ChartSpec& spec, RenderContext& context);

// Tiles in rows of `columns`, `gap` px of `background` between and around them; tiles may
// differ in size (each cell is as large as the largest tile).
Image composeMontage(const std::vector<Image>& tiles, int columns, int gap = 8,
                     std::array<unsigned char, 3> background = {255, 255, 255});

}  // namespace propice
