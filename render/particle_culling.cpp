// Particle culling: a uniform hash grid of cell size dx answers "is there a particle near q?".
#include "render/particle_culling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <unordered_map>

namespace propice {
namespace {

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    // Large odd multipliers spread neighbouring cells over the table.
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

// Particles bucketed by cell; buckets store particle indices.
class HashGrid {
 public:
  HashGrid(const std::vector<float>& positions, double cell) : positions_(positions), cell_(cell) {
    const std::size_t n = positions.size() / 3;
    cells_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) cells_[keyOf(point(i))].push_back(static_cast<int>(i));
  }

  // Squared distance to the nearest particle other than `self` within one cell of q.
  double nearestSquared(const double* q, std::ptrdiff_t self) const {
    const CellKey c = keyOf(q);
    double best = std::numeric_limits<double>::infinity();
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == cells_.end()) continue;
          for (int j : it->second) {
            if (j == self) continue;
            const float* p = &positions_[3 * static_cast<std::size_t>(j)];
            const double ex = p[0] - q[0], ey = p[1] - q[1], ez = p[2] - q[2];
            best = std::min(best, ex * ex + ey * ey + ez * ez);
          }
        }
    return best;
  }

  std::array<double, 3> point(std::size_t i) const {
    const float* p = &positions_[3 * i];
    return {p[0], p[1], p[2]};
  }

 private:
  CellKey keyOf(const std::array<double, 3>& p) const { return keyOf(p.data()); }
  CellKey keyOf(const double* p) const {
    return {static_cast<std::int64_t>(std::floor(p[0] / cell_)),
            static_cast<std::int64_t>(std::floor(p[1] / cell_)),
            static_cast<std::int64_t>(std::floor(p[2] / cell_))};
  }

  const std::vector<float>& positions_;
  double cell_;
  std::unordered_map<CellKey, std::vector<int>, CellKeyHash> cells_;
};

}  // namespace

double estimateLatticeSpacing(const std::vector<float>& positions) {
  const std::size_t n = positions.size() / 3;
  if (n < 2) return 0;
  // A first guess from the bounding box volume per particle, then the exact nearest distance
  // for a sample: the guess only sizes the grid cells.
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = positions[k];
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min<double>(lo[k], positions[3 * i + k]);
      hi[k] = std::max<double>(hi[k], positions[3 * i + k]);
    }
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
  double volume = 1;
  int flatAxes = 0;
  for (int k = 0; k < 3; ++k) {
    const double side = hi[k] - lo[k];
    if (side > 1e-6 * extent) {
      volume *= side;
    } else {
      ++flatAxes;
    }
  }
  if (extent <= 0) return 0;
  const double guess = std::pow(volume / static_cast<double>(n), 1.0 / (3 - std::min(flatAxes, 2)));
  // Cells two guesses wide, so that a nearest neighbour at up to ~2 guesses is still found.
  const HashGrid grid(positions, 2 * guess);
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  std::vector<double> nearest;
  for (std::size_t i = 0; i < n; i += stride) {
    const auto p = grid.point(i);
    const double d2 = grid.nearestSquared(p.data(), static_cast<std::ptrdiff_t>(i));
    if (std::isfinite(d2)) nearest.push_back(std::sqrt(d2));
  }
  if (nearest.empty()) return guess;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

std::vector<std::uint8_t> surfaceMask(const std::vector<float>& positions, double dx,
                                      std::vector<float>* outwardNormals) {
  const std::size_t n = positions.size() / 3;
  std::vector<std::uint8_t> surface(n, 1);
  if (outwardNormals) outwardNormals->assign(3 * n, 0.0f);
  if (n == 0 || !(dx > 0)) return surface;
  const HashGrid grid(positions, dx);
  const double tolerance2 = (0.3 * dx) * (0.3 * dx);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = grid.point(i);
    double normal[3] = {0, 0, 0};
    bool interior = true;
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {-1.0, 1.0}) {
        double q[3] = {p[0], p[1], p[2]};
        q[axis] += sign * dx;
        if (!(grid.nearestSquared(q, static_cast<std::ptrdiff_t>(i)) <= tolerance2)) {
          interior = false;
          normal[axis] += sign;
          if (!outwardNormals) break;
        }
      }
    surface[i] = interior ? 0 : 1;
    if (outwardNormals && !interior) {
      const double len =
          std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
      // Opposite gaps (a one-particle sheet) cancel: leave the normal zero.
      if (len > 0)
        for (int k = 0; k < 3; ++k)
          (*outwardNormals)[3 * i + k] = static_cast<float>(normal[k] / len);
    }
  }
  return surface;
}

}  // namespace propice
