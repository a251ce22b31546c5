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

}  // namespace propice
