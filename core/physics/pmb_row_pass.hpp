// One row of the fast kernel's bond loop: particle i and its partners j > i. Computes each
// bond's force, stretch and break test, adds the force on i up and the reactions into the
// partners' accumulators, and flags the bonds that break (the caller books them). The vector
// version (pmb_row_pass_vector.cpp, one Highway source compiled for every instruction set of
// the architecture) takes a vector's width of bonds at a time; the generic version
// (pmb_row_pass.cpp) is the same arithmetic one bond at a time, and the reference. The target
// is picked at run time (core/base/simd_target.hpp), so the binary stays portable. Each
// partner's accumulator receives its bonds in row order in both (the same sums); the row's
// own force is summed in lane groups in the vector version, which with FMA contraction makes
// the two differ by round-off, bounded by the fast = reference tests.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/base/simd_target.hpp"

namespace propice {

template <class T>
struct alignas(4 * sizeof(T)) Packed4 {
  T v[4];
};

// Per bond-length class constants, in the kernel's precision (8 values: one cache line in
// double, so a class is one gather index).
template <class T>
struct ClassConstants {
  T r0;       // |xi| [m]
  T inverse;  // 1 / |xi|
  T cbv2;     // c beta V^2 [N/m]
  T energy;   // 0.5 c |xi| beta V^2 [J] (times s^2)
  T contact;  // short-range distance min(0.9 |xi|, 1.35 dx) [m]
  T padding[3];
};

// The softening tail of the bond law in tension (core/physics/bond_tail.hpp), in the kernel's
// precision.
template <class T>
struct TensionTail {
  T ratio;    // k = s_f / s0 > 1
  T inverse;  // 1 / k
  T slope;    // k / (k - 1): the set per unit of total stretch past s0
};

// What one row pass reads. Only raw pointers and scalars: the per-ISA file must not
// instantiate any inline library template, which the linker could then hand to other files.
// The class constants again, one array of kClassTableSize per field (r0, 1/r0, c beta V^2,
// energy factor, contact distance; unused entries 0), for vector table look-ups.
constexpr int kClassFields = 5;
constexpr int kClassTableSize = 32;

template <class T>
struct RowInput {
  const Packed4<T>* position;  // x, y, z, s0 per particle
  const ClassConstants<T>* classes;
  const T* classTable;  // [kClassFields][kClassTableSize]
  std::uint32_t classCount;
  const std::uint32_t* partner;     // the row's partners
  const std::uint8_t* lengthClass;  // the row's bonds' classes
  const std::uint8_t* broken;       // the row's bonds' broken flags
  std::uint32_t i;                  // the row's particle
  std::uint32_t count;              // its bonds
  T srStiffness;                    // 15 c V^2 / delta [N/m^2]
  T nearZero;                       // |r - r0| below this counts as 0 (LAMMPS NEAR_ZERO)
  // An ice that crushes or softens: the row's bonds' plastic sets (in double in both
  // precisions), updated in place, the yield stretch s_y (inf: no crushing) and whether the
  // bonds soften along `tail`. nullptr: elastic-brittle bonds.
  double* plasticSet;
  T yieldStretch;
  bool softens;
  TensionTail<T> tail;
  bool shortRange;
};

// What one row pass writes. Partners j < ownedEnd go to accumulator[j], the others to
// halo[j - ownedEnd] (fx, fy, fz, and the minimum stretch of intact bonds in the 4th value).
template <class T>
struct RowOutput {
  Packed4<T>* accumulator;
  Packed4<T>* halo;
  std::uint32_t ownedEnd;
  std::uint8_t* breaking;  // per bond of the row (count rounded up to 16): 1 if it breaks
  T force[3];              // on i, summed over the row
  T minStretch;            // over the row's intact bonds (+inf if none)
  T elastic;               // sum of 0.5 c |xi| beta V^2 s^2 [J]
  T repulsion;             // bonded short-range energy [J]
  T plasticWork;           // of the bonds that yielded in compression [J]
  T tailWork;              // of the bonds that softened past their peak stretch [J]
  bool anyBreaking;        // some breaking[k] is 1
};

using RowPassDouble = void (*)(const RowInput<double>&, RowOutput<double>&);
using RowPassFloat = void (*)(const RowInput<float>&, RowOutput<float>&);

// The row pass of `target` (a target this CPU runs: core/base/simd_target.hpp), the generic
// one for SimdTarget::Scalar. The vector passes need classCount <= kClassTableSize and fewer
// than kRowPassVectorParticles particles (their gathers' 32-bit element offsets in float).
RowPassDouble rowPassDouble(SimdTarget target);
RowPassFloat rowPassFloat(SimdTarget target);
constexpr std::size_t kRowPassVectorParticles = std::size_t{1} << 29;

void rowPassGeneric(const RowInput<double>& in, RowOutput<double>& out);
void rowPassGeneric(const RowInput<float>& in, RowOutput<float>& out);

}  // namespace propice
