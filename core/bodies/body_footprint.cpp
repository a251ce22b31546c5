// The panel counts of the mesh generators, written out in double (the generators' own loops
// are the reference; tests/test_primitives.cpp holds the two together), and the contact grid's
// cells over the body's bounding sphere.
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
  double boundingRadius = 0;
  const double n = spec.resolution;
  switch (spec.shape) {
    case BodyShape::Sphere:
      f.panels = n * std::max(2.0, std::floor(n / 2));
      boundingRadius = 1.1 * spec.radius;  // the polyhedron's vertices lie a little outside
      break;
    case BodyShape::Box: {
      const double h = spec.boxSize.maxCoeff() / n;
      double c[3];
      for (int a = 0; a < 3; ++a) c[a] = std::max(1.0, std::ceil(spec.boxSize[a] / h - 1e-9));
      f.panels = 2 * (c[0] * c[1] + c[1] * c[2] + c[0] * c[2]);
      boundingRadius = 0.5 * spec.boxSize.norm();
      break;
    }
    case BodyShape::Cylinder: {
      const double h = 2 * std::numbers::pi * spec.radius / n;
      f.panels = cylinderPanels(n, std::max(1.0, std::round(spec.length / h)),
                                std::max(1.0, std::round(spec.radius / h)));
      boundingRadius = 1.1 * std::hypot(spec.radius, 0.5 * spec.length);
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
      boundingRadius = std::hypot(0.5 * g.diameter, 0.5 * g.hubLength + g.diameter);
      break;
    }
  }
  // makeRigidBody: cells of max(2 dx, R / 64) over the mesh's box, at most the sphere's cube.
  const double cell = std::max(2 * dx, boundingRadius / 64);
  f.gridCells = std::pow(std::max(1.0, std::ceil(2 * boundingRadius / cell)), 3);
  return f;
}

}  // namespace propice
