// How large a body's mesh will be, from its spec alone: the panels its generator makes and the
// cells of its contact grid, so that the run estimate can count a body's memory (and refuse a
// mesh of billions of panels, as a cylinder of radius 1e-9 m and length 100 m would ask for)
// before anything is built.
#pragma once
#include "core/scene/scene.hpp"

namespace propice {

struct BodyFootprint {
  // In double: an absurd spec gives a large number, never an integer overflow.
  double panels = 0;
  double gridCells = 0;  // PanelGrid cells (core/bodies/panel_grid.hpp)
};

// The counts sphereMesh, boxMesh, cylinderMesh and buildPropellerMesh (core/bodies/
// primitives.hpp, propeller.hpp) will make, and the grid makeRigidBody builds over them at
// lattice spacing `dx`. A propeller's geometry file is read (and checked) for its blades,
// sections and hub; its errors are InputError as when the body is built.
BodyFootprint bodyFootprint(const BodySpec& spec, double dx);

}  // namespace propice
