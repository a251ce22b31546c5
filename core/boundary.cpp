// Held faces and initial velocities.
#include "core/boundary.hpp"

#include <cmath>
#include <limits>

namespace propice {

std::vector<std::uint8_t> heldParticles(const BoundarySpec& boundary,
                                        const std::vector<Vec3>& reference, double horizon) {
  std::vector<std::uint8_t> held(reference.size(), 0);
  if (boundary.heldFace == "none" || reference.empty()) return held;
  const int axis = boundary.heldFace[1] - 'x';
  const bool upper = boundary.heldFace[0] == '+';
  double extreme = upper ? -std::numeric_limits<double>::max() : std::numeric_limits<double>::max();
  for (const Vec3& p : reference)
    extreme = upper ? std::max(extreme, p[axis]) : std::min(extreme, p[axis]);
  const double depth = boundary.heldDepth > 0 ? boundary.heldDepth : horizon;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const double distance = upper ? extreme - reference[i][axis] : reference[i][axis] - extreme;
    held[i] = distance < depth - 1e-12 ? 1 : 0;
  }
  return held;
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
