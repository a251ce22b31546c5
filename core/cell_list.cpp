// Counting-sort cell list.
#include "core/cell_list.hpp"

#include <algorithm>
#include <cmath>

namespace propice {

Eigen::Vector3i CellList::cellOf(const Vec3& p) const {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) {
    const int v = static_cast<int>(std::floor((p[a] - origin_[a]) * inverseCell_));
    // Points outside the binned box (moved since build) fall into the border cells.
    c[a] = std::clamp(v, 0, dims_[a] - 1);
  }
  return c;
}

void CellList::build(const std::vector<Vec3>& points, double cellSize) {
  Vec3 lo = Vec3::Constant(0), hi = Vec3::Constant(0);
  if (!points.empty()) {
    lo = hi = points[0];
    for (const Vec3& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  origin_ = lo;
  inverseCell_ = 1.0 / cellSize;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) * inverseCell_)) + 1);
  }
  const std::size_t cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  start_.assign(cells + 1, 0);
  std::vector<std::uint32_t> cellIndex(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c = cellOf(points[i]);
    cellIndex[i] = static_cast<std::uint32_t>(
        (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x());
    ++start_[cellIndex[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    items_[fill[cellIndex[i]]++] = static_cast<std::uint32_t>(i);
  }
}

}  // namespace propice
