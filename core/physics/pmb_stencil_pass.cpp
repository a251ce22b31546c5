// The generic stencil pass (one bond at a time) and the choice of the pass by instruction set.
#include "core/physics/pmb_stencil_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/physics/pmb_bond_scalar.hpp"
#include "core/physics/pmb_vector_passes.hpp"

namespace propice {

namespace {

template <class T>
void stencilPassScalar(const StencilInput<T>& in, const StencilRun& run, StencilOutput<T>& out) {
  const T infinity = std::numeric_limits<T>::infinity();
  constexpr unsigned W = kStencilLanes<T>;
  using Mask = StencilMask<T>;
  T elastic = 0, repulsion = 0, plasticWork = 0, tailWork = 0;
  const TensionTail<T>* tail = in.softens ? &in.tail : nullptr;
  for (std::uint32_t k = 0; k < run.length; ++k) {
    const std::uint32_t i = run.start + k;
    if (in.rowActive && !in.rowActive[i]) continue;
    T fx = 0, fy = 0, fz = 0, sMin = infinity;
    for (std::uint32_t t = run.firstTask; t < run.firstTask + run.taskCount; ++t) {
      const StencilTask& task = in.tasks[t];
      if (k < task.begin || k >= task.end) continue;
      const std::uint32_t j = static_cast<std::uint32_t>(static_cast<std::int64_t>(i) + task.delta);
      const std::uint32_t word = (k / W) * run.taskCount + (t - run.firstTask);
      const Mask bit = static_cast<Mask>(1u << (k % W));
      const T dx = in.x[j] - in.x[i], dy = in.y[j] - in.y[i], dz = in.z[j] - in.z[i];
      const ClassConstants<T>& bondClass = in.classes[task.lengthClass];
      const bool intact = !(out.broken[word] & bit);
      const T s0Smaller = std::min(in.s0[i], in.s0[j]);
      T* const set = in.plasticSet ? in.plasticSet + word * W + k % W : nullptr;
      const ScalarBond<T> bond =
          set ? scalarBond(dx, dy, dz, bondClass, intact, s0Smaller, in.shortRange, in.srStiffness,
                           in.nearZero, *set, in.yieldStretch, tail)
              : scalarBond(dx, dy, dz, bondClass, intact, s0Smaller, in.shortRange, in.srStiffness,
                           in.nearZero);
      if (set && (bond.yielded > 0 || bond.softened)) {
        *set = bond.set;
        if (bond.yielded > 0) plasticWork += 2 * bondClass.energy * in.yieldStretch * bond.yielded;
        tailWork += 2 * bondClass.energy * bond.tailWork;
        out.yields[out.yieldCount++] = {word, bit};
      }
      if (bond.breaks) {
        out.broken[word] = static_cast<Mask>(out.broken[word] | bit);
        out.breaks[out.breakCount++] = {word, bit};
      }
      const T gx = bond.gx, gy = bond.gy, gz = bond.gz, sBond = bond.stretch;
      elastic += bond.elastic;
      repulsion += bond.repulsion;
      fx += gx;
      fy += gy;
      fz += gz;
      sMin = std::min(sMin, sBond);
      const std::uint32_t jj = j - out.base;
      out.fx[jj] -= gx;
      out.fy[jj] -= gy;
      out.fz[jj] -= gz;
      out.sMin[jj] = std::min(out.sMin[jj], sBond);
    }
    const std::uint32_t ii = i - out.base;
    out.fx[ii] += fx;
    out.fy[ii] += fy;
    out.fz[ii] += fz;
    out.sMin[ii] = std::min(out.sMin[ii], sMin);
  }
  out.elastic += elastic;
  out.repulsion += repulsion;
  out.plasticWork += plasticWork;
  out.tailWork += tailWork;
}

}  // namespace

void stencilPassGeneric(const StencilInput<double>& in, const StencilRun& run,
                        StencilOutput<double>& out) {
  stencilPassScalar(in, run, out);
}
void stencilPassGeneric(const StencilInput<float>& in, const StencilRun& run,
                        StencilOutput<float>& out) {
  stencilPassScalar(in, run, out);
}

StencilPassDouble stencilPassDouble(SimdTarget target) {
  const StencilPassDouble vector = vectorStencilPassDouble(target);
  return vector ? vector : static_cast<StencilPassDouble>(stencilPassGeneric);
}

StencilPassFloat stencilPassFloat(SimdTarget target) {
  const StencilPassFloat vector = vectorStencilPassFloat(target);
  return vector ? vector : static_cast<StencilPassFloat>(stencilPassGeneric);
}

}  // namespace propice
