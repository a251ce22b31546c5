#include "core/ice/particle_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace propice {

std::array<int, 3> latticeAxes(const Vec3& span) {
  std::array<int, 3> bySpan = {0, 1, 2};
  std::stable_sort(bySpan.begin(), bySpan.end(), [&](int a, int b) { return span[a] > span[b]; });
  return {bySpan[1], bySpan[2], bySpan[0]};
}

std::vector<std::uint32_t> localityOrder(const std::vector<Vec3>& points, double dx) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  if (points.empty()) return order;
  const Bounds3 bounds = boundsOf(points);
  const Vec3& lo = bounds.lo;
  const std::array<int, 3> axes = latticeAxes(bounds.span());
  // Integer cell coordinates, so that points of one lattice plane compare equal exactly.
  std::vector<std::array<long, 3>> key(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int r = 0; r < 3; ++r) key[i][r] = std::lround((points[i][axes[r]] - lo[axes[r]]) / dx);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace propice
