// The panel counts of the mesh generators, written out in double (the generators' own loops
// are the reference; tests/test_primitives.cpp holds the two together), and the contact grid's
// cells over a box a little larger than the mesh's.
#include "core/bodies/body_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/bodies/propeller.hpp"

namespace propice {

namespace {

// cylinderMesh(radius, length, around, axial, capRings): the side and two caps.
double cylinderPanels(double around, double axial, double capRings) {
  return around * axial + 2 * around * capRings;
}

}  // namespace

BodyFootprint bodyFootprint(const BodySpec& spec, double dx) {
  BodyFootprint f;
  Vec3 box = Vec3::Zero();  // the mesh's bounding box, a little generous
  const double n = spec.resolution;
  switch (spec.shape) {
    case BodyShape::Sphere:
      f.panels = n * std::max(2.0, std::floor(n / 2));
      box = Vec3::Constant(2.2 * spec.radius);  // the polyhedron's vertices lie a little outside
      break;
    case BodyShape::Box: {
      const double h = spec.boxSize.maxCoeff() / n;
      double c[3];
      for (int a = 0; a < 3; ++a) c[a] = std::max(1.0, std::ceil(spec.boxSize[a] / h - 1e-9));
      f.panels = 2 * (c[0] * c[1] + c[1] * c[2] + c[0] * c[2]);
      box = spec.boxSize;
      break;
    }
    case BodyShape::Cylinder: {
      const double h = 2 * std::numbers::pi * spec.radius / n;
      f.panels = cylinderPanels(n, std::max(1.0, std::round(spec.length / h)),
                                std::max(1.0, std::round(spec.radius / h)));
      box = Vec3(spec.length, 2.2 * spec.radius, 2.2 * spec.radius);
      break;
    }
    case BodyShape::Propeller: {
      const PropellerGeometry g = loadPropellerGeometry(spec.geometryFile);
      f.panels = g.blades *
                 static_cast<double>(bladePanelCount(g, spec.radialPanels, spec.chordwisePanels));
      // The hub as buildPropellerMesh makes it.
      const double rHub = 0.5 * g.hubDiameter;
      const double around = std::max(32, 4 * spec.chordwisePanels);
      const double step = 2 * std::numbers::pi * rHub / around;
      f.panels += cylinderPanels(around, std::max(2.0, std::ceil(g.hubLength / (4 * step))),
                                 std::max(1.0, std::round(rHub / (4 * step))));
      // Along the shaft the hub, or the blades' pitch, rake and skew: within half a diameter
      // for the usual pitch and rake (0.12 m of the ice-class propeller's 0.3 m diameter).
      box = Vec3(std::max(g.hubLength, 0.5 * g.diameter), g.diameter, g.diameter);
      break;
    }
  }
  // makeRigidBody: cells of max(2 dx, R / 64) over the mesh's box, R the bounding radius.
  const double cell = std::max(2 * dx, 0.5 * box.norm() / 64);
  f.gridCells = 1;
  for (int a = 0; a < 3; ++a) f.gridCells *= std::max(1.0, std::ceil(box[a] / cell));
  return f;
}

}  // namespace propice
