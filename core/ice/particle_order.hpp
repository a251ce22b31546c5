// The order particles are stored in: lexicographic in lattice cells, over the axes of
// `latticeAxes`. It is the lattice stencil's kernel order (core/ice/lattice_stencil.hpp), so that
// on a lattice block the kernel's particles are the model's in the same order: a thread's share
// of the bond pass is then a contiguous range of the model's particles, the same range the
// per-particle loops (kicks, drift, layers; static OpenMP schedules) give that thread. With the
// two orders different, half the forces a thread wrote were kicked by the other core and half
// the positions it packed were moved there: on 2 cores the kicks and the packing took 3-4.6x
// the time they took on one thread (the default scene, perf, AMD EPYC Zen 5). The slowest axis
// is a long one, so the row pass's working set (every particle between i and its farthest
// partner, `horizon` planes of the other two axes) is a few slices of a thin cross-section:
// 0.17 MB for the 74 mm x 2.5 mm disk, which fits in L2. Thread blocks of consecutive rows are
// slabs with thin halos.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/base/vec3.hpp"

namespace propice {

// The lattice axes, slowest first: {slow, mid, fast} = {second longest, shortest, longest} by
// the span of the points (ties in axis order x, y, z). Long runs along the fastest axis fill the
// stencil's vector lanes; the two threads' blocks, split along the slowest, share the fewest
// bonds.
std::array<int, 3> latticeAxes(const Vec3& span);

// A permutation: position k of the new order holds old particle order[k].
std::vector<std::uint32_t> localityOrder(const std::vector<Vec3>& points, double dx);

// v[k] <- v[order[k]].
template <class T>
void applyOrder(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> sorted;
  sorted.reserve(v.size());
  for (std::uint32_t i : order) sorted.push_back(v[i]);
  v = std::move(sorted);
}

}  // namespace propice
