// Held faces and initial velocities.
#include "core/ice/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace propice {

std::vector<double> depthInsideFace(const std::string& face, const std::vector<Vec3>& reference) {
  const int axis = face[1] - 'x';
  const bool upper = face[0] == '+';
  double extreme = upper ? -std::numeric_limits<double>::max() : std::numeric_limits<double>::max();
  for (const Vec3& p : reference)
    extreme = upper ? std::max(extreme, p[axis]) : std::min(extreme, p[axis]);
  std::vector<double> depth(reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    depth[i] = upper ? extreme - reference[i][axis] : reference[i][axis] - extreme;
  }
  return depth;
}

std::vector<std::uint8_t> heldParticles(const BoundarySpec& boundary,
                                        const std::vector<Vec3>& reference, double horizon) {
  std::vector<std::uint8_t> held(reference.size(), 0);
  if (boundary.heldFace == "none" || reference.empty()) return held;
  const std::vector<double> distance = depthInsideFace(boundary.heldFace, reference);
  const double depth = boundary.heldDepth > 0 ? boundary.heldDepth : horizon;
  for (std::size_t i = 0; i < reference.size(); ++i) held[i] = distance[i] < depth - 1e-12 ? 1 : 0;
  return held;
}

double gradedLayerPeakRate(const IceSpec& ice, double thickness, double reflection) {
  const double pWaveSpeed = std::sqrt(1.2 * ice.youngsModulus / ice.density);
  return 3 * pWaveSpeed * std::log(1.0 / reflection) / (2 * thickness);
}

std::vector<float> absorbingFaceRates(const BoundarySpec& boundary, const IceSpec& ice,
                                      const std::vector<Vec3>& reference,
                                      const std::vector<std::uint8_t>& held, double horizon) {
  if (boundary.absorbingFaces.empty() || reference.empty()) return {};
  const double thickness = boundary.absorbingLayerThickness(horizon);
  const double peak = gradedLayerPeakRate(ice, thickness, boundary.absorbingReflection);
  std::vector<float> rate(reference.size(), 0.0f);
  for (const std::string& face : boundary.absorbingFaces) {
    const std::vector<double> depth = depthInsideFace(face, reference);
    for (std::size_t i = 0; i < reference.size(); ++i) {
      // s = 1 on the outermost particle, 0 one layer thickness inside.
      const double s = 1.0 - depth[i] / thickness;
      if (s > 0 && !held[i]) rate[i] = std::max(rate[i], static_cast<float>(peak * s * s));
    }
  }
  return rate;
}

std::vector<Vec3> initialVelocities(const Scene& scene, const std::vector<Vec3>& reference,
                                    const std::vector<std::uint8_t>& held) {
  std::vector<Vec3> v(reference.size(), scene.ice.initialVelocity);
  const bool fed = scene.boundary.feedVelocity.squaredNorm() > 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (held[i] || (fed && scene.boundary.feedWholeBlock)) v[i] = scene.boundary.feedVelocity;
    if (held[i]) continue;
    if (scene.pulse.enabled) {
      const double z = (reference[i].x() - scene.pulse.center) / scene.pulse.width;
      v[i].x() += scene.pulse.amplitude * std::exp(-z * z);
    }
  }
  return v;
}

Vec3 rigidVelocity(const Scene& scene) {
  const bool fed = scene.boundary.feedVelocity.squaredNorm() > 0;
  return fed && scene.boundary.feedWholeBlock ? scene.boundary.feedVelocity
                                              : scene.ice.initialVelocity;
}

}  // namespace propice
