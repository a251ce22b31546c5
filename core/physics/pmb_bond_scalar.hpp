// One bond's arithmetic in the kernel's precision, shared by the generic row and stencil
// passes (the vector passes do the same on lane groups): stretch with LAMMPS's NEAR_ZERO
// rule, the PMB force, the break test against the smaller s0 of the two ends, and the
// bonded short-range force; for an ice that crushes, the yield in compression (the bond's
// elastic stretch is s - s_p, and s_p follows s once that reaches -s_y). With s_p = 0 and
// s_y = inf the arithmetic is the elastic-brittle one, bit for bit; with a softening tail
// (bond_tail.hpp) the bond breaks when the tail ends instead of past s0. Include only from
// generic (not -march) files.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/physics/bond_tail.hpp"
#include "core/physics/pmb_row_pass.hpp"

namespace propice {

template <class T>
struct ScalarBond {
  T gx, gy, gz;   // force on i [N]; the partner gets minus this
  T stretch;      // s if the bond is intact, else +inf (the s_min reductions skip it)
  T elastic;      // 0.5 c |xi| beta V^2 s^2 if intact [J]
  T repulsion;    // bonded short-range energy [J]
  T set;          // the plastic set after this evaluation
  T yielded;      // how far the set moved (>= 0): the plastic work is cbv2 s_y |xi| times this
  T tailWork;     // the softening tail's work, in units of cbv2 |xi| (TailStep::work)
  bool softened;  // the set moved along the softening tail
  bool breaks;    // intact and its elastic stretch above min(s0_i, s0_j) of the last step, or
                  // (softening tail) at the tail's end
};

template <class T>
inline ScalarBond<T> scalarBond(T dx, T dy, T dz, const ClassConstants<T>& c, bool intact,
                                T s0Smaller, bool shortRange, T srStiffness, T nearZero, T set = 0,
                                T yieldStretch = std::numeric_limits<T>::infinity(),
                                const TensionTail<T>* tail = nullptr) {
  const T r = std::sqrt(dx * dx + dy * dy + dz * dz);
  ScalarBond<T> b{0, 0, 0, std::numeric_limits<T>::infinity(), 0, 0, set, 0, 0, false, false};
  T scale = 0;  // force on i = scale * (x_j - x_i) / r
  if (intact) {
    T dr = r - c.r0;
    if (std::abs(dr) < nearZero) dr = 0;
    T s = dr * c.inverse - set;
    if (s < -yieldStretch) {  // yielding in compression: the set follows
      b.set = s + set + yieldStretch;
      b.yielded = set - b.set;
      s = -yieldStretch;
    } else if (tail) {
      const TailStep<T> step = tensionTailStep(s, set, s0Smaller, *tail);
      b.softened = step.softens;
      b.breaks = step.ends;
      b.set = step.set;
      b.tailWork = step.work;
      s = step.stretch;
    }
    scale = c.cbv2 * s;
    b.elastic = c.energy * s * s;
    b.stretch = s;
    // LAMMPS: the bond breaks after this step's force, against s0 of the last step.
    if (!tail) b.breaks = s > s0Smaller;
  }
  if (shortRange && r < c.contact) {
    const T gap = c.contact - r;
    scale -= srStiffness * gap;
    b.repulsion = T(0.5) * srStiffness * gap * gap;
  }
  const T q = r > 0 ? scale / r : T(0);
  b.gx = q * dx;
  b.gy = q * dy;
  b.gz = q * dz;
  return b;
}

}  // namespace propice
