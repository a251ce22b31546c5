// The stencil pass (core/physics/pmb_stencil_pass.hpp) written with xsimd 8.1 instead of
// Highway, for bench/simd_libraries/stencil_library_bench.cpp only: the same arithmetic as
// core/physics/pmb_stencil_pass_vector.cpp, so that the two libraries are compared on the
// same code. xsimd picks the instruction set at compile time, so stencil_pass_xsimd.cpp is
// compiled once per instruction set with that set's -m flags (bench/CMakeLists.txt), and each
// translation unit defines the functions of its set. Call one only on a CPU that has the set.
#pragma once
#include "core/physics/pmb_stencil_pass.hpp"

namespace propice::bench {

void xsimdStencilPassSse4(const StencilInput<double>& in, const StencilRun& run,
                          StencilOutput<double>& out);
void xsimdStencilPassSse4(const StencilInput<float>& in, const StencilRun& run,
                          StencilOutput<float>& out);
void xsimdStencilPassAvx2(const StencilInput<double>& in, const StencilRun& run,
                          StencilOutput<double>& out);
void xsimdStencilPassAvx2(const StencilInput<float>& in, const StencilRun& run,
                          StencilOutput<float>& out);
void xsimdStencilPassAvx512(const StencilInput<double>& in, const StencilRun& run,
                            StencilOutput<double>& out);
void xsimdStencilPassAvx512(const StencilInput<float>& in, const StencilRun& run,
                            StencilOutput<float>& out);

}  // namespace propice::bench
