// The instruction sets the vector bond passes are compiled for, and which of them this CPU
// runs. The passes (core/physics/pmb_vector_passes.hpp) are one Highway source compiled once
// per target of the architecture (x86-64: SSE4, AVX2, AVX-512; Arm: NEON, SVE, SVE2); the
// generic one-bond-at-a-time passes are the scalar reference every target is tested against.
// A run takes the best target the CPU has unless the command line (`--simd avx2`), the
// environment (PROPICE_SIMD=avx2) or the scene (`simd = "avx2"`) asks for another, in that
// order, so that a narrower target can be tested and benchmarked on a machine that has a
// wider one.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace propice {

enum class SimdTarget { Scalar, Sse4, Avx2, Avx512, Neon, Sve, Sve2 };

// "scalar", "sse4", "avx2", "avx512", "neon", "sve", "sve2".
const char* simdTargetName(SimdTarget target);
// The lanes of one vector of doubles on the target (scalar: 1; SVE: this CPU's width).
unsigned simdTargetDoubleLanes(SimdTarget target);
// Every name the scene key accepts: "best" and the targets' names.
const std::vector<std::string>& simdTargetNames();
// The targets this build has vector passes for and this CPU runs, best first; the scalar
// reference last, always.
std::vector<SimdTarget> runnableSimdTargets();
// "avx512, avx2, sse4, scalar": for messages and `propice inspect`.
std::string runnableSimdTargetList();

// The environment variable that picks the target, over the scene's key (`--simd` sets it).
inline constexpr const char* kSimdEnvironmentVariable = "PROPICE_SIMD";

// The target a run uses for the scene's `requested` (a name from simdTargetNames()), or for
// PROPICE_SIMD if that is set; "best" is the first of runnableSimdTargets(). Throws InputError
// at `where` (e.g. "scene.toml: simd") for a name that is not a target or a target this
// build or CPU does not run, listing the ones it does.
SimdTarget resolveSimdTarget(std::string_view requested, const std::string& where);

}  // namespace propice
