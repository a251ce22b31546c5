// The vector row and stencil passes of every instruction set this build has
// (pmb_row_pass_vector.cpp, pmb_stencil_pass_vector.cpp: one Highway source each), by target.
// nullptr for SimdTarget::Scalar and for targets the build does not have; whether the CPU runs
// a target is core/base/simd_target.hpp's to say, before one of these is called.
#pragma once
#include "core/base/simd_target.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/physics/pmb_stencil_pass.hpp"

namespace propice {

RowPassDouble vectorRowPassDouble(SimdTarget target);
RowPassFloat vectorRowPassFloat(SimdTarget target);
StencilPassDouble vectorStencilPassDouble(SimdTarget target);
StencilPassFloat vectorStencilPassFloat(SimdTarget target);
// The doubles one vector of `target` holds on this CPU (SVE: the CPU's vector length; the
// passes take at most 16 or a lane group of them), 0 where the build has no such target: so
// that the tests can say at which width a scalable target ran.
unsigned vectorDoubleLanes(SimdTarget target);

// For the Highway sources: the per-target function `f` of `target` (nullptr where the build
// has none), from the six pointers HWY_CHOOSE_* gives in PROPICE_EACH_TARGET's order.
template <class F>
F passOfTarget(SimdTarget target, F avx512, F avx2, F sse4, F neon, F sve, F sve2) {
  switch (target) {
    case SimdTarget::Avx512:
      return avx512;
    case SimdTarget::Avx2:
      return avx2;
    case SimdTarget::Sse4:
      return sse4;
    case SimdTarget::Neon:
      return neon;
    case SimdTarget::Sve:
      return sve;
    case SimdTarget::Sve2:
      return sve2;
    case SimdTarget::Scalar:
      break;
  }
  return nullptr;
}
#define PROPICE_EACH_TARGET(f)                                                    \
  HWY_CHOOSE_AVX3(f), HWY_CHOOSE_AVX2(f), HWY_CHOOSE_SSE4(f), HWY_CHOOSE_NEON(f), \
      HWY_CHOOSE_SVE(f), HWY_CHOOSE_SVE2(f)

}  // namespace propice
