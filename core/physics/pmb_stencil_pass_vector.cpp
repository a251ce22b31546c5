// The stencil pass on vectors, one Highway source for every target (SSE4, AVX2, AVX-512,
// NEON, SVE): a lane group of the layout (8 doubles, 16 floats of consecutive particles of
// the run, kStencilLanes) is taken in vectors of the target's width, N lanes at a time, and
// each walks the run's tasks. A task's partners are the same lanes shifted by its delta, so
// positions, s0 and the partners' accumulators move with contiguous loads and masked stores.
// The arithmetic is the generic pass's (pmb_stencil_pass.cpp), the yield in compression of an
// ice that crushes and the softening tail included, with 1/r from vector_lanes-inl.hpp; the two
// agree to round-off (tests/test_vector_passes.cpp).
//
// Masked-off lanes may address up to one lane group before or after a buffer: targets
// without masked loads (SSE4, NEON) read them whole (vector_lanes-inl.hpp maskedLoad), so
// every buffer the pass reads has kStencilGuard elements on each side (stencil_bond_loop.cpp).
// Masked stores: AVX2, AVX-512 and SVE store the lanes of the mask only, SSE4 lane by lane;
// NEON's (Highway 1.0) loads the whole vector, blends and stores it whole, writing the other
// lanes' own values back. That is safe because every buffer the pass stores to is the
// thread's own: its accumulators with their guards, the plastic sets of its own lane groups.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/physics/pmb_stencil_pass_vector.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "core/physics/bond_tail-inl.hpp"
#include "core/physics/pmb_stencil_pass.hpp"
#include "core/physics/pmb_vector_passes.hpp"
#include "core/physics/vector_lanes-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace propice {
namespace HWY_NAMESPACE {

// Loads and stores of a task's lanes: whole vectors when every lane takes part, as in most
// tasks inside the block, since AVX2's masked store (vmaskmov) costs several times a plain one
// on the AMD cores this was measured on, SSE4 stores masked lanes one by one and NEON loads,
// blends and stores the whole vector.
template <class D>
HWY_INLINE hn::Vec<D> loadLanes(bool whole, hn::Mask<D> m, D d, const hn::TFromD<D>* p) {
  return whole ? hn::LoadU(d, p) : maskedLoad(m, d, p);
}
template <class D>
HWY_INLINE void storeLanes(bool whole, hn::Vec<D> v, hn::Mask<D> m, D d, hn::TFromD<D>* p) {
  if (whole) {
    hn::StoreU(v, d, p);
  } else {
    hn::BlendedStore(v, m, d, p);
  }
}

template <class T>
HWY_INLINE void stencilPassLanes(const StencilInput<T>& in, const StencilRun& run,
                                 StencilOutput<T>& out) {
  constexpr unsigned W = kStencilLanes<T>;
  const hn::CappedTag<T, W> d;
  using V = hn::Vec<decltype(d)>;
  using Word = StencilMask<T>;
  const unsigned N = static_cast<unsigned>(hn::Lanes(d));  // a power of two, divides W
  const V zero = hn::Zero(d), infinity = hn::Set(d, __builtin_inf());
  const V nearZero = hn::Set(d, in.nearZero);
  const V srStiffness = hn::Set(d, in.srStiffness);
  const V halfSrStiffness = hn::Set(d, T(0.5) * in.srStiffness);
  V elastic = zero, repulsion = zero, plasticWork = zero, tailWork = zero;
  T* const sets = in.plasticSet;
  const bool softens = sets && in.softens;
  const V tailRatio = hn::Set(d, in.tail.ratio), tailInverse = hn::Set(d, in.tail.inverse);
  const V tailSlope = hn::Set(d, in.tail.slope);
  const V yieldStretch = hn::Set(d, sets ? in.yieldStretch : T(0));
  const V minusYield = hn::Neg(yieldStretch);
  StencilBreak* const yieldList = out.yields;
  std::uint32_t yieldCount = out.yieldCount;
  const StencilTask* tasks = in.tasks + run.firstTask;
  // Local copies: the stores below may alias anything as far as the compiler knows, and
  // would make it reload every pointer from `in` and `out` after each one.
  const T* const px = in.x;
  const T* const py = in.y;
  const T* const pz = in.z;
  const T* const ps0 = in.s0;
  const ClassConstants<T>* const classes = in.classes;
  T* const fxOut = out.fx;
  T* const fyOut = out.fy;
  T* const fzOut = out.fz;
  T* const sMinOut = out.sMin;
  const std::uint32_t base = out.base;
  Word* const brokenFlags = out.broken;
  StencilBreak* const breakList = out.breaks;
  std::uint32_t breakCount = out.breakCount;
  const bool shortRange = in.shortRange;
  const auto allLanes = hn::FirstN(d, N);
  for (unsigned g = 0; g < run.length; g += W) {
    Word* const groupFlags = brokenFlags + (g / W) * run.taskCount;
    for (unsigned c = 0; c < W && g + c < run.length; c += N) {
      const unsigned p0 = g + c;  // the run position of lane 0
      const std::uint32_t i0 = run.start + p0;
      const unsigned valid = run.length - p0 < N ? run.length - p0 : N;
      std::uint64_t mineBits = lowBits(valid);
      if (in.rowActive) mineBits &= ~zeroByteBits(in.rowActive + i0, valid);
      if (!mineBits) continue;
      const bool allMine = mineBits == lowBits(N);
      const auto mine = allMine ? allLanes : maskFromBits(d, mineBits);
      const V xi = loadLanes(allMine, mine, d, px + i0), yi = loadLanes(allMine, mine, d, py + i0);
      const V zi = loadLanes(allMine, mine, d, pz + i0),
              s0i = loadLanes(allMine, mine, d, ps0 + i0);
      V fx = zero, fy = zero, fz = zero, sMin = infinity;
      for (unsigned t = 0; t < run.taskCount; ++t) {
        const StencilTask& task = tasks[t];
        if (task.end <= p0 || task.begin >= p0 + N) continue;
        const unsigned lo = task.begin > p0 ? task.begin - p0 : 0;
        const unsigned hi = task.end - p0 < N ? task.end - p0 : N;
        const std::uint64_t laneBits = mineBits & lowBits(hi) & ~lowBits(lo);
        if (!laneBits) continue;
        const bool whole = laneBits == lowBits(N);
        const auto m = whole ? allLanes : maskFromBits(d, laneBits);
        const std::uint64_t brokenBits = (groupFlags[t] >> c) & lowBits(N);
        const auto intact = brokenBits ? maskFromBits(d, laneBits & ~brokenBits) : m;
        const std::uint32_t j0 = i0 + static_cast<std::uint32_t>(task.delta);
        const V xj = loadLanes(whole, m, d, px + j0), yj = loadLanes(whole, m, d, py + j0);
        const V zj = loadLanes(whole, m, d, pz + j0), s0j = loadLanes(whole, m, d, ps0 + j0);
        const ClassConstants<T>& bondClass = classes[task.lengthClass];
        const V dx = hn::Sub(xj, xi), dy = hn::Sub(yj, yi), dz = hn::Sub(zj, zi);
        const V r2 = hn::MulAdd(dx, dx, hn::MulAdd(dy, dy, hn::Mul(dz, dz)));
        // 1/r for the direction and r = r^2 / r; r = 0 (coincident) gives 1/r = inf, masked.
        const auto apart = hn::And(m, hn::Lt(zero, r2));
        const V rInverse = inverseSqrt(d, r2);
        const V r = hn::IfThenElseZero(apart, hn::Mul(r2, rInverse));
        V dr = hn::Sub(r, hn::Set(d, bondClass.r0));
        if constexpr (sizeof(T) == 8) {
          // LAMMPS's NEAR_ZERO: |r - r0| < 2.2e-16 m counts as 0. In float a nonzero dr is
          // never that small (positions a few mm from the origin resolve to ~1e-10 m).
          dr = hn::IfThenElseZero(hn::And(m, hn::Le(nearZero, hn::Abs(dr))), dr);
        }
        V s = hn::Mul(dr, hn::Set(d, bondClass.inverse));
        const V energy = hn::Set(d, bondClass.energy);
        auto tailEnds = hn::FirstN(d, 0);
        if (sets) {
          // The generic pass's yield in compression (pmb_bond_scalar.hpp), on lane groups.
          const std::uint32_t word = static_cast<std::uint32_t>(&groupFlags[t] - brokenFlags);
          T* const setLanes = sets + word * W + c;
          const V set = hn::LoadU(d, setLanes);
          s = hn::Sub(s, set);
          const auto yields = hn::And(intact, hn::Lt(s, minusYield));
          if (!hn::AllFalse(d, yields)) {
            const V newSet = hn::Add(hn::Add(s, set), yieldStretch);
            const V yielded = hn::Sub(set, newSet);
            plasticWork =
                addWhere(yields, plasticWork,
                         hn::Mul(hn::Add(energy, energy), hn::Mul(yieldStretch, yielded)));
            hn::BlendedStore(newSet, yields, d, setLanes);
            s = hn::IfThenElse(yields, minusYield, s);
            yieldList[yieldCount++] = {word,
                                       static_cast<std::uint32_t>(bitsFromMask(d, yields) << c)};
          }
          if (softens) {
            // The generic pass's softening tail (bond_tail.hpp); a lane that yielded in
            // compression is far from its cap.
            V tailSet = set, stepWork = zero;
            auto softened = hn::FirstN(d, 0);
            if (tensionTailLanes(d, hn::AndNot(yields, intact), hn::Min(s0i, s0j), tailRatio,
                                 tailInverse, tailSlope, s, tailSet, stepWork, softened,
                                 tailEnds)) {
              tailWork = hn::MulAdd(hn::Add(energy, energy), stepWork, tailWork);
              hn::BlendedStore(tailSet, softened, d, setLanes);
              yieldList[yieldCount++] = {
                  word, static_cast<std::uint32_t>(bitsFromMask(d, softened) << c)};
            }
          }
        }
        V scale = hn::IfThenElseZero(intact, hn::Mul(hn::Set(d, bondClass.cbv2), s));
        elastic = addWhere(intact, elastic, hn::Mul(energy, hn::Mul(s, s)));
        const V sBond = hn::IfThenElse(intact, s, infinity);
        sMin = hn::Min(sMin, sBond);
        // LAMMPS: the bond breaks after this step's force, against the smaller of the two
        // ends' s0 of the last step.
        const auto breaks =
            softens ? tailEnds : hn::And(intact, hn::Or(hn::Lt(s0i, s), hn::Lt(s0j, s)));
        if (shortRange) {
          // Bonded pairs closer than the contact distance (0.9 |xi| at most) are rare: a
          // branch skips the repulsion's arithmetic for the groups that have none.
          const V gap = hn::Sub(hn::Set(d, bondClass.contact), r);
          const auto touching = hn::And(m, hn::Lt(zero, gap));
          if (!hn::AllFalse(d, touching)) {
            scale = hn::IfThenElse(touching, hn::NegMulAdd(srStiffness, gap, scale), scale);
            repulsion = addWhere(touching, repulsion, hn::Mul(halfSrStiffness, hn::Mul(gap, gap)));
          }
        }
        const V q = hn::IfThenElseZero(apart, hn::Mul(scale, rInverse));
        const V gx = hn::Mul(q, dx), gy = hn::Mul(q, dy), gz = hn::Mul(q, dz);
        fx = hn::Add(fx, gx);
        fy = hn::Add(fy, gy);
        fz = hn::Add(fz, gz);
        const std::uint32_t jj = j0 - base;
        storeLanes(whole, hn::Sub(loadLanes(whole, m, d, fxOut + jj), gx), m, d, fxOut + jj);
        storeLanes(whole, hn::Sub(loadLanes(whole, m, d, fyOut + jj), gy), m, d, fyOut + jj);
        storeLanes(whole, hn::Sub(loadLanes(whole, m, d, fzOut + jj), gz), m, d, fzOut + jj);
        storeLanes(whole, hn::Min(loadLanes(whole, m, d, sMinOut + jj), sBond), m, d, sMinOut + jj);
        if (!hn::AllFalse(d, breaks)) {
          const auto lanes = static_cast<Word>(bitsFromMask(d, breaks) << c);
          groupFlags[t] = static_cast<Word>(groupFlags[t] | lanes);
          breakList[breakCount++] = {static_cast<std::uint32_t>(&groupFlags[t] - brokenFlags),
                                     lanes};
        }
      }
      const std::uint32_t ii = i0 - base;
      storeLanes(allMine, hn::Add(loadLanes(allMine, mine, d, fxOut + ii), fx), mine, d,
                 fxOut + ii);
      storeLanes(allMine, hn::Add(loadLanes(allMine, mine, d, fyOut + ii), fy), mine, d,
                 fyOut + ii);
      storeLanes(allMine, hn::Add(loadLanes(allMine, mine, d, fzOut + ii), fz), mine, d,
                 fzOut + ii);
      storeLanes(allMine, hn::Min(loadLanes(allMine, mine, d, sMinOut + ii), sMin), mine, d,
                 sMinOut + ii);
    }
  }
  out.elastic += sumOfLanes(d, elastic);
  out.repulsion += sumOfLanes(d, repulsion);
  out.plasticWork += sumOfLanes(d, plasticWork);
  out.tailWork += sumOfLanes(d, tailWork);
  out.breakCount = breakCount;
  out.yieldCount = yieldCount;
}

void stencilPassOnDoubles(const StencilInput<double>& in, const StencilRun& run,
                          StencilOutput<double>& out) {
  stencilPassLanes(in, run, out);
}
void stencilPassOnFloats(const StencilInput<float>& in, const StencilRun& run,
                         StencilOutput<float>& out) {
  stencilPassLanes(in, run, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace propice
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace propice {

StencilPassDouble vectorStencilPassDouble(SimdTarget target) {
  return passOfTarget<StencilPassDouble>(target, PROPICE_EACH_TARGET(stencilPassOnDoubles));
}

StencilPassFloat vectorStencilPassFloat(SimdTarget target) {
  return passOfTarget<StencilPassFloat>(target, PROPICE_EACH_TARGET(stencilPassOnFloats));
}

}  // namespace propice
#endif
