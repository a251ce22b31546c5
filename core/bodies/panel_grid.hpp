// PanelGrid: the contact broad phase. A uniform grid over a body's panels in the body
// frame, built once (the panels never move in their own frame), plus the exact segment and
// inside tests on the panels' triangles.
#pragma once
#include <cstdint>
#include <vector>

#include "core/bodies/panels.hpp"

namespace propice {

struct SegmentHit {
  bool hit = false;
  double t = 0;  // segment parameter of the first entering crossing, [0,1]
  int panel = -1;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // outward unit normal of the crossed triangle (body frame)
};

class PanelGrid {
 public:
  PanelGrid() = default;
  PanelGrid(const PanelMesh& mesh, double cellSize);

  // First crossing of segment a -> b from outside to inside (the direction opposes the
  // triangle's outward normal). Triangles are the two halves of each quad.
  SegmentHit firstEntry(const Vec3& a, const Vec3& b) const;
  // First crossing of segment a -> b from inside to outside (along the outward normal).
  SegmentHit firstExit(const Vec3& a, const Vec3& b) const;
  // True when p lies inside any closed panel group (ray parity per group).
  bool inside(const Vec3& p) const;
  // The nearest point on the surface to p and that triangle's outward normal.
  SegmentHit nearestSurface(const Vec3& p) const;

  const Vec3& lower() const { return lo_; }
  const Vec3& upper() const { return hi_; }
  std::size_t triangleCount() const { return tris_.size(); }
  // Triangle entries over all cells: a triangle is listed in every cell its box touches.
  std::size_t cellEntries() const { return items_.size(); }

 private:
  struct Triangle {
    Vec3 a, e1, e2;  // vertex a and edges b - a, c - a
    Vec3 normal;     // unit outward
    int panel;
    int group;
  };
  template <class Visit>
  void forEachCellIn(const Vec3& lo, const Vec3& hi, Visit&& visit) const;
  SegmentHit firstCrossing(const Vec3& a, const Vec3& b, bool entering) const;

  std::vector<Triangle> tris_;
  int groups_ = 0;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
  double inverseCell_ = 1;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;  // triangle indices by cell
};

}  // namespace propice
