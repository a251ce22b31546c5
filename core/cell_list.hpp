// CellList: uniform grid binning of points (counting sort), for fixed-radius neighbour
// queries in O(N). Used to find bonds at set-up and unbonded close pairs during a run.
#pragma once
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace propice {

class CellList {
 public:
  // Bins `points` into cubic cells of edge `cellSize` over their bounding box.
  void build(const std::vector<Vec3>& points, double cellSize);

  // Calls visit(j) for every point j in the 27 cells around p (a superset of the points
  // within cellSize of p; the caller checks the distance).
  template <class Visit>
  void forEachNear(const Vec3& p, Visit&& visit) const {
    const Eigen::Vector3i c = cellOf(p);
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = c.z() + dz;
      if (z < 0 || z >= dims_.z()) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = c.y() + dy;
        if (y < 0 || y >= dims_.y()) continue;
        for (int dxc = -1; dxc <= 1; ++dxc) {
          const int x = c.x() + dxc;
          if (x < 0 || x >= dims_.x()) continue;
          const std::size_t cell = (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x;
          for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) visit(items_[k]);
        }
      }
    }
  }

 private:
  Eigen::Vector3i cellOf(const Vec3& p) const;

  Vec3 origin_ = Vec3::Zero();
  double inverseCell_ = 1;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> start_;  // cells + 1 offsets into items_
  std::vector<std::uint32_t> items_;  // point indices sorted by cell
};

}  // namespace propice
