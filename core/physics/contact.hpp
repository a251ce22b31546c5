// Rigid panel body <-> ice particle contact (Ye et al. 2017, continuous detection).
// Each candidate particle's old and new positions go into the body frame, where the
// panels never move; the segment between them is tested against the panels; a particle
// that enters is put back on the surface and its normal velocity set to the surface's.
// The momentum it gains is the contact impulse; the body gets the opposite. A crushing body
// (BodySpec::crushingPressure) caps that impulse and crushes through what it cannot push.
#pragma once
#include "core/model/model.hpp"
#include "core/model/state.hpp"

namespace propice {

struct ContactStepStats {
  std::size_t candidates = 0;  // particles inside a body's swept bounding sphere
  std::size_t events = 0;      // particles put back on a surface
};

// True when a body of the model crushes the ice at its panels (BodySpec::crushingPressure).
bool hasCrushingBody(const Model& model);

// Called after the drift: state.position holds x(t + dt), state.work.previousPosition x(t),
// state.velocity the half-step velocity. t_s is the time at the start of the step.
ContactStepStats resolveContacts(const Model& model, State& state, double t_s, double dt_s);

// LAMMPS `fix indent` spherical force K (R - r)^2 on particles within R of the centre,
// added to state.force (used instead of panel contact when indenter_stiffness is set).
// Returns the total force on the ice [N] and its moment about the indenter centre [N m].
Wrench applyIndenterForces(const Model& model, State& state, double t_s);

// Number of particles whose position lies inside a body (the failure the continuous test
// exists to prevent; used by tests and the stability study).
std::size_t countParticlesInside(const Model& model, const State& state, double t_s);

}  // namespace propice
