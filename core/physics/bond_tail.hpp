// The softening tail of the bond law in tension (PmbMaterial::softeningRatio), one bond in the
// kernel's precision; the vector passes do the same on lane groups (bond_tail-inl.hpp). The
// bond's force rises with its elastic stretch s - s_p up to c s0 and then falls linearly to
// zero at the total stretch s_f = k s0, unloading elastically from wherever it has got to:
// plasticity with a negative hardening modulus, the set s_p the plastic part. The elastic
// stretch is capped at s0 - max(s_p, 0) / k; at the cap the set follows the stretch,
// s_p = (s - s0) k / (k - 1), and the bond breaks when the cap reaches zero (s_p = k s0). A set
// below zero is a crushed bond (pmb_bond_scalar.hpp): pulled, it flows at c s0 until its set is
// back at zero, and then softens. The work of the tail, the force integrated over the set's
// travel, is what the bond dissipates past its peak: the area c |xi| s0 s_f / 2 of the
// triangle in all, so that G0 = 9 kappa delta s0 s_f / 5 is held at any horizon.
#pragma once
#include <algorithm>

#include "core/physics/pmb_row_pass.hpp"

namespace propice {

template <class T>
TensionTail<T> tensionTail(double ratio) {
  return {static_cast<T>(ratio), static_cast<T>(1 / ratio), static_cast<T>(ratio / (ratio - 1))};
}

template <class T>
struct TailStep {
  bool softens;  // the elastic stretch was at the cap: the set moved
  bool ends;     // the force reached zero: the bond breaks
  T stretch;     // the elastic stretch after the step
  T set;         // the set after it (a bond that breaks keeps its total stretch: no energy)
  T work;        // the force integrated over the set's travel, in units of c beta V^2 |xi|
};

// The work of the cap from set `from` to `to` (to >= from): c s0 below zero, the linear tail
// s0 - x / k above, in units of c beta V^2 |xi|.
template <class T>
inline T tailWork(T from, T to, T s0, T inverse) {
  const T flat = std::max(T(0), std::min(to, T(0)) - from);
  const T lo = std::max(from, T(0)), hi = std::max(to, T(0));
  return s0 * flat + (hi - lo) * (s0 - T(0.5) * inverse * (hi + lo));
}

// One evaluation of an intact bond of elastic stretch `elastic` and set `set`, whose ends' s0
// is `s0` (the smaller of the two).
template <class T>
inline TailStep<T> tensionTailStep(T elastic, T set, T s0, const TensionTail<T>& tail) {
  const T cap = s0 - std::max(set, T(0)) * tail.inverse;
  TailStep<T> r{false, false, elastic, set, 0};
  if (!(elastic > cap)) return r;
  const T total = elastic + set;
  const T past = total - s0;
  const T newSet = past < 0 ? past : past * tail.slope;
  const T fullSet = tail.ratio * s0;
  r.softens = true;
  if (newSet >= fullSet || cap <= 0) {
    r.ends = true;
    r.stretch = 0;
    r.work = tailWork(set, std::max(std::min(newSet, fullSet), set), s0, tail.inverse);
    r.set = total;
  } else {
    r.stretch = total - newSet;
    r.work = tailWork(set, newSet, s0, tail.inverse);
    r.set = newSet;
  }
  return r;
}

}  // namespace propice
