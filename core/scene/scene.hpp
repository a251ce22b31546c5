// Scene: a validated description of one simulation in SI units, read from a TOML file
// (assets/scenes/*.toml) with optional `key=value` overrides. docs/scene-format.md lists
// every key; this file is where they are read and checked.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/base/vec3.hpp"

namespace propice {

enum class PartialVolume { None, LammpsTaper };
enum class ContactDetection { Continuous, EndOfStep };
enum class BodyShape { Propeller, Sphere, Box, Cylinder };
enum class Precision { Double, Float };

struct IceSpec {
  Vec3 size = Vec3::Zero();    // block edge lengths [m]
  Vec3 center = Vec3::Zero();  // block centre at t = 0 [m]
  std::string shape = "box";   // "box" or "cylinder"
  int cylinderAxis = 2;        // 0,1,2 = x,y,z; the other two edges of `size` are the diameter
  // false: points at cell centres of the block; true: points at integer multiples of dx that
  // lie inside the region, boundary included (LAMMPS `lattice sc` + `create_atoms`).
  bool latticeAtOrigin = false;
  // "block": discretize the whole block. "auto": only the part the bodies can reach during
  // the run (swept volume plus feed travel), plus `autoMarginHorizons` horizons; the cut
  // faces upstream of the cut are held like the far face (core/bodies/reach.hpp).
  bool autoExtent = false;
  // 4 from the margin study in docs/model-no-more.md: with free lateral faces, k = 3
  // moved the peak torque by 7-8 % in runs of one blade passage; k = 4 keeps it within 2.2 %.
  double autoMarginHorizons = 4;
  // Which cut faces of the auto domain are held: only the upstream ones (the default: those
  // the feed carries into the cut; the lateral and downstream faces are free), or all of
  // them. Holding all biased the revolution-mean torque by -14 % (docs/model-no-more.md).
  bool autoHoldUpstreamOnly = true;
  // Absorbing layer of the auto domain [horizons; 0: none]: the outer part of the margin, at
  // the cut faces, damps each particle's velocity toward the rigid motion with a rate rising
  // as the square of the depth into the layer, so that stress waves leave the domain as they
  // would leave into the missing ice instead of reflecting from its cut faces. 3 from the
  // study in docs/model-no-more.md: without it the first blade entry cracks the
  // cut band away in every history and the revolution-mean torque is 11-20 % low.
  double autoAbsorbingHorizons = 3;
  // The layer's design reflection R: its peak rate is set so that a P wave crossing it to the
  // cut face and back keeps an amplitude R (core/model/model.cpp). 1 % unless a study says
  // otherwise.
  double autoAbsorbingReflection = 0.01;
  double dx = 0;                          // lattice spacing [m]
  double horizonFactor = 3.015;           // m = delta / dx [-]
  double density = 900;                   // [kg/m^3]
  double youngsModulus = 0;               // E [Pa]
  double fractureEnergy = 0;              // G0 [J/m^2]; used when criticalStretch is not given
  std::optional<double> criticalStretch;  // s00 [-]
  std::optional<double> micromodulus;     // c [N/m^6]; overrides the E-derived value
  double alpha = 0;                       // s0 = s00 - alpha * s_min [-]
  // The bond law in tension. Brittle: the force drops to zero at s0 (Silling & Askari's PMB;
  // G0 and s0 tie each other through the horizon). Softening: the force falls linearly from
  // its peak at s0 = criticalStretch to zero at s_f, chosen so that the work to break the
  // bonds across a unit area is fractureEnergy (docs/milling-physics.md, "A bond law with a
  // softening tail"): strength and fracture energy are both the scene's at any horizon.
  bool softeningTail = false;
  // Crushing (docs/milling-physics.md): bonds also fail in compression, once their stretch
  // falls below -compressiveStrength / E, the axial strain of a uniaxial test at that stress.
  // Unset: the elastic-brittle PMB of Silling & Askari, bonds fail only in tension.
  std::optional<double> compressiveStrength;  // sigma_c [Pa]
  // The crushed ice as a granular medium: the short-range repulsion between particles that
  // are not bonded gets a normal dashpot of this damping ratio (of the pair's critical
  // damping) and Coulomb friction of this coefficient between the grains. 0 and 0: the
  // purely elastic repulsion of Silling & Askari (2005).
  double crushedDampingRatio = 0;  // zeta [-]
  double crushedFriction = 0;      // mu [-]
  PartialVolume partialVolume = PartialVolume::None;
  bool shortRange = true;  // repulsion between particles that are not bonded
  // The repulsion's stiffness per pair as k = shortRangeModulus * dx [Pa], the same granular
  // medium at any m = delta / dx. Unset: Silling & Askari's 15 c V^2 / delta, which at a fixed
  // horizon falls as m^-5 and made the crushed ice 4x softer at m = 7.2 than at m = 5.4
  // (docs/milling-physics.md, "Convergence").
  std::optional<double> shortRangeModulus;
  // Active region (core/physics/pmb_forces_fast.cpp): bonds whose two particles have both stayed
  // within `activeTolerance` [m] of the rigid motion (v_rigid t) are skipped; a particle
  // that departs from it wakes for good. Tolerance 0 (or activeRegion false) evaluates all.
  bool activeRegion = false;
  double activeTolerance = 1e-9;        // [m]
  Vec3 initialVelocity = Vec3::Zero();  // [m/s]
};

// A Gaussian velocity pulse along x: v_x = amplitude * exp(-((x - center) / width)^2).
struct PulseSpec {
  bool enabled = false;
  double amplitude = 0;  // [m/s]
  double center = 0;     // [m]
  double width = 0;      // [m]
};

// The faces of a block, as scene keys name them.
inline const std::vector<std::string> kBlockFaces = {"+x", "-x", "+y", "-y", "+z", "-z"};

struct BoundarySpec {
  Vec3 feedVelocity = Vec3::Zero();  // velocity imposed on held particles [m/s]
  std::string heldFace = "none";     // "+x","-x","+y","-y","+z","-z" or "none"
  double heldDepth = 0;              // thickness of the held layer [m]; 0 -> one horizon
  bool feedWholeBlock = true;        // the whole block starts at the feed velocity
  // Faces of the block ("+y", ...) that let stress waves out instead of reflecting them, as
  // if the block went on beyond them (a floe larger than the block): a graded absorbing layer
  // of `absorbingHorizons` horizons inside each, designed to reflect `absorbingReflection`
  // of a P wave (the same layer as the auto domain's, ice.auto_absorbing_horizons). Empty:
  // every face free or held, reflecting what reaches it.
  std::vector<std::string> absorbingFaces;
  double absorbingHorizons = 3;
  // The layer's thickness in metres instead, whatever dx: a resolution study then changes the
  // discretization and not the model (in horizons the layer of a coarse run reached into the
  // cut and took a fifth of the propeller's work; docs/milling-physics.md).
  std::optional<double> absorbingThickness;
  double absorbingReflection = 0.01;
  // The layer's thickness for a horizon of `horizon` [m].
  double absorbingLayerThickness(double horizon) const {
    return absorbingThickness ? *absorbingThickness : absorbingHorizons * horizon;
  }
};

struct BodySpec {
  std::string name;
  BodyShape shape = BodyShape::Sphere;
  std::string geometryFile;      // propeller geometry (absolute path after loading)
  int radialPanels = 12;         // propeller: panels along the span per side
  int chordwisePanels = 12;      // propeller: panels along the chord per side
  double radius = 0;             // sphere / cylinder [m]
  double length = 0;             // cylinder [m]
  Vec3 boxSize = Vec3::Zero();   // box [m]
  int resolution = 16;           // primitive panel resolution
  Vec3 center = Vec3::Zero();    // body centre at t = 0 [m]
  Vec3 axis = Vec3::UnitX();     // spin axis (unit)
  double rotationRate = 0;       // [rev/s], right-handed about axis
  double initialAngle = 0;       // [rad]
  Vec3 velocity = Vec3::Zero();  // translation [m/s]
  ContactDetection detection = ContactDetection::Continuous;
  double friction = 0;  // Coulomb coefficient [-]
  // Contact culling per panel group (blade, hub): a particle is tested against the panels
  // only when its step segment reaches a group's bounding sphere. Results are unchanged.
  bool groupCulling = true;
  // LAMMPS-compatible spherical indenter force K (R - r)^2 instead of panel contact.
  std::optional<double> indenterStiffness;  // K [N/m^3]
  // The ice crushes at the panels at this pressure [Pa] (docs/milling-physics.md, "Crushing at
  // the panels"): a particle that enters the surface gets at most crushing pressure x dx^2 x dt
  // of normal impulse a step, so where the body moves into the ice faster than the ice can be
  // pushed, the face crushes through it, one particle's thickness (dx) at a time, at that
  // pressure whatever dx. Unset: the momentum-exchange contact of Ye et al. (2017).
  std::optional<double> crushingPressure;
};

struct TimeSpec {
  std::optional<double> duration;  // [s]
  std::optional<long> steps;
  std::optional<double> dt;  // [s]; default: safetyFactor * Silling–Askari bound
  double safetyFactor = 0.8;
  bool allowUnstableDt = false;  // accept dt above the bound (stability studies)
};

struct OutputSpec {
  double loadInterval = 1e-4;  // load sampling interval [s]
  bool vtu = false;            // write a .pvd series of .vtu particle files
  double vtuInterval = 0;      // [s]; 0 -> 20 files over the run
  double frameInterval = 0;    // [s] of simulated time between frames; 0 -> auto
  std::string camera = "iso";  // iso | side | shaft | cut
  // Send only the particles that can be seen (surface, damaged, detached) to the renderer;
  // false sends every particle, to check that the culling hides nothing.
  bool renderCulling = true;
  int width = 1280, height = 720;
};

struct Scene {
  std::string name;
  std::string description;  // one paragraph shown in inspect and the GUI's teaching panel
  std::string sourcePath;   // the scene file it came from
  IceSpec ice;
  BoundarySpec boundary;
  PulseSpec pulse;
  std::vector<BodySpec> bodies;
  TimeSpec time;
  OutputSpec output;
  Precision precision = Precision::Double;
  // The bond passes' instruction set: "best" or a name of core/base/simd_target.hpp, resolved
  // when the model is built (Model::simd).
  std::string simd = "best";
  std::string tomlText;  // the scene as run (after overrides), for summary.json
};

// Reads and validates a scene. Overrides are "dotted.key=value" with TOML values
// (numbers, strings in quotes or bare words, arrays [a,b,c]). Throws InputError.
Scene loadScene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parseScene(const std::string& tomlText, const std::string& sourceName,
                 const std::vector<std::string>& overrides = {});

}  // namespace propice
