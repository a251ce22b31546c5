// The softening tail of bond_tail.hpp on lane groups, for the Highway bond passes
// (pmb_row_pass_vector.cpp, pmb_stencil_pass_vector.cpp): the same arithmetic, lane by lane.
// Highway's per-target include guard, as vector_lanes-inl.hpp.
#if defined(PROPICE_PHYSICS_BOND_TAIL_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef PROPICE_PHYSICS_BOND_TAIL_INL_HPP_
#undef PROPICE_PHYSICS_BOND_TAIL_INL_HPP_
#else
#define PROPICE_PHYSICS_BOND_TAIL_INL_HPP_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace propice {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// tailWork of bond_tail.hpp.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V tailWorkLanes(D d, V from, V to, V s0, V inverse) {
  const V zero = hn::Zero(d);
  const V flat = hn::Max(zero, hn::Sub(hn::Min(to, zero), from));
  const V lo = hn::Max(from, zero), hi = hn::Max(to, zero);
  const V mean =
      hn::NegMulAdd(hn::Mul(hn::Set(d, hn::TFromD<D>(0.5)), inverse), hn::Add(hi, lo), s0);
  return hn::MulAdd(s0, flat, hn::Mul(hn::Sub(hi, lo), mean));
}

// tensionTailStep of bond_tail.hpp for the lanes of `intact`; the other lanes come back as
// they went in. Returns whether any lane softened. Out: `softens` (the lanes whose set moved),
// `ends` (those whose force reached zero: they break), and in place `elastic` (the elastic
// stretch after the step), `set` (the set after it) and `work` (the tail's work added, in
// units of c beta V^2 |xi|). References, not a struct: SVE's vectors and masks are sizeless
// types, which cannot be members.
template <class D, class V = hn::Vec<D>, class M = hn::Mask<D>>
HWY_INLINE bool tensionTailLanes(D d, M intact, V s0, V ratio, V inverse, V slope, V& elastic,
                                 V& set, V& work, M& softens, M& ends) {
  const V zero = hn::Zero(d);
  const V cap = hn::NegMulAdd(hn::Max(set, zero), inverse, s0);
  softens = hn::And(intact, hn::Lt(cap, elastic));
  ends = hn::FirstN(d, 0);
  if (hn::AllFalse(d, softens)) return false;
  const V total = hn::Add(elastic, set);
  const V past = hn::Sub(total, s0);
  const V newSet = hn::IfThenElse(hn::Lt(past, zero), past, hn::Mul(past, slope));
  const V fullSet = hn::Mul(ratio, s0);
  ends = hn::And(softens, hn::Or(hn::Le(fullSet, newSet), hn::Le(cap, zero)));
  const V reached = hn::IfThenElse(ends, hn::Max(hn::Min(newSet, fullSet), set), newSet);
  work = hn::Add(work, hn::IfThenElseZero(softens, tailWorkLanes(d, set, reached, s0, inverse)));
  elastic =
      hn::IfThenElse(softens, hn::IfThenElseZero(hn::Not(ends), hn::Sub(total, newSet)), elastic);
  set = hn::IfThenElse(softens, hn::IfThenElse(ends, total, newSet), set);
  return true;
}

}  // namespace HWY_NAMESPACE
}  // namespace propice
HWY_AFTER_NAMESPACE();

#endif
