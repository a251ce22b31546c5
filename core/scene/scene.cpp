// Reads a scene file into a validated Scene. Every key, its unit and default is listed in
// docs/scene-format.md; keep the two in step.
#include "core/scene/scene.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "core/base/csv_text.hpp"
#include "core/base/errors.hpp"
#include "core/base/simd_target.hpp"
#include "core/scene/toml_reader.hpp"

namespace propice {

namespace {

bool isIndex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

// An index of --set body.N.key: more digits than any [[body]] count saturate instead of
// overflowing (std::stoul threw std::out_of_range for 20 digits or more), so that the caller
// says "past the entries".
std::size_t indexValue(const std::string& digits) {
  if (digits.size() > 9) return std::numeric_limits<std::size_t>::max();
  return static_cast<std::size_t>(std::stoul(digits));
}

// Applies one "dotted.key=value" override. The value is read as TOML; a bare word that is
// not valid TOML is taken as a string, so `--set output.camera=side` works unquoted.
void applyOverride(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set " + assignment, "expected key=value, e.g. ice.dx=0.004");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string valueText = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + valueText);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", valueText}};
  }
  const std::vector<std::string> parts = splitFields(key, '.');  // "a.b.0.c"
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = t->get(parts[i]);
    if (next && next->is_array_of_tables()) {
      toml::array& arr = *next->as_array();
      const std::string& name = parts[i];
      std::string indexText = "0";
      if (i + 2 < parts.size() && isIndex(parts[i + 1])) indexText = parts[++i];
      const std::size_t index = indexValue(indexText);
      if (index >= arr.size()) {
        throw InputError("--set " + key, "index " + indexText + " is past the " +
                                             std::to_string(arr.size()) + " [[" + name +
                                             "]] entries");
      }
      t = arr[index].as_table();
      continue;
    }
    if (!next) {
      t->insert(parts[i], toml::table{});
      next = t->get(parts[i]);
    }
    if (!next->is_table()) throw InputError("--set " + key, parts[i] + " is not a table");
    t = next->as_table();
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

Vec3 unitAxis(TableReader& r, const std::string& key, const Vec3& fallback) {
  Vec3 a = r.vec3(key, fallback);
  if (a.norm() < 1e-12) throw InputError(r.where(key), "must be a non-zero direction");
  return a.normalized();
}

IceSpec readIce(TableReader r) {
  IceSpec ice;
  ice.shape = r.string("shape", "box", {"box", "cylinder"});
  const std::string axis = r.string("cylinder_axis", "z", {"x", "y", "z"});
  ice.cylinderAxis = axis[0] - 'x';
  ice.latticeAtOrigin = r.string("lattice", "centered", {"centered", "origin"}) == "origin";
  ice.autoExtent = r.string("extent", "block", {"block", "auto"}) == "auto";
  ice.autoMarginHorizons = r.number("auto_margin_horizons", IceSpec{}.autoMarginHorizons, 1, 100);
  ice.autoHoldUpstreamOnly =
      r.string("auto_held_faces", "upstream", {"upstream", "all"}) == "upstream";
  // Default: 3 horizons, or what a smaller margin leaves room for (one horizon inside it).
  const std::optional<double> absorbing = r.optionalNumber("auto_absorbing_horizons", 0, 100);
  ice.autoAbsorbingHorizons = absorbing.value_or(
      std::min(IceSpec{}.autoAbsorbingHorizons, std::max(0.0, ice.autoMarginHorizons - 1)));
  if (ice.autoAbsorbingHorizons >= ice.autoMarginHorizons) {
    throw InputError(r.where("auto_absorbing_horizons"),
                     "the absorbing layer lies inside the margin: give less than "
                     "auto_margin_horizons");
  }
  ice.autoAbsorbingReflection =
      r.number("auto_absorbing_reflection", IceSpec{}.autoAbsorbingReflection, 0, 0.999, true);
  ice.size = r.vec3("size", std::nullopt);
  for (int k = 0; k < 3; ++k) {
    if (!(ice.size[k] > 0)) throw InputError(r.where("size"), "every edge must be > 0 [m]");
  }
  if (ice.shape == "cylinder") {
    const int a = (ice.cylinderAxis + 1) % 3, b = (ice.cylinderAxis + 2) % 3;
    if (std::abs(ice.size[a] - ice.size[b]) > 1e-12 * ice.size[a]) {
      throw InputError(r.where("size"),
                       "a cylinder needs equal edges across its axis (the "
                       "diameter)");
    }
  }
  ice.center = r.vec3("center", Vec3::Zero());
  ice.dx = r.number("dx", std::nullopt, 0, 1, true);
  if (ice.dx > ice.size.minCoeff()) {
    throw InputError(r.where("dx"), "is larger than the block's smallest edge (" +
                                        std::to_string(ice.size.minCoeff()) + " m)");
  }
  ice.horizonFactor = r.number("horizon_factor", 3.015, 1, 10);
  ice.density = r.number("density", 900, 0, 1e5, true);
  ice.youngsModulus = r.number("youngs_modulus", 5e9, 0, 1e13, true);
  ice.micromodulus = r.optionalNumber("micromodulus", 0, 1e40, true);
  ice.criticalStretch = r.optionalNumber("critical_stretch", 0, 10, true);
  const auto g0 = r.optionalNumber("fracture_energy", 0, 1e7, true);
  if (!ice.criticalStretch && !g0) {
    throw InputError(r.where("fracture_energy"),
                     "give fracture_energy [J/m^2] or critical_stretch [-]");
  }
  ice.fractureEnergy = g0.value_or(0);
  ice.softeningTail = r.string("bond_law", "brittle", {"brittle", "softening"}) == "softening";
  if (ice.softeningTail && !(ice.criticalStretch && g0)) {
    throw InputError(r.where("bond_law"),
                     "\"softening\" needs both critical_stretch (the peak stretch, the ice's "
                     "tensile strength over E) and fracture_energy (the tail's area) [J/m^2]");
  }
  ice.alpha = r.number("alpha", 0, 0, 10);
  ice.compressiveStrength = r.optionalNumber("compressive_strength", 0, 1e12, true);
  ice.crushedDampingRatio = r.number("crushed_damping_ratio", 0, 0, 1);
  ice.crushedFriction = r.number("crushed_friction", 0, 0, 10);
  const std::string pv = r.string("partial_volume", "none", {"none", "lammps"});
  ice.partialVolume = pv == "lammps" ? PartialVolume::LammpsTaper : PartialVolume::None;
  ice.shortRange = r.boolean("short_range", true);
  ice.shortRangeModulus = r.optionalNumber("short_range_modulus", 0, 1e13, true);
  ice.activeRegion = r.boolean("active_region", false);
  ice.activeTolerance = r.number("active_tolerance", 1e-12, 0, 1);
  ice.initialVelocity = r.vec3("initial_velocity", Vec3::Zero());
  r.finish();
  return ice;
}

BoundarySpec readBoundary(std::optional<TableReader> r) {
  BoundarySpec b;
  if (!r) return b;
  b.feedVelocity = r->vec3("feed_velocity", Vec3::Zero());
  std::vector<std::string> heldFaces = {"none"};
  heldFaces.insert(heldFaces.end(), kBlockFaces.begin(), kBlockFaces.end());
  b.heldFace = r->string("held_face", "none", heldFaces);
  b.heldDepth = r->number("held_depth", 0, 0, 10);
  b.feedWholeBlock = r->boolean("feed_whole_block", true);
  b.absorbingFaces = r->stringArray("absorbing_faces", kBlockFaces);
  for (const std::string& face : b.absorbingFaces) {
    if (face == b.heldFace) {
      throw InputError(r->where("absorbing_faces"),
                       "names the held face " + face + "; a face is held or absorbing, not both");
    }
  }
  if (r->has("absorbing_horizons") && r->has("absorbing_thickness")) {
    throw InputError(r->where("absorbing_thickness"),
                     "is given with absorbing_horizons; give the layer's thickness one way: in "
                     "metres (absorbing_thickness) or in horizons (absorbing_horizons)");
  }
  b.absorbingHorizons =
      r->number("absorbing_horizons", BoundarySpec{}.absorbingHorizons, 0, 100, true);
  b.absorbingThickness = r->optionalNumber("absorbing_thickness", 1e-6, 100);
  b.absorbingReflection =
      r->number("absorbing_reflection", BoundarySpec{}.absorbingReflection, 0, 0.999, true);
  r->finish();
  return b;
}

BodySpec readBody(TableReader r, const std::filesystem::path& sceneDir, std::size_t index) {
  BodySpec b;
  b.name = r.string("name", "body " + std::to_string(index + 1));
  const std::string shape =
      r.string("shape", std::nullopt, {"propeller", "sphere", "box", "cylinder"});
  if (shape == "propeller") {
    b.shape = BodyShape::Propeller;
    std::filesystem::path g = r.string("geometry", std::nullopt);
    if (g.is_relative()) g = sceneDir / g;
    if (!std::filesystem::exists(g)) {
      throw InputError(r.where("geometry"), "file not found: " + g.string());
    }
    // A device or a folder would be read without end (geometry = "/dev/zero") or not at all.
    if (!std::filesystem::is_regular_file(g)) {
      throw InputError(r.where("geometry"), "is not a regular file: " + g.string());
    }
    b.geometryFile = std::filesystem::weakly_canonical(g).string();
    b.radialPanels = static_cast<int>(r.integer("radial_panels", 12, 2, 200));
    // 3 at least: the section's ring needs a panel between the two edges on each side, and
    // buildPropellerMesh refuses fewer (with 2 it did, without naming the key).
    b.chordwisePanels = static_cast<int>(r.integer("chordwise_panels", 12, 3, 200));
  } else if (shape == "sphere") {
    b.shape = BodyShape::Sphere;
    b.radius = r.number("radius", std::nullopt, 0, 100, true);
  } else if (shape == "box") {
    b.shape = BodyShape::Box;
    b.boxSize = r.vec3("size", std::nullopt);
    if (b.boxSize.minCoeff() <= 0) throw InputError(r.where("size"), "edges must be > 0 [m]");
  } else {
    b.shape = BodyShape::Cylinder;
    b.radius = r.number("radius", std::nullopt, 0, 100, true);
    b.length = r.number("length", std::nullopt, 0, 100, true);
  }
  if (shape != "propeller") b.resolution = static_cast<int>(r.integer("resolution", 24, 4, 512));
  b.center = r.vec3("center", Vec3::Zero());
  b.axis = unitAxis(r, "axis", Vec3::UnitX());
  b.rotationRate = r.number("rotation_rate", 0, -1e4, 1e4);
  b.initialAngle = r.number("initial_angle", 0, -1e3, 1e3);
  b.velocity = r.vec3("velocity", Vec3::Zero());
  const std::string det = r.string("contact", "continuous", {"continuous", "end_of_step"});
  b.detection = det == "continuous" ? ContactDetection::Continuous : ContactDetection::EndOfStep;
  b.friction = r.number("friction", 0, 0, 10);
  b.groupCulling = r.boolean("group_culling", true);
  b.indenterStiffness = r.optionalNumber("indenter_stiffness", 0, 1e40, true);
  if (b.indenterStiffness && b.shape != BodyShape::Sphere) {
    throw InputError(r.where("indenter_stiffness"), "only a sphere can be a LAMMPS indenter");
  }
  b.crushingPressure = r.optionalNumber("crushing_pressure", 0, 1e10, true);
  if (b.crushingPressure && b.indenterStiffness) {
    throw InputError(r.where("crushing_pressure"),
                     "a LAMMPS indenter has no panels to crush at; give indenter_stiffness or "
                     "crushing_pressure, not both");
  }
  if (b.crushingPressure && b.detection != ContactDetection::Continuous) {
    throw InputError(r.where("crushing_pressure"),
                     "needs contact = \"continuous\" (a particle's entry point on the surface is "
                     "where its crushing starts)");
  }
  r.finish();
  return b;
}

TimeSpec readTime(TableReader r) {
  TimeSpec t;
  t.duration = r.optionalNumber("duration", 0, 1e6, true);
  if (r.has("steps"))
    t.steps = r.integer("steps", std::nullopt, 1, 1'000'000'000'000L);
  else
    r.integer("steps", 1, 1, 1);  // marks the key as allowed
  if (!t.duration && !t.steps) throw InputError(r.where("duration"), "give duration [s] or steps");
  if (t.duration && t.steps) {
    throw InputError(r.where("steps"), "give either duration or steps, not both");
  }
  t.dt = r.optionalNumber("dt", 0, 1, true);
  t.safetyFactor = r.number("safety_factor", 0.8, 0, 10, true);
  t.allowUnstableDt = r.boolean("allow_unstable_dt", false);
  r.finish();
  return t;
}

PulseSpec readPulse(std::optional<TableReader> r) {
  PulseSpec p;
  if (!r) return p;
  p.enabled = true;
  p.amplitude = r->number("amplitude", std::nullopt, -1e4, 1e4);
  p.center = r->number("center", std::nullopt, -1e3, 1e3);
  p.width = r->number("width", std::nullopt, 0, 1e3, true);
  r->finish();
  return p;
}

OutputSpec readOutput(std::optional<TableReader> r) {
  OutputSpec o;
  if (!r) return o;
  o.loadInterval = r->number("load_interval", 1e-4, 0, 1e6, true);
  o.vtu = r->boolean("vtu", false);
  o.vtuInterval = r->number("vtu_interval", 0, 0, 1e6);
  o.frameInterval = r->number("frame_interval", 0, 0, 1e6);
  o.camera = r->string("camera", "iso", {"iso", "side", "shaft", "cut"});
  o.renderCulling = r->boolean("render_culling", true);
  o.width = static_cast<int>(r->integer("width", 1280, 16, 8192));
  o.height = static_cast<int>(r->integer("height", 720, 16, 8192));
  r->finish();
  return o;
}

}  // namespace

Scene parseScene(const std::string& tomlText, const std::string& sourceName,
                 const std::vector<std::string>& overrides) {
  toml::table root = parseTomlText(tomlText, sourceName);
  for (const auto& o : overrides) applyOverride(root, o);

  Scene scene;
  scene.sourcePath = sourceName;
  const std::filesystem::path sceneDir = std::filesystem::path(sourceName).parent_path();
  TableReader r(root, sourceName, "");
  scene.name = r.string("name", std::filesystem::path(sourceName).stem().string());
  scene.description = r.string("description", "");
  const std::string precision = r.string("precision", "double", {"double", "float"});
  scene.precision = precision == "float" ? Precision::Float : Precision::Double;
  scene.simd = r.string("simd", "best", simdTargetNames());

  auto ice = r.table("ice");
  if (!ice) throw InputError(sourceName, "missing table [ice]");
  scene.ice = readIce(*ice);
  scene.boundary = readBoundary(r.table("boundary"));
  scene.pulse = readPulse(r.table("initial_pulse"));

  if (const toml::node* bodies = root.get("body")) {
    if (!bodies->is_array_of_tables()) {
      throw InputError(sourceName + ": body", "must be an array of tables [[body]]");
    }
    std::size_t i = 0;
    int crushingBodies = 0;
    for (auto& b : *bodies->as_array()) {
      const TableReader reader(*b.as_table(), sourceName, "body." + std::to_string(i) + ".");
      scene.bodies.push_back(readBody(reader, sceneDir, i));
      if (scene.bodies.back().crushingPressure) {
        // A particle keeps one entry point (State::panelEntry), so one body crushes.
        if (++crushingBodies > 1) {
          throw InputError(reader.where("crushing_pressure"),
                           "only one body of a scene can crush the ice (crushing_pressure)");
        }
        // The softening tail breaks a bond only at the tail's end, not past s0, so a particle
        // crushed through would keep its bonds.
        if (scene.ice.softeningTail) {
          throw InputError(reader.where("crushing_pressure"),
                           "cannot be combined with ice.bond_law = \"softening\"; use the "
                           "brittle bond law");
        }
      }
      ++i;
    }
  }
  auto time = r.table("time");
  if (!time) throw InputError(sourceName, "missing table [time]");
  scene.time = readTime(*time);
  scene.output = readOutput(r.table("output"));

  // The top level is checked by hand because [[body]] is read as an array above.
  for (const auto& [k, v] : root) {
    const std::string key(k.str());
    static const std::set<std::string> allowed = {"name",   "description",  "precision", "simd",
                                                  "ice",    "boundary",     "body",      "time",
                                                  "output", "initial_pulse"};
    if (!allowed.count(key)) {
      throw InputError(r.where(key),
                       "unknown key; allowed at the top level: name, description, "
                       "precision, simd, [ice], [boundary], [initial_pulse], [[body]], [time], "
                       "[output]");
    }
  }
  std::ostringstream asText;
  asText << root;
  scene.tomlText = asText.str();
  return scene;
}

Scene loadScene(const std::string& path, const std::vector<std::string>& overrides) {
  return parseScene(readTextFile(path), path, overrides);
}

}  // namespace propice
