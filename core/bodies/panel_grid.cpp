// Broad phase and exact tests of segments and points against a body's triangles.
#include "core/bodies/panel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace propice {

namespace {

// Moller–Trumbore segment/triangle intersection; returns t in [0,1] or a negative value.
double segmentTriangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& e1,
                       const Vec3& e2) {
  const Vec3 p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-30) return -1;
  const double inv = 1.0 / det;
  const Vec3 s = origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return -1;
  const Vec3 q = s.cross(e1);
  const double v = dir.dot(q) * inv;
  if (v < 0 || u + v > 1) return -1;
  return e2.dot(q) * inv;
}

Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5 (Voronoi regions of the triangle).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

PanelGrid::PanelGrid(const PanelMesh& mesh, double cellSize) {
  groups_ = static_cast<int>(mesh.groupNames.size());
  for (std::size_t k = 0; k < mesh.quads.size(); ++k) {
    const auto& q = mesh.quads[k];
    // Split along 0-2; a quad with a repeated index yields one degenerate half, skipped.
    const int halves[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& h : halves) {
      const Vec3 a = mesh.vertices[h[0]], b = mesh.vertices[h[1]], c = mesh.vertices[h[2]];
      const Vec3 n = (b - a).cross(c - a);
      if (n.norm() < 1e-20) continue;
      tris_.push_back({a, b - a, c - a, n.normalized(), static_cast<int>(k), mesh.group[k]});
    }
  }
  lo_ = Vec3::Constant(std::numeric_limits<double>::max());
  hi_ = -lo_;
  for (const Triangle& t : tris_) {
    for (const Vec3& v : {t.a, Vec3(t.a + t.e1), Vec3(t.a + t.e2)}) {
      lo_ = lo_.cwiseMin(v);
      hi_ = hi_.cwiseMax(v);
    }
  }
  if (tris_.empty()) lo_ = hi_ = Vec3::Zero();
  inverseCell_ = 1.0 / cellSize;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil((hi_[a] - lo_[a]) * inverseCell_)));
  }
  const std::size_t cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<std::vector<std::uint32_t>> lists(cells);
  for (std::size_t t = 0; t < tris_.size(); ++t) {
    const Triangle& tr = tris_[t];
    const Vec3 b = tr.a + tr.e1, c = tr.a + tr.e2;
    const Vec3 tlo = tr.a.cwiseMin(b).cwiseMin(c), thi = tr.a.cwiseMax(b).cwiseMax(c);
    forEachCellIn(tlo, thi,
                  [&](std::size_t cell) { lists[cell].push_back(static_cast<std::uint32_t>(t)); });
  }
  start_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] = start_[c] + lists[c].size();
  items_.reserve(start_.back());
  for (const auto& l : lists) items_.insert(items_.end(), l.begin(), l.end());
}

template <class Visit>
void PanelGrid::forEachCellIn(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  Eigen::Vector3i a, b;
  for (int k = 0; k < 3; ++k) {
    if (hi[k] < lo_[k] || lo[k] > hi_[k]) return;
    a[k] =
        std::clamp(static_cast<int>(std::floor((lo[k] - lo_[k]) * inverseCell_)), 0, dims_[k] - 1);
    b[k] =
        std::clamp(static_cast<int>(std::floor((hi[k] - lo_[k]) * inverseCell_)), 0, dims_[k] - 1);
  }
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int x = a.x(); x <= b.x(); ++x) {
        visit((static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x);
      }
}

SegmentHit PanelGrid::firstEntry(const Vec3& a, const Vec3& b) const {
  return firstCrossing(a, b, true);
}

SegmentHit PanelGrid::firstExit(const Vec3& a, const Vec3& b) const {
  return firstCrossing(a, b, false);
}

SegmentHit PanelGrid::firstCrossing(const Vec3& a, const Vec3& b, bool entering) const {
  SegmentHit best;
  const Vec3 dir = b - a;
  if (dir.squaredNorm() == 0) return best;
  double bestT = 2;
  forEachCellIn(a.cwiseMin(b), a.cwiseMax(b), [&](std::size_t cell) {
    for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
      const Triangle& tr = tris_[items_[k]];
      // Grazing crosses neither way; an entry runs against the outward normal, an exit with it.
      const double along = dir.dot(tr.normal);
      if (entering ? along >= 0 : along <= 0) continue;
      const double t = segmentTriangle(a, dir, tr.a, tr.e1, tr.e2);
      if (t >= 0 && t <= 1 && t < bestT) {
        bestT = t;
        best.hit = true;
        best.t = t;
        best.panel = tr.panel;
        best.normal = tr.normal;
      }
    }
  });
  if (best.hit) best.point = a + best.t * dir;
  return best;
}

bool PanelGrid::inside(const Vec3& p) const {
  if ((p - lo_).minCoeff() < 0 || (hi_ - p).minCoeff() < 0) return false;
  // A ray along +x, tilted by irrational-looking amounts so that it does not run exactly
  // through edges of the regular panel layout; parity of crossings per closed group.
  const Vec3 dir =
      Vec3(1.0, 1.3e-4 * std::sqrt(2.0), 0.7e-4 * std::sqrt(3.0)) * (hi_.x() - p.x() + 1e-9);
  const Vec3 end = p + dir;
  std::vector<int> crossings(static_cast<std::size_t>(std::max(groups_, 1)), 0);
  std::vector<std::uint32_t> seen;
  forEachCellIn(p.cwiseMin(end), p.cwiseMax(end), [&](std::size_t cell) {
    for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) seen.push_back(items_[k]);
  });
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  for (std::uint32_t idx : seen) {
    const Triangle& tr = tris_[idx];
    const double t = segmentTriangle(p, dir, tr.a, tr.e1, tr.e2);
    if (t > 0 && t <= 1) ++crossings[static_cast<std::size_t>(tr.group)];
  }
  for (int c : crossings) {
    if (c % 2 == 1) return true;
  }
  return false;
}

SegmentHit PanelGrid::nearestSurface(const Vec3& p) const {
  SegmentHit best;
  double bestD2 = std::numeric_limits<double>::max();
  for (const Triangle& tr : tris_) {
    const Vec3 q = closestOnTriangle(p, tr.a, tr.a + tr.e1, tr.a + tr.e2);
    const double d2 = (q - p).squaredNorm();
    if (d2 < bestD2) {
      bestD2 = d2;
      best.hit = true;
      best.point = q;
      best.normal = tr.normal;
      best.panel = tr.panel;
    }
  }
  return best;
}

}  // namespace propice
