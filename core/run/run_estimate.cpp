// The run estimate: lattice and bond counts in closed form, bytes from the element sizes of
// the Model, State and fast-kernel buffers that hold them.
#include "core/run/run_estimate.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/base/errors.hpp"
#include "core/bodies/body_footprint.hpp"
#include "core/ice/bonds.hpp"
#include "core/ice/material.hpp"
#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/run/snapshot.hpp"
#include "core/run/stepping_plan.hpp"

namespace propice {

namespace {

template <class Vector>
constexpr double elementBytes() {
  return sizeof(typename Vector::value_type);
}

// Lattice sites along each edge of the block's bounding box, as makeLattice places them.
Vec3 sitesPerEdge(const IceSpec& ice) {
  Vec3 n;
  for (int a = 0; a < 3; ++a) {
    if (ice.latticeAtOrigin) {
      const double lo = ice.center[a] - 0.5 * ice.size[a], hi = ice.center[a] + 0.5 * ice.size[a];
      n[a] = std::max(0.0, std::floor(hi / ice.dx + 1e-9) - std::ceil(lo / ice.dx - 1e-9) + 1);
    } else {
      n[a] = std::max(1.0, std::round(ice.size[a] / ice.dx));
    }
  }
  return n;
}

struct Neighbourhood {
  double pairsInBox = 0;         // bonds (each pair once) of a box of `sites` lattice sites
  double interiorFamily = 0;     // bonds of an interior particle, both directions
  double interiorStiffness = 0;  // sum over its bonds of V beta c / |xi| [N/m / m^3 ...]
};

// Every lattice offset within the horizon: a box of n sites holds prod(n_a - |o_a|) pairs at
// offset o, which counts the bonds of its surface particles exactly.
Neighbourhood neighbourhood(const IceSpec& ice, const PmbMaterial& mat, const Vec3& sites) {
  const double m = ice.horizonFactor;
  const int reach = static_cast<int>(std::floor(m + 1e-9));
  const double limit2 = m * m * (1 + 1e-12);
  Neighbourhood h;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k) {
        const double r2 = double(i) * i + double(j) * j + double(k) * k;
        if (r2 == 0 || r2 > limit2) continue;
        h.pairsInBox += std::max(0.0, sites.x() - std::abs(i)) *
                        std::max(0.0, sites.y() - std::abs(j)) *
                        std::max(0.0, sites.z() - std::abs(k));
        const double length = std::sqrt(r2) * mat.dx;
        h.interiorFamily += 1;
        h.interiorStiffness += mat.volume *
                               partialVolumeFactor(length, mat.horizon, mat.dx, ice.partialVolume) *
                               mat.micromodulus / length;
      }
  h.pairsInBox *= 0.5;
  return h;
}

// Bytes a particle and a bond of the run hold: Model (reference, held, bond offsets and
// family, the absorbing layer's rates), State (positions, velocities, forces, broken counts,
// stretch limits, the step's previous positions and damaged list, the optional flags), the
// Snapshots, and the fast kernel's scratch for the layout the model will take.
void bytesOfRun(const Scene& scene, const PmbMaterial& mat, RunEstimate& e) {
  const IceSpec& ice = scene.ice;
  const bool layer =
      !scene.boundary.absorbingFaces.empty() || (ice.autoExtent && ice.autoAbsorbingHorizons > 0);
  double perParticle =
      elementBytes<decltype(Model::reference)>() + elementBytes<decltype(Model::held)>() +
      elementBytes<decltype(BondList::offset)>() + elementBytes<decltype(BondList::family)>();
  if (layer) {
    perParticle += elementBytes<decltype(Model::absorbRate)>() +
                   elementBytes<decltype(Model::absorbHalfStepDecay)>() +
                   elementBytes<decltype(State::layerDetached)>();
  }
  perParticle += 3 * elementBytes<decltype(State::position)>() +  // position, velocity, force
                 elementBytes<decltype(State::brokenCount)>() +
                 elementBytes<decltype(State::stretchLimit)>() +
                 elementBytes<decltype(Workspace::previousPosition)>() +
                 elementBytes<decltype(Workspace::damaged)>();
  if (ice.activeRegion) {
    perParticle +=
        elementBytes<decltype(State::active)>() + elementBytes<decltype(State::rowActive)>();
  }
  double perBond = elementBytes<decltype(BondList::partner)>() +
                   elementBytes<decltype(BondList::lengthClass)>() +
                   elementBytes<decltype(State::broken)>();
  if (mat.hasPlasticSets()) perBond += elementBytes<decltype(State::plasticSet)>();
  // The Snapshots in flight to the viewer or exporters: the one being drawn and the one
  // being made (core/run/snapshot.hpp; before culling, which only trims them).
  perParticle +=
      2 * (3 * elementBytes<decltype(Snapshot::positions)>() +
           elementBytes<decltype(Snapshot::damage)>() + elementBytes<decltype(Snapshot::speed)>() +
           elementBytes<decltype(Snapshot::detached)>());
  // The stencil walks the bonds of a lattice block (the estimate assumes it does).
  const KernelFootprint kernel = fastKernelFootprint(scene.precision, false, mat.hasPlasticSets());
  e.bytesPerParticle = perParticle + kernel.bytesPerParticle;
  e.bytesPerBond = perBond + kernel.bytesPerBond;
}

// A panel while its body is built: the mesh's vertex, quad, group, control point, normal and
// area, the contact grid's two triangles and their cell entries, and the doubling of the
// vectors as they grow. Measured as the peak heap of building a sphere of resolution 512
// (131,072 panels) on a 64-particle block, 54.0 MB: 412 B a panel; rounded up.
constexpr double kBytesPerPanel = 450;
// A contact grid cell: its list while the grid is built and its start index.
constexpr double kBytesPerGridCell = 32;

void bodiesOfRun(const Scene& scene, RunEstimate& e) {
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const BodyFootprint f = bodyFootprint(scene.bodies[b], scene.ice.dx);
    e.bodyPanels += f.panels;
    e.bodyBytes += f.panels * kBytesPerPanel + f.gridCells * kBytesPerGridCell;
    if (f.panels > e.largestBodyPanels) {
      e.largestBodyPanels = f.panels;
      e.largestBody = b;
    }
  }
}

}  // namespace

RunEstimate estimateRun(const Scene& scene, int threads, const ProbeFigures* figures) {
  const IceSpec& ice = scene.ice;
  const PmbMaterial mat = makeMaterial(ice);
  RunEstimate e;
  const Vec3 sites = sitesPerEdge(ice);
  // A cylinder fills pi/4 of its bounding box's cross-section.
  const double fill = ice.shape == "box" ? 1.0 : 0.25 * M_PI;
  e.particles = fill * sites.x() * sites.y() * sites.z();
  const Neighbourhood h = neighbourhood(ice, mat, sites);
  e.bonds = fill * h.pairsInBox;
  e.bondsPerParticle = 0.5 * h.interiorFamily;
  bytesOfRun(scene, mat, e);
  // While the bonds are found the partner list grows by doubling: for a moment it is held
  // twice; the State is made after that.
  const double building =
      e.particles * (e.bytesPerParticle) + e.bonds * 2 *
                                               (elementBytes<decltype(BondList::partner)>() +
                                                elementBytes<decltype(BondList::lengthClass)>());
  const double running = e.particles * e.bytesPerParticle + e.bonds * e.bytesPerBond;
  // The bodies are built before the lattice and kept.
  bodiesOfRun(scene, e);
  e.memoryBytes = kProcessBaseBytes + e.bodyBytes + std::max(building, running);

  // An interior particle has the largest stiffness sum, so its bound is the model's
  // (stableTimeStep, core/model/model.cpp).
  const double bound = h.interiorStiffness > 0 ? std::sqrt(2.0 * mat.density / h.interiorStiffness)
                                               : std::numeric_limits<double>::infinity();
  e.dt_s = scene.time.dt ? *scene.time.dt : scene.time.safetyFactor * bound;
  e.steps = scene.time.steps ? static_cast<double>(*scene.time.steps)
                             : std::ceil(*scene.time.duration / e.dt_s - 1e-9);
  // A lattice block: the stencil can walk its bonds (an ice that crushes too).
  e.stencilPossible = true;
  if (figures) {
    const SteppingPlan plan =
        planStepping(*figures, runSizeOf(e), threads, {}, requestedBondLayout());
    e.threads = plan.threads;
    e.layout = plan.layout;
    e.expectedWallTime_s = plan.cost.expectedWallTime;
  } else {
    const double bondsForThreads = std::min(e.bonds, 1e18);
    e.threads = steppingThreadsFor(static_cast<std::size_t>(bondsForThreads), threads);
  }
  return e;
}

RunSize runSizeOf(const RunEstimate& e) {
  RunSize s;
  s.particles = e.particles;
  s.bonds = e.bonds;
  s.steps = e.steps;
  s.dt = e.dt_s;
  s.stencilPossible = e.stencilPossible;
  return s;
}

double availableMemoryBytes() {
  double bytes = std::numeric_limits<double>::infinity();
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  bool found = false;
  while (std::getline(meminfo, line)) {
    double kib = 0;
    if (std::sscanf(line.c_str(), "MemAvailable: %lf kB", &kib) == 1) {
      bytes = kib * 1024;
      found = true;
      break;
    }
  }
  if (!found) {
    const long pages = sysconf(_SC_AVPHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
    if (pages > 0 && pageSize > 0) bytes = double(pages) * double(pageSize);
  }
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    bytes = std::min(bytes, static_cast<double>(limit.rlim_cur));
  }
  return bytes;
}

nlohmann::json runEstimateJson(const RunEstimate& e, double availableBytes) {
  nlohmann::json j;
  j["memory_estimate_bytes"] = e.memoryBytes;
  j["memory_available_bytes"] =
      std::isfinite(availableBytes) ? nlohmann::json(availableBytes) : nlohmann::json(nullptr);
  j["estimated_particles"] = e.particles;
  j["estimated_bonds"] = e.bonds;
  j["bytes_per_particle"] = e.bytesPerParticle;
  j["bytes_per_bond"] = e.bytesPerBond;
  j["estimated_body_panels"] = e.bodyPanels;
  j["body_bytes"] = e.bodyBytes;
  j["estimated_dt_s"] = e.dt_s;
  j["estimated_steps"] = e.steps;
  j["estimated_wall_time_s"] = e.expectedWallTime_s;
  j["estimate_threads"] = e.threads;
  return j;
}

std::string formatBytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, bytes < 10 && u > 0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return buf;
}

namespace {
std::string duration(double s) {
  char buf[64];
  if (s >= 365.25 * 86400) {
    std::snprintf(buf, sizeof buf, "%.3g years", s / (365.25 * 86400));
  } else if (s >= 86400) {
    std::snprintf(buf, sizeof buf, "%.3g days", s / 86400);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g hours", s / 3600);
  }
  return buf;
}
std::string count(double n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", n);
  return buf;
}
std::string sizeOf(const RunEstimate& e) {
  return count(e.particles) + " particles, " + count(e.bonds) + " bonds" +
         (e.bodyPanels > 0 ? ", " + count(e.bodyPanels) + " body panels" : "");
}
}  // namespace

void refuseWhatCannotFit(const Scene& scene, const RunEstimate& e, double availableBytes,
                         bool force) {
  const std::string& file = scene.sourcePath;
  const std::string memory = "about " + formatBytes(e.memoryBytes) + " of memory (" + sizeOf(e) +
                             "), but " + formatBytes(availableBytes) + " are available";
  if (e.particles > static_cast<double>(kMaxParticles)) {
    throw InputError(file + ": ice.dx",
                     "gives " + count(e.particles) + " particles, more than a model can hold (" +
                         count(static_cast<double>(kMaxParticles)) + "), and the run would need " +
                         memory + "; increase ice.dx or shrink ice.size");
  }
  if (e.largestBodyPanels > kMaxBodyPanels) {
    const std::string body = "body." + std::to_string(e.largestBody);
    throw InputError(file + ": " + body, "its mesh would have " + count(e.largestBodyPanels) +
                                             " panels, more than a body can hold (" +
                                             count(kMaxBodyPanels) + "); lower " + body +
                                             ".resolution (radial_panels, chordwise_panels " +
                                             "for a propeller) or make its panels larger");
  }
  if (force) return;
  if (e.memoryBytes > availableBytes && e.bodyBytes > 0.5 * e.memoryBytes) {
    const std::string body = "body." + std::to_string(e.largestBody);
    throw InputError(file + ": " + body, "the run needs " + memory + ", most of it for the " +
                                             "bodies' meshes; lower " + body +
                                             ".resolution (or its panels), or pass --force");
  }
  if (e.memoryBytes > availableBytes) {
    throw InputError(file + ": ice.dx", "the run needs " + memory +
                                            "; increase ice.dx (memory grows as 1/dx^3) or "
                                            "shrink ice.size, or pass --force to try anyway");
  }
}

void refuseUnfitRun(const Scene& scene, const RunEstimate& e, double availableBytes, bool force) {
  refuseWhatCannotFit(scene, e, availableBytes, force);
  if (force) return;
  if (e.expectedWallTime_s > kLongestRunWithoutForce_s) {
    const std::string key = scene.time.steps ? "time.steps" : "time.duration";
    throw InputError(scene.sourcePath + ": " + key,
                     "the run would take about " + duration(e.expectedWallTime_s) + " (" +
                         count(e.steps) + " steps of " + sizeOf(e) + " on " +
                         std::to_string(e.threads) + " thread" + (e.threads == 1 ? "" : "s") +
                         "), more than the " + duration(kLongestRunWithoutForce_s) +
                         " started without --force; shorten " + key +
                         " or increase ice.dx, or pass --force");
  }
}

}  // namespace propice
