// PMB material constants derived from the scene (Silling & Askari 2005; LAMMPS peri/pmb).
#pragma once
#include "core/scene/scene.hpp"

namespace propice {

struct PmbMaterial {
  double density = 0;          // rho [kg/m^3]
  double youngsModulus = 0;    // E [Pa]
  double bulkModulus = 0;      // kappa = E / (3 (1 - 2 nu)) with nu = 1/4 -> 2E/3 [Pa]
  double horizon = 0;          // delta = m dx [m]
  double dx = 0;               // lattice spacing [m]
  double volume = 0;           // particle volume dx^3 [m^3]
  double micromodulus = 0;     // c = 18 kappa / (pi delta^4) [N/m^6]
  double criticalStretch = 0;  // s00 [-]
  double alpha = 0;            // s0 = s00 - alpha * s_min [-]
  // Ice that crushes: bonds yield in compression once their elastic stretch reaches
  // -yieldStretch, and then flow at that force (elastic-perfectly-plastic in compression,
  // brittle in tension). +inf when the ice does not crush (elastic-brittle PMB).
  double yieldStretch = 0;
  bool crushes() const { return yieldStretch < 1e300; }
  // The softening tail in tension (IceSpec::softeningTail): s_f / s0, the stretch at which a
  // bond's force has fallen to zero, in units of its peak stretch. 1: brittle (no tail).
  double softeningRatio = 1;
  bool softens() const { return softeningRatio > 1; }
  // Crushing or softening: the bonds carry a plastic set (State::plasticSet).
  bool hasPlasticSets() const { return crushes() || softens(); }
  double fractureEnergy = 0;  // G0: implied by s00, or the softening tail's [J/m^2]
  // k = shortRangeModulus * dx for the short-range repulsion; 0: Silling & Askari's k.
  double shortRangeModulus = 0;  // [Pa]
};

// c = 18 kappa / (pi delta^4)  (Silling & Askari 2005, eq. 15).
double pmbMicromodulus(double bulkModulus, double horizon);
// s0 = sqrt(5 G0 / (9 kappa delta))  (Silling & Askari 2005, eq. 25).
double pmbCriticalStretch(double fractureEnergy, double bulkModulus, double horizon);
// The inverse of pmbCriticalStretch: G0 = 9 kappa delta s0^2 / 5.
double pmbFractureEnergy(double criticalStretch, double bulkModulus, double horizon);

// The bond yield stretch s_y for a uniaxial compressive strength sigma_c: s_y = sigma_c /
// (F E). The bonds along the load reach -sigma / E first, but a column carries more while the
// bonds at an angle are still elastic, so the stress at which a free column flows is F E s_y,
// a property of the bond-based solid, not of the scene. F is measured by the uniaxial
// compression test (tests/test_crushing.cpp, docs/milling-physics.md).
inline constexpr double kUniaxialYieldFactor = 1.0;
// s_f / s0 of a bond law that softens linearly from its peak at s0 to zero at s_f: the work
// to break the bonds across a unit area is 9 kappa delta s0 s_f / 5 (the brittle G0 with
// one s0 replaced by s_f), so s_f / s0 = G0 / (9 kappa delta s0^2 / 5).
double pmbSofteningRatio(double fractureEnergy, double criticalStretch, double bulkModulus,
                         double horizon);
double pmbYieldStretch(double compressiveStrength, double youngsModulus);

// Stiffness of the short-range repulsion between particles closer than their contact
// distance [N/m]: 15 c V^2 / delta (Silling & Askari 2005, short-range forces; LAMMPS
// peri/pmb), or shortRangeModulus * dx when the scene gives one. Silling's k makes a medium of
// grains dx apart about 86 kappa / m^5 stiff: at m = 3 a third of the ice's bulk modulus, at a
// fixed horizon and m = 7.2 only 15 MPa for ice, three times its crushing strength. A modulus
// times dx keeps the medium's stiffness (k / dx) the same at every m.
double pmbShortRangeStiffness(const PmbMaterial& material);

PmbMaterial makeMaterial(const IceSpec& ice);

}  // namespace propice
