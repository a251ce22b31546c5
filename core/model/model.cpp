// Model set-up: lattice, bonds, supports, bodies and the time step, with the checks that
// turn a physically invalid scene into a clear error.
#include "core/model/model.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "core/base/errors.hpp"
#include "core/bodies/reach.hpp"
#include "core/ice/boundary.hpp"
#include "core/ice/lattice.hpp"
#include "core/ice/particle_order.hpp"

namespace propice {

namespace {
std::string seconds(double s) {
  std::ostringstream o;
  o.precision(4);
  o << s << " s";
  return o.str();
}
// The absorbing layer's damping rate per reference particle (empty without a layer): 0 inside,
// rising as s^2 across the outer `a` horizons of the margin (s from 0 to 1, in quarter-horizon
// steps found by classifying the reach at smaller margins) to the graded layer's peak rate
// for a design reflection R (ice.auto_absorbing_reflection, 1 %; core/ice/boundary.hpp).
std::vector<float> absorbingLayer(const Model& model, const Vec3& iceVelocity,
                                  const std::vector<ReachClass>& reach) {
  const IceSpec& ice = model.scene.ice;
  const double a = ice.autoAbsorbingHorizons;
  if (!(a > 0)) return {};
  const double horizon = model.material.horizon;
  const double duration = *model.scene.time.duration;
  const double maxRate = gradedLayerPeakRate(ice, a * horizon, ice.autoAbsorbingReflection);
  const int levels = std::max(1, static_cast<int>(std::ceil(4 * a)));
  std::vector<float> rate(model.reference.size(), 0.0f);
  std::vector<std::uint8_t> placed(model.reference.size(), 0);
  for (std::size_t i = 0; i < reach.size(); ++i) placed[i] = reach[i] == ReachClass::Outside;
  // Level j: within (k - a (1 - j / levels)) horizons of the reach; a particle first found
  // inside at level j lies at depth s = j / levels into the layer.
  for (int j = 0; j < levels; ++j) {
    const double within = (ice.autoMarginHorizons - a * (1.0 - double(j) / levels)) * horizon;
    // classifyReach calls "Free" what lies within (margin - one horizon).
    const std::vector<ReachClass> inside = classifyReach(model.reference, model.bodies, iceVelocity,
                                                         duration, within + horizon, horizon);
    const double s = double(j) / levels;
    for (std::size_t i = 0; i < reach.size(); ++i) {
      if (placed[i] || inside[i] != ReachClass::Free) continue;
      rate[i] = static_cast<float>(maxRate * s * s);
      placed[i] = 1;
    }
  }
  for (std::size_t i = 0; i < reach.size(); ++i) {
    if (!placed[i]) rate[i] = static_cast<float>(maxRate);  // the outermost quarter horizon
  }
  return rate;
}

// ice.extent = "auto": drop the particles no body can reach (plus the margin) and hold the
// last horizon of what is kept, where the block was cut.
void keepReachablePart(Model& model) {
  const Scene& scene = model.scene;
  if (model.bodies.empty()) {
    throw InputError(scene.sourcePath + ": ice.extent", "\"auto\" needs at least one [[body]]");
  }
  if (!scene.time.duration) {
    throw InputError(scene.sourcePath + ": ice.extent",
                     "\"auto\" needs time.duration (the reach depends on how long the run is)");
  }
  const Vec3 iceVelocity = scene.boundary.feedVelocity.squaredNorm() > 0
                               ? scene.boundary.feedVelocity
                               : scene.ice.initialVelocity;
  const double horizon = model.material.horizon;
  const std::vector<ReachClass> reach =
      classifyReach(model.reference, model.bodies, iceVelocity, *scene.time.duration,
                    scene.ice.autoMarginHorizons * horizon, horizon);
  // Upstream cut faces: a held particle one margin behind the reach along the ice's travel,
  // so that the same particle moved one margin forward would be in the reach.
  std::vector<ReachClass> ahead;
  if (scene.ice.autoHoldUpstreamOnly) {
    if (!(iceVelocity.squaredNorm() > 0)) {
      throw InputError(scene.sourcePath + ": ice.auto_held_faces",
                       "\"upstream\" needs a feed velocity (boundary.feed_velocity)");
    }
    const Vec3 shift = iceVelocity.normalized() * scene.ice.autoMarginHorizons * horizon;
    std::vector<Vec3> moved = model.reference;
    for (Vec3& p : moved) p += shift;
    ahead = classifyReach(moved, model.bodies, iceVelocity, *scene.time.duration,
                          scene.ice.autoMarginHorizons * horizon, horizon);
  }
  const std::vector<float> absorb = absorbingLayer(model, iceVelocity, reach);
  for (const std::string& face : kBlockFaces) {
    const std::vector<double> depth = depthInsideFace(face, model.reference);
    bool kept = false;
    for (std::size_t i = 0; i < reach.size() && !kept; ++i) {
      kept = depth[i] < 0.5 * model.material.dx && reach[i] != ReachClass::Outside;
    }
    if (!kept) model.removedFaces.push_back(face);
  }
  std::vector<Vec3> kept;
  std::vector<std::uint8_t> held;
  std::vector<float> rate;
  for (std::size_t i = 0; i < model.reference.size(); ++i) {
    if (reach[i] == ReachClass::Outside) continue;
    kept.push_back(model.reference[i]);
    const bool heldFace =
        reach[i] == ReachClass::Held && (ahead.empty() || ahead[i] == ReachClass::Free);
    held.push_back(model.held[i] || heldFace ? 1 : 0);
    if (!absorb.empty() || !model.absorbRate.empty()) {
      const float own = absorb.empty() ? 0.0f : absorb[i];
      const float face = model.absorbRate.empty() ? 0.0f : model.absorbRate[i];
      rate.push_back(held.back() ? 0.0f : std::max(own, face));
    }
  }
  if (kept.empty()) {
    throw InputError(scene.sourcePath + ": ice.extent",
                     "no body reaches the block during the run; use extent = \"block\"");
  }
  model.reference = std::move(kept);
  model.held = std::move(held);
  model.absorbRate = std::move(rate);
}

}  // namespace

std::vector<std::string> removedReflectingFaces(const Model& model) {
  const BoundarySpec& boundary = model.scene.boundary;
  std::vector<std::string> out;
  for (const std::string& face : model.removedFaces) {
    const bool absorbing = std::find(boundary.absorbingFaces.begin(), boundary.absorbingFaces.end(),
                                     face) != boundary.absorbingFaces.end();
    if (face != boundary.heldFace && !absorbing) out.push_back(face);
  }
  return out;
}

double stableTimeStep(const PmbMaterial& material, const BondList& bonds, std::size_t particles) {
  // Each bond contributes to both ends' sums.
  std::vector<double> sum(particles, 0.0);
  for (std::size_t i = 0; i < particles; ++i) {
    for (std::uint32_t b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b) {
      const double term = material.volume * bonds.classFactor[bonds.lengthClass[b]] *
                          material.micromodulus / bonds.length(b);
      sum[i] += term;
      sum[bonds.partner[b]] += term;
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (double s : sum) {
    if (s > 0) dt = std::min(dt, std::sqrt(2.0 * material.density / s));
  }
  return dt;
}

double stableTimeStepWithRepulsion(const Model& model) {
  const double bound = model.time.stableBound;
  const double repulsionRate =
      18.0 * pmbShortRangeStiffness(model.material) / (2.0 * model.particleMass);
  return 1.0 / std::sqrt(1.0 / (bound * bound) + repulsionRate);
}

std::shared_ptr<const Model> buildModel(const Scene& scene, BondLayout layout) {
  auto model = std::make_shared<Model>();
  model->scene = scene;
  model->simd = resolveSimdTarget(scene.simd, scene.sourcePath + ": simd");
  model->bondLayout = layout;
  model->material = makeMaterial(scene.ice);
  const PmbMaterial& mat = model->material;
  if (scene.ice.softeningTail && mat.softeningRatio < 1) {
    const double brittle = pmbFractureEnergy(mat.criticalStretch, mat.bulkModulus, mat.horizon);
    throw InputError(scene.sourcePath + ": ice.fracture_energy",
                     "with bond_law = \"softening\" must be at least " + std::to_string(brittle) +
                         " J/m^2, what the brittle bond dissipates at this critical_stretch and "
                         "horizon (a tail cannot take less than none); got " +
                         std::to_string(scene.ice.fractureEnergy));
  }
  model->reference = makeLattice(scene.ice);
  if (model->reference.empty()) {
    throw InputError(scene.sourcePath + ": ice", "the block holds no particle at this dx");
  }
  if (model->reference.size() > kMaxParticles) {
    throw InputError(scene.sourcePath + ": ice.dx", "gives more particles than supported");
  }
  model->particleMass = mat.density * mat.volume;
  model->fullBlockParticles = model->reference.size();
  model->held = heldParticles(scene.boundary, model->reference, mat.horizon);
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    model->bodies.push_back(makeRigidBody(scene.bodies[b], mat.dx));
  }
  // On the whole block, before the auto domain cuts it: the faces are the block's.
  model->absorbRate =
      absorbingFaceRates(scene.boundary, scene.ice, model->reference, model->held, mat.horizon);
  if (scene.ice.autoExtent) keepReachablePart(*model);
  std::vector<std::uint32_t> order = localityOrder(model->reference, mat.dx);
  applyOrder(model->reference, order);
  applyOrder(model->held, order);
  if (!model->absorbRate.empty()) applyOrder(model->absorbRate, order);
  model->bonds = buildBonds(model->reference, mat.horizon, mat.dx, scene.ice.partialVolume);
  for (std::size_t i = 0; i < model->held.size(); ++i) {
    if (model->held[i]) model->heldIndex.push_back(static_cast<std::uint32_t>(i));
  }

  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const RigidBody& body = model->bodies[b];
    const BodyPose pose = body.poseAt(0);
    std::size_t inside = 0;
    for (const Vec3& p : model->reference) {
      if (body.spec.indenterStiffness) {
        inside += (p - pose.translation).norm() < body.spec.radius;
      } else if ((p - pose.translation).norm() <= body.boundingRadius &&
                 body.grid.inside(pose.rotation.transpose() * (p - pose.translation))) {
        ++inside;
      }
    }
    if (inside > 0) {
      throw InputError(
          scene.sourcePath + ": body." + std::to_string(b) + " (" + body.spec.name + ")",
          "overlaps the ice at t = 0 (" + std::to_string(inside) +
              " particles inside it); move the body or the block apart");
    }
  }

  TimeStepInfo& time = model->time;
  time.stableBound = stableTimeStep(mat, model->bonds, model->particleCount());
  if (!std::isfinite(time.stableBound)) {
    throw InputError(scene.sourcePath + ": ice.horizon_factor",
                     "no particle has a bond; increase horizon_factor or the block size");
  }
  if (scene.time.dt) {
    time.dt = *scene.time.dt;
    if (time.dt > time.stableBound && !scene.time.allowUnstableDt) {
      throw InputError(scene.sourcePath + ": time.dt",
                       "is " + seconds(time.dt) + ", above the stable bound " +
                           seconds(time.stableBound) +
                           " (Silling & Askari 2005); lower it, or set "
                           "time.allow_unstable_dt = true for a stability study");
    }
  } else {
    time.dt = scene.time.safetyFactor * time.stableBound;
    if (scene.time.safetyFactor > 1 && !scene.time.allowUnstableDt) {
      throw InputError(scene.sourcePath + ": time.safety_factor",
                       "is above 1, which exceeds the stable bound; set "
                       "time.allow_unstable_dt = true for a stability study");
    }
  }
  time.steps = scene.time.steps
                   ? *scene.time.steps
                   : static_cast<long>(std::ceil(*scene.time.duration / time.dt - 1e-9));
  for (float rate : model->absorbRate) {
    model->absorbHalfStepDecay.push_back(std::exp(-rate * (0.5 * time.dt)));
  }
  return model;
}

int steppingThreads(const Model& model, int requested) {
  return steppingThreadsFor(model.bonds.size(), requested);
}

int steppingThreadsFor(std::size_t bonds, int requested) {
  if (requested > 0) return requested;
  const int available = omp_get_max_threads();
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (env && *env) return available;
  const auto wanted = static_cast<int>(
      std::min<std::size_t>(1024, (bonds + kBondsPerThread - 1) / kBondsPerThread));
  return std::clamp(wanted, 1, std::max(1, available));
}

}  // namespace propice
