// The row pass on vectors, one Highway source for every target (SSE4, AVX2, AVX-512, NEON,
// SVE): N bonds of the row at a time (N the target's lanes, at most 16), the row's last group
// masked. Partners' positions and the per-class constants are gathered by index (partners in
// the rows are not contiguous; the classes are a small table); the reactions go to the
// partners' 4-value records lane by lane, since two bonds of a row never share a partner but
// their records lie anywhere. The arithmetic is the generic pass's (pmb_row_pass.cpp,
// pmb_bond_scalar.hpp), branches made masks, including the yield in compression of an ice
// that crushes and the softening tail; the two agree to round-off (tests/test_vector_passes.cpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/physics/pmb_row_pass_vector.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/physics/bond_tail-inl.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/physics/pmb_vector_passes.hpp"
#include "core/physics/vector_lanes-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace propice {
namespace HWY_NAMESPACE {

template <class T>
HWY_INLINE void rowPassLanes(const RowInput<T>& in, RowOutput<T>& out) {
  constexpr unsigned kMaxLanes = 16;
  const hn::CappedTag<T, kMaxLanes> d;
  const hn::RebindToSigned<decltype(d)> di;  // gather indices, as wide as T
  using V = hn::Vec<decltype(d)>;
  using TI = hn::TFromD<decltype(di)>;
  const unsigned N = static_cast<unsigned>(hn::Lanes(d));
  const T* const flat = in.position[0].v;  // x, y, z, s0 of particle p at 4 p
  const T* const self = in.position[in.i].v;
  const V xi = hn::Set(d, self[0]), yi = hn::Set(d, self[1]), zi = hn::Set(d, self[2]);
  const V s0i = hn::Set(d, self[3]);
  const V zero = hn::Zero(d), infinity = hn::Set(d, __builtin_inf());
  const V nearZero = hn::Set(d, in.nearZero);
  const V srStiffness = hn::Set(d, in.srStiffness);
  const V halfSrStiffness = hn::Set(d, T(0.5) * in.srStiffness);
  V fx = zero, fy = zero, fz = zero, sMin = infinity, elastic = zero, repulsion = zero;
  V plasticWork = zero, tailWork = zero;
  const bool plastic = in.plasticSet != nullptr;
  const bool softens = plastic && in.softens;
  const V tailRatio = hn::Set(d, in.tail.ratio), tailInverse = hn::Set(d, in.tail.inverse);
  const V tailSlope = hn::Set(d, in.tail.slope);
  const V yieldStretch = hn::Set(d, plastic ? in.yieldStretch : T(0));
  const V minusYield = hn::Neg(yieldStretch);
  std::uint64_t anyBreaking = 0;
  HWY_ALIGN TI partnerIndex[kMaxLanes];
  HWY_ALIGN TI classIndex[kMaxLanes];
  HWY_ALIGN T lanes[5][kMaxLanes];  // the reactions and stretch, then the plastic sets
  for (std::uint32_t k = 0; k < in.count; k += N) {
    const unsigned n = in.count - k < N ? in.count - k : N;
    for (unsigned l = 0; l < N; ++l) {  // lanes past n: the row's own particle, class 0
      partnerIndex[l] = static_cast<TI>(4 * (l < n ? in.partner[k + l] : in.i));
      classIndex[l] = static_cast<TI>(l < n ? in.lengthClass[k + l] : 0);
    }
    const auto m = hn::FirstN(d, n);
    const auto intact = maskFromBits(d, zeroByteBits(in.broken + k, n));
    const auto pi = hn::Load(di, partnerIndex);
    const V xj = hn::GatherIndex(d, flat, pi), yj = hn::GatherIndex(d, flat + 1, pi);
    const V zj = hn::GatherIndex(d, flat + 2, pi), s0j = hn::GatherIndex(d, flat + 3, pi);
    const auto ci = hn::Load(di, classIndex);
    const V r0 = hn::GatherIndex(d, in.classTable, ci);
    const V inverse = hn::GatherIndex(d, in.classTable + kClassTableSize, ci);
    const V cbv2 = hn::GatherIndex(d, in.classTable + 2 * kClassTableSize, ci);
    const V energy = hn::GatherIndex(d, in.classTable + 3 * kClassTableSize, ci);
    const V dx = hn::Sub(xj, xi), dy = hn::Sub(yj, yi), dz = hn::Sub(zj, zi);
    const V r = hn::Sqrt(hn::MulAdd(dx, dx, hn::MulAdd(dy, dy, hn::Mul(dz, dz))));
    V dr = hn::Sub(r, r0);
    dr = hn::IfThenElseZero(hn::And(m, hn::Le(nearZero, hn::Abs(dr))), dr);
    V s = hn::Mul(dr, inverse);
    auto tailEnds = hn::FirstN(d, 0);
    if (plastic) {
      // The generic pass's yield in compression (pmb_bond_scalar.hpp), on lane groups.
      T* const setLanes = lanes[4];
      for (unsigned l = 0; l < N; ++l) setLanes[l] = l < n ? T(in.plasticSet[k + l]) : T(0);
      const V set = hn::Load(d, setLanes);
      s = hn::Sub(s, set);
      const auto yields = hn::And(intact, hn::Lt(s, minusYield));
      if (!hn::AllFalse(d, yields)) {
        const V newSet = hn::Add(hn::Add(s, set), yieldStretch);
        const V yielded = hn::Sub(set, newSet);
        plasticWork = addWhere(yields, plasticWork,
                               hn::Mul(hn::Add(energy, energy), hn::Mul(yieldStretch, yielded)));
        hn::Store(newSet, d, setLanes);
        const std::uint64_t yieldBits = bitsFromMask(d, yields);
        for (unsigned l = 0; l < n; ++l) {
          if (yieldBits >> l & 1u) in.plasticSet[k + l] = static_cast<double>(setLanes[l]);
        }
        s = hn::IfThenElse(yields, minusYield, s);
      }
      if (softens) {
        // The generic pass's softening tail (bond_tail.hpp); a lane that yielded in
        // compression is far from its cap.
        V tailSet = set, stepWork = zero;
        auto softened = hn::FirstN(d, 0);
        if (tensionTailLanes(d, hn::AndNot(yields, intact), hn::Min(s0i, s0j), tailRatio,
                             tailInverse, tailSlope, s, tailSet, stepWork, softened, tailEnds)) {
          tailWork = hn::MulAdd(hn::Add(energy, energy), stepWork, tailWork);
          hn::Store(tailSet, d, setLanes);
          const std::uint64_t softBits = bitsFromMask(d, softened);
          for (unsigned l = 0; l < n; ++l) {
            if (softBits >> l & 1u) in.plasticSet[k + l] = static_cast<double>(setLanes[l]);
          }
        }
      }
    }
    V scale = hn::IfThenElseZero(intact, hn::Mul(cbv2, s));
    elastic = addWhere(intact, elastic, hn::Mul(energy, hn::Mul(s, s)));
    const V sBond = hn::IfThenElse(intact, s, infinity);
    sMin = hn::Min(sMin, sBond);
    // LAMMPS: the bond breaks after this step's force, against the smaller of the two
    // ends' s0 of the last step.
    const auto breaks =
        softens ? tailEnds : hn::And(intact, hn::Or(hn::Lt(s0i, s), hn::Lt(s0j, s)));
    if (in.shortRange) {
      const V gap = hn::Sub(hn::GatherIndex(d, in.classTable + 4 * kClassTableSize, ci), r);
      const auto touching = hn::And(m, hn::Lt(zero, gap));
      scale = hn::IfThenElse(touching, hn::NegMulAdd(srStiffness, gap, scale), scale);
      repulsion = addWhere(touching, repulsion, hn::Mul(halfSrStiffness, hn::Mul(gap, gap)));
    }
    const V q = hn::IfThenElseZero(hn::And(m, hn::Lt(zero, r)), hn::Div(scale, r));
    const V gx = hn::Mul(q, dx), gy = hn::Mul(q, dy), gz = hn::Mul(q, dz);
    fx = hn::Add(fx, gx);
    fy = hn::Add(fy, gy);
    fz = hn::Add(fz, gz);
    hn::Store(gx, d, lanes[0]);
    hn::Store(gy, d, lanes[1]);
    hn::Store(gz, d, lanes[2]);
    hn::Store(sBond, d, lanes[3]);
    for (unsigned l = 0; l < n; ++l) {
      const std::uint32_t j = in.partner[k + l];
      T* target = j < out.ownedEnd ? out.accumulator[j].v : out.halo[j - out.ownedEnd].v;
      target[0] -= lanes[0][l];
      target[1] -= lanes[1][l];
      target[2] -= lanes[2][l];
      target[3] = target[3] < lanes[3][l] ? target[3] : lanes[3][l];
    }
    const std::uint64_t breakBits = bitsFromMask(d, breaks);
    for (unsigned l = 0; l < n; ++l)
      out.breaking[k + l] = static_cast<std::uint8_t>(breakBits >> l & 1u);
    anyBreaking |= breakBits;
  }
  out.force[0] = sumOfLanes(d, fx);
  out.force[1] = sumOfLanes(d, fy);
  out.force[2] = sumOfLanes(d, fz);
  out.minStretch = minOfLanes(d, sMin);
  out.elastic = sumOfLanes(d, elastic);
  out.repulsion = sumOfLanes(d, repulsion);
  out.plasticWork = sumOfLanes(d, plasticWork);
  out.tailWork = sumOfLanes(d, tailWork);
  out.anyBreaking = anyBreaking != 0;
}

void rowPassOnDoubles(const RowInput<double>& in, RowOutput<double>& out) {
  rowPassLanes(in, out);
}
void rowPassOnFloats(const RowInput<float>& in, RowOutput<float>& out) {
  rowPassLanes(in, out);
}
unsigned doubleLanes() {
  return static_cast<unsigned>(hn::Lanes(hn::ScalableTag<double>()));
}

}  // namespace HWY_NAMESPACE
}  // namespace propice
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace propice {

RowPassDouble vectorRowPassDouble(SimdTarget target) {
  return passOfTarget<RowPassDouble>(target, PROPICE_EACH_TARGET(rowPassOnDoubles));
}

RowPassFloat vectorRowPassFloat(SimdTarget target) {
  return passOfTarget<RowPassFloat>(target, PROPICE_EACH_TARGET(rowPassOnFloats));
}

unsigned vectorDoubleLanes(SimdTarget target) {
  using Lanes = unsigned (*)();
  const Lanes lanes = passOfTarget<Lanes>(target, PROPICE_EACH_TARGET(doubleLanes));
  return lanes ? lanes() : 0;
}

}  // namespace propice
#endif
