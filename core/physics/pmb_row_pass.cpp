// The generic row pass (one bond at a time) and the choice of the pass by instruction set.
#include "core/physics/pmb_row_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/physics/pmb_bond_scalar.hpp"
#include "core/physics/pmb_vector_passes.hpp"

namespace propice {

namespace {
template <class T>
void rowPassScalar(const RowInput<T>& in, RowOutput<T>& out) {
  const Packed4<T>& pi = in.position[in.i];
  const T infinity = std::numeric_limits<T>::infinity();
  T fx = 0, fy = 0, fz = 0, sMin = infinity, elastic = 0, repulsion = 0, plasticWork = 0;
  T tailWork = 0;
  const TensionTail<T>* tail = in.softens ? &in.tail : nullptr;
  bool anyBreaking = false;
  for (std::uint32_t k = 0; k < in.count; ++k) {
    const Packed4<T>& pj = in.position[in.partner[k]];
    const T dx = pj.v[0] - pi.v[0];
    const T dy = pj.v[1] - pi.v[1];
    const T dz = pj.v[2] - pi.v[2];
    const ClassConstants<T>& bondClass = in.classes[in.lengthClass[k]];
    const ScalarBond<T> bond =
        in.plasticSet
            ? scalarBond(dx, dy, dz, bondClass, in.broken[k] == 0, std::min(pi.v[3], pj.v[3]),
                         in.shortRange, in.srStiffness, in.nearZero,
                         static_cast<T>(in.plasticSet[k]), in.yieldStretch, tail)
            : scalarBond(dx, dy, dz, bondClass, in.broken[k] == 0, std::min(pi.v[3], pj.v[3]),
                         in.shortRange, in.srStiffness, in.nearZero);
    if (in.plasticSet && bond.yielded > 0) {
      in.plasticSet[k] = static_cast<double>(bond.set);
      plasticWork += 2 * bondClass.energy * in.yieldStretch * bond.yielded;  // cbv2 s_y |xi| ds
    }
    if (bond.softened) {
      in.plasticSet[k] = static_cast<double>(bond.set);
      tailWork += 2 * bondClass.energy * bond.tailWork;
    }
    const T gx = bond.gx, gy = bond.gy, gz = bond.gz, sBond = bond.stretch;
    const bool breaks = bond.breaks;
    elastic += bond.elastic;
    repulsion += bond.repulsion;
    sMin = std::min(sMin, sBond);
    fx += gx;
    fy += gy;
    fz += gz;
    const std::uint32_t j = in.partner[k];
    Packed4<T>& target = j < out.ownedEnd ? out.accumulator[j] : out.halo[j - out.ownedEnd];
    target.v[0] -= gx;
    target.v[1] -= gy;
    target.v[2] -= gz;
    target.v[3] = std::min(target.v[3], sBond);
    out.breaking[k] = breaks ? 1 : 0;
    anyBreaking |= breaks;
  }
  out.force[0] = fx;
  out.force[1] = fy;
  out.force[2] = fz;
  out.minStretch = sMin;
  out.elastic = elastic;
  out.repulsion = repulsion;
  out.plasticWork = plasticWork;
  out.tailWork = tailWork;
  out.anyBreaking = anyBreaking;
}

}  // namespace

void rowPassGeneric(const RowInput<double>& in, RowOutput<double>& out) {
  rowPassScalar(in, out);
}
void rowPassGeneric(const RowInput<float>& in, RowOutput<float>& out) {
  rowPassScalar(in, out);
}

RowPassDouble rowPassDouble(SimdTarget target) {
  const RowPassDouble vector = vectorRowPassDouble(target);
  return vector ? vector : static_cast<RowPassDouble>(rowPassGeneric);
}

RowPassFloat rowPassFloat(SimdTarget target) {
  const RowPassFloat vector = vectorRowPassFloat(target);
  return vector ? vector : static_cast<RowPassFloat>(rowPassGeneric);
}

}  // namespace propice
