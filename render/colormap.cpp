// Damage colours: viridis ramp and the damage lookup table.
#include "render/colormap.hpp"

#include <vtkLookupTable.h>

#include <algorithm>
#include <cmath>

namespace propice {

Rgb viridis(double t) {
  // Matplotlib's viridis sampled at t = 0, 1/8, ..., 1.
  static constexpr std::array<Rgb, 9> anchors = {{{0.267, 0.005, 0.329},
                                                  {0.278, 0.175, 0.483},
                                                  {0.230, 0.322, 0.546},
                                                  {0.173, 0.449, 0.558},
                                                  {0.128, 0.567, 0.551},
                                                  {0.153, 0.680, 0.506},
                                                  {0.369, 0.789, 0.383},
                                                  {0.678, 0.864, 0.190},
                                                  {0.993, 0.906, 0.144}}};
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(std::floor(t)));
  const double f = t - i;
  Rgb c{};
  for (int k = 0; k < 3; ++k) c[k] = anchors[i][k] * (1 - f) + anchors[i + 1][k] * f;
  return c;
}

vtkSmartPointer<vtkLookupTable> makeDamageLookupTable(double threshold) {
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  constexpr int kColors = 256;
  table->SetNumberOfTableValues(kColors);
  const double lo = std::clamp(threshold, 0.0, 0.99);
  table->SetTableRange(lo, 1.0);
  for (int i = 0; i < kColors; ++i) {
    const Rgb c = viridis(static_cast<double>(i) / (kColors - 1));
    table->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  table->SetBelowRangeColor(kIntactIceColor[0], kIntactIceColor[1], kIntactIceColor[2], 1.0);
  table->UseBelowRangeColorOn();
  table->Build();
  return table;
}

}  // namespace propice
