// Damage colours: intact ice in one calm light grey, damage in viridis (colour-blind safe,
// perceptually uniform), detached fragments in a colour outside viridis (vermillion).
#pragma once
#include <vtkSmartPointer.h>

#include <array>

class vtkLookupTable;

namespace propice {

using Rgb = std::array<double, 3>;  // components in [0,1]

inline constexpr Rgb kIntactIceColor = {0.78, 0.82, 0.86};
inline constexpr Rgb kDetachedColor = {0.84, 0.37, 0.0};  // Okabe–Ito vermillion
inline constexpr Rgb kBodyColor = {0.72, 0.53, 0.30};     // bronze
inline constexpr Rgb kHubColor = {0.55, 0.42, 0.28};

// Viridis at t in [0,1] (piecewise linear through 9 published anchor colours).
Rgb viridis(double t);

// Lookup table over damage [threshold, 1] with viridis; damage below threshold takes the
// below-range colour kIntactIceColor, so intact ice reads as one colour.
vtkSmartPointer<vtkLookupTable> makeDamageLookupTable(double threshold);

}  // namespace propice
