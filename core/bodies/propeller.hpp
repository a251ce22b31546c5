// Propeller geometry from standard drawing data (radial tables + section family) and its
// closed quadrilateral panel mesh. Geometry files: assets/propellers/*.toml.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/bodies/panels.hpp"

namespace propice {

// One row of the radial table.
struct RadialStation {
  double rR = 0;          // r/R [-]
  double chordD = 0;      // c/D [-]
  double pitchD = 0;      // P/D [-]
  double skewDeg = 0;     // skew angle theta_s [deg]
  double rakeD = 0;       // rake x_r/D [-]
  double thicknessC = 0;  // max thickness t/c [-]
  double camberC = 0;     // max camber f/c [-]
};

enum class SectionFamily { Naca66a08, Offsets };

// Face/back ordinates against distance from the leading edge s/c (the paper's notation),
// as fractions of the local maximum thickness (yFace <= 0 <= yBack at max thickness) when
// `scaledByThickness`, else as fractions of chord.
struct SectionOffsets {
  std::vector<double> sc;
  std::vector<double> yFace;
  std::vector<double> yBack;
  bool scaledByThickness = true;
};

struct PropellerGeometry {
  std::string name;
  std::string sourcePath;
  int blades = 0;
  double diameter = 0;     // D [m]
  double hubDiameter = 0;  // D_h [m]
  double hubLength = 0;    // axial length of the hub cylinder [m]
  SectionFamily family = SectionFamily::Naca66a08;
  SectionOffsets offsets;               // used when family == Offsets
  std::vector<RadialStation> stations;  // ascending r/R, first at the hub, last at the tip
  double minTipChordD = 0.02;           // tip chord floor (c/D) so the tip closes without slivers
};

// Reads a geometry file; throws InputError (file, key, allowed values) on bad input.
PropellerGeometry loadPropellerGeometry(const std::string& path);
// The same from the file's text; `path` names it in messages and becomes sourcePath.
PropellerGeometry parsePropellerGeometry(const std::string& tomlText, const std::string& path);

// Body-frame conventions of every propeller mesh (docs/propeller-format.md):
// - Shaft axis +x, propeller centre at the origin, blade 0's reference (generator) line along
//   +z; blade k is blade 0 turned by 2 pi k / Z right-handed about +x.
// - Right-handed blades: turning right-handed about +x (positive rotation rate) the leading
//   edges lead and the propeller gives thrust toward +x (it pushes water toward -x). At blade
//   0 the rotation moves the blade toward -y, so its leading edge is on its -y side and
//   forward (+x) of its trailing edge.
// - Face (pressure side) looks aft, toward -x; back (suction side) looks forward, toward +x.
//   Ice fed from +x meets the back and the leading edges first.
// - Skew theta_s > 0 moves a section's mid-chord back, against the rotation (skew-back);
//   rake x_r > 0 moves the generator line aft (toward -x).
// - At radius r a section lies on the cylinder of radius r with its nose-tail line along the
//   pitch helix, pitch angle phi = atan(P / (2 pi r)); ordinates are laid normal to that
//   helix in the developed (unrolled) cylinder, so a section keeps its true shape and area.

// The blade surface starts inside the hub, at (1 - kBladeRootInset) times the hub radius, with
// the hub station's section, so that blade and hub overlap instead of touching along a seam.
inline constexpr double kBladeRootInset = 0.05;

// Cross-field checks (table order, hub vs table, offsets, hub length covering the blade
// roots); throws InputError naming the key. loadPropellerGeometry calls it; call it yourself
// for a geometry built in code.
void validatePropellerGeometry(const PropellerGeometry& geometry);

// The radial table at r/R by monotone cubic interpolation (held constant below the first
// row), with the chord floored at minTipChordD.
RadialStation interpolateStation(const PropellerGeometry& geometry, double rR);

// A point of blade 0's surface in the body frame: the section at radius `radius` [m], s/c from
// its leading edge, ordinate y/c from the nose-tail line (positive toward the back).
Vec3 bladeSectionPoint(const PropellerGeometry& geometry, double radius, double sc, double yC);

// Radius of the innermost blade section (inside the hub) [m].
double bladeRootRadius(const PropellerGeometry& geometry);
// Smallest hub length that holds the blade roots with a margin of 0.01 D at each end [m].
double minimumHubLength(const PropellerGeometry& geometry);

// Where a panel sits on its blade (buildPropellerMesh layout). Blade b's panels are the
// contiguous range [b * bladePanelCount, (b + 1) * bladePanelCount); the hub's follow.
// Per blade: radialPanels + 1 spanwise strips (strip 0 lies inside the hub, between the root
// section and the hub radius; strips 1..radialPanels span hub to tip), each strip going round
// the section from the leading edge along the back to the trailing edge and back along the
// face (with a trailing-edge strip when the edge is blunt, a leading-edge strip when the
// nose is); then the tip cap, then the root cap, chordwisePanels panels each.
enum class BladePanelKind { Back, Face, TrailingEdge, LeadingEdge, TipCap, RootCap };
struct BladePanelInfo {
  BladePanelKind kind = BladePanelKind::Back;
  int strip = -1;       // spanwise strip (caps: -1)
  int chordIndex = -1;  // chordwise panel from the leading edge (edge strips: -1)
};
std::size_t bladePanelCount(const PropellerGeometry& geometry, int radialPanels,
                            int chordwisePanels);
BladePanelInfo bladePanelInfo(const PropellerGeometry& geometry, int radialPanels,
                              int chordwisePanels, std::size_t panelInBlade);

// Figures that follow from the geometry, checked by tests and shown by `propice inspect`.
struct PropellerFigures {
  std::size_t panelsPerBlade = 0;
  std::size_t hubPanels = 0;
  double bladeSurfaceArea = 0;  // wetted area of one blade, both sides [m^2]
                                // (panels outside the hub: face, back, edge strips, tip cap)
  // EAR from the panels (Z * expanded blade area / disk area): the face panels outside the
  // hub projected onto the local pitch helicoid, whose area element is dr times arc length
  // along the helix, i.e. the expanded chord times dr.
  double expandedAreaRatio = 0;
  double expandedAreaRatioTable = 0;  // EAR from integrating the (floored) chord, hub to tip
  double bladeVolume = 0;             // one blade, divergence theorem [m^3]
  double bladeVolumeSections = 0;     // one blade, integral of section areas, root to tip [m^3]
};

// Builds a closed panel mesh in the body frame: shaft axis +x, propeller centre at the
// origin, blade 0's reference line along +z. Each blade: radialPanels x chordwisePanels on
// face and on back (cosine spacing chordwise), closed at the tip; the hub is a closed
// panelled cylinder. Groups: "blade 1".."blade Z", "hub".
// Spanwise spacing is cosine (refined at hub and tip). radialPanels in [2, 400],
// chordwisePanels in [3, 400]. The mesh's derived data is computed.
PanelMesh buildPropellerMesh(const PropellerGeometry& geometry, int radialPanels,
                             int chordwisePanels);

PropellerFigures propellerFigures(const PropellerGeometry& geometry, const PanelMesh& mesh,
                                  int radialPanels, int chordwisePanels);

}  // namespace propice
