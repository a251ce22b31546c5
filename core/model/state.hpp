// State: everything that changes while stepping (MuJoCo's mjData to the Model's mjModel).
// A checkpoint is this plus the scene it came from.
#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/model/load_recorder.hpp"
#include "core/model/loads.hpp"
#include "core/model/model.hpp"

namespace propice {

// Scratch of the fast force kernel (core/physics/pmb_forces_fast.cpp): packed positions, force
// accumulators, halo buffers and the thread split, built at the first force evaluation.
// A copy starts empty (the copy rebuilds it), so copied States never share scratch.
class FastKernelScratch {
 public:
  struct Data;
  FastKernelScratch();
  ~FastKernelScratch();
  FastKernelScratch(const FastKernelScratch&);
  FastKernelScratch& operator=(const FastKernelScratch&);
  FastKernelScratch(FastKernelScratch&&) noexcept;
  FastKernelScratch& operator=(FastKernelScratch&&) noexcept;
  std::unique_ptr<Data> data;
};

// Scratch space reused every step; part of State so that stepping allocates nothing.
struct Workspace {
  std::vector<std::vector<Vec3>> threadForce;           // per OpenMP thread, one entry per particle
  std::vector<std::vector<double>> threadStretchFloor;  // per thread, alpha > 0 only
  std::vector<std::vector<std::uint32_t>> threadBroken;  // bonds broken this step, per thread
  std::vector<Vec3> previousPosition;
  std::vector<std::uint32_t> damaged;  // particles with a broken bond (short-range sources)
  FastKernelScratch fast;
};

struct EnergyTerms {
  double kinetic = 0;     // [J]
  double elastic = 0;     // bonds [J]
  double shortRange = 0;  // unbonded repulsion [J]
  double total() const { return kinetic + elastic + shortRange; }
};

// Where the energy of a run goes, summed from t = 0 (docs/milling-physics.md, "Energy
// balance"). What the bodies and supports put in equals the ice's gain in kinetic and stored
// energy plus what the dissipative terms took, up to the integrator's error.
struct EnergyLedger {
  double bodyWork = 0;       // the contact impulses' work, J . v_surface [J]
  double placementWork = 0;  // the bonds' work against putting contact particles on a surface
  double supportWork = 0;    // the held particles' supports, -F . v_feed dt [J]
  double fracture = 0;       // elastic energy of the bonds when they broke [J]
  double contactLoss = 0;    // kinetic energy the inelastic contact took, J . v_s - dKE [J]
  double layerLoss = 0;      // taken by the absorbing layers [J]
  double granularLoss = 0;   // taken by the crushed ice's damping and friction [J]
  double crushing = 0;       // plastic work of bonds yielding in compression [J]
  double softening = 0;      // work of bonds softening past their peak stretch (the tail) [J]
  // A crushing body's capped impulses' work less the kinetic energy they gave (the crushing
  // at its panels; BodySpec::crushingPressure) [J]
  double panelCrushing = 0;
  double input() const { return bodyWork + placementWork + supportWork; }
  double dissipated() const {
    return fracture + contactLoss + layerLoss + granularLoss + crushing + softening + panelCrushing;
  }
};

// Where a particle entered a crushing body's surface (body frame), kept while the body crushes
// through it: its depth below that plane is how much of it has been crushed.
struct PanelEntry {
  std::int32_t body = -1;  // -1: in contact with no crushing body
  std::int32_t group = 0;  // the entered panel's group, for the loads per group
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // outward unit normal of the entered panel
};

struct State {
  double time = 0;  // [s]
  std::uint64_t step = 0;
  std::vector<Vec3> position;        // [m]
  std::vector<Vec3> velocity;        // [m/s]
  std::vector<Vec3> force;           // [N] on each particle from bonds and short-range contact
  std::vector<std::uint8_t> broken;  // per bond, 1 once broken (forever)
  std::vector<std::uint16_t> brokenCount;  // per particle, both directions
  std::vector<double> stretchLimit;        // per particle s0_i (LAMMPS alpha rule)
  // Per bond, an ice that crushes or softens only: the plastic set s_p, the stretch at which
  // the bond carries no force after yielding in compression (s_p < 0) or softening in tension
  // (s_p > 0; core/physics/bond_tail.hpp); its elastic stretch is s - s_p.
  std::vector<double> plasticSet;
  std::size_t brokenBonds = 0;
  // Active region (scene ice.active_region): 1 once a particle has departed from the rigid
  // motion (for good); rowActive: 1 once row i's bonds are evaluated (i or a partner
  // active). Empty when the feature is off. activeFraction: evaluated rows / particles at
  // the last force evaluation; activeHistory: (t [s], fraction) at each load sample.
  std::vector<std::uint8_t> active;
  std::vector<std::uint8_t> rowActive;
  double activeFraction = 1;
  std::vector<std::pair<double, double>> activeHistory;
  // Absorbing layer: 1 for particles of pieces detached from the main block, which the layer
  // leaves alone (it stands for the far field they broke away from); refreshed every
  // kLayerFragmentCheckSteps steps once bonds have broken. Empty without a layer.
  std::vector<std::uint8_t> layerDetached;
  std::size_t layerCheckedBrokenBonds = 0;  // brokenBonds at the last refresh
  double elasticEnergy = 0;                 // at the last force evaluation [J]
  double shortRangeEnergy = 0;              // [J]
  EnergyLedger ledger;
  double initialStoredEnergy = 0;  // kinetic + elastic + short-range at t = 0 [J]
  // Momentum accounting: the ice's momentum changes only by contact and by the supports.
  Vec3 contactImpulseOnIce = Vec3::Zero();  // [N s]
  Vec3 supportImpulseOnIce = Vec3::Zero();  // [N s]
  Vec3 initialMomentum = Vec3::Zero();      // [N s]
  std::size_t contactEvents = 0;            // particles put back on a surface, cumulative
  // A crushing body's contact (BodySpec::crushingPressure): each particle's entry, and how
  // many particles it has crushed through (their bonds broken, left as crushed ice). Empty and
  // 0 when no body crushes.
  std::vector<PanelEntry> panelEntry;
  std::size_t crushedThrough = 0;
  // External forces at the last evaluation, used by the next step's first half kick.
  Vec3 heldForce = Vec3::Zero();  // bonds' pull on held particles [N]
  Wrench indenterForce;           // LAMMPS-style indenter force on the ice [N]
  LoadRecorder loads;
  Workspace work;

  double damage(const Model& model, std::size_t i) const {
    const double family = model.bonds.family[i];
    return family > 0 ? brokenCount[i] / family : 0.0;
  }
};

// The state at t = 0: reference positions, initial and feed velocities, forces evaluated.
State makeInitialState(const Model& model);

EnergyTerms energy(const Model& model, const State& state);
Vec3 iceMomentum(const Model& model, const State& state);

}  // namespace propice
