// One run of the stencil bond loop (core/ice/lattice_stencil.hpp): the bonds from a run of
// particles to its neighbour runs, with the physics of the row pass
// (core/physics/pmb_row_pass.hpp): force, stretch, the history-dependent break test against the two
// ends' s0, the bonded short-range force, for an ice that crushes the yield in compression, and
// for a bond law that softens its tail in tension.
// Everything is in kernel order and structure-of-arrays, so a lane group of the AVX-512 version (8
// doubles, 16 floats of consecutive particles in the run) reads its partners with one contiguous
// load per coordinate and adds the reactions with one contiguous store, where the row pass gathers
// and scatters. The vector version is one Highway source for every target
// (pmb_stencil_pass_vector.cpp); a target narrower than the layout's lane group takes the group in
// two or four vectors. The generic version is the same arithmetic one bond at a time. The run's own
// forces are summed over its tasks in registers and added once; reactions go straight to the
// partners' accumulators.
#pragma once
#include <cstdint>
#include <type_traits>

#include "core/ice/lattice_stencil.hpp"
#include "core/physics/pmb_row_pass.hpp"

namespace propice {

template <class T>
struct StencilInput {
  const T* x;  // kernel order, relative to the kernel's origin
  const T* y;
  const T* z;
  const T* s0;                    // per particle s0 (LAMMPS alpha rule) of the last step
  const std::uint8_t* rowActive;  // kernel order; nullptr: every particle's bonds evaluated
  const StencilTask* tasks;
  const ClassConstants<T>* classes;  // per bond-length class, as the row pass
  T srStiffness;                     // 15 c V^2 / delta [N/m^2]
  T nearZero;                        // |r - r0| below this counts as 0 (LAMMPS NEAR_ZERO)
  // An ice that crushes or softens: the plastic sets of the run's bonds, one a lane of each
  // mask word (word w's at w * kStencilLanes<T>), updated in place, the yield stretch s_y
  // (inf: no crushing) and whether the bonds soften along `tail` (bond_tail.hpp). nullptr:
  // elastic-brittle bonds.
  T* plasticSet;
  T yieldStretch;
  bool softens;
  TensionTail<T> tail;
  bool shortRange;
};

// A lane group: 64 bytes' worth of consecutive run positions (8 in double, 16 in float), in
// every pass whatever its vector width, so that the flags' layout does not depend on the CPU.
// Broken flags are bits, one mask word per (group, task) of a run, stored group-major: word g *
// taskCount + t holds bit l for run position g * W + l. So a group reads its flags for all tasks
// from one short contiguous stretch (a few hundred bytes), where one byte per bond in task order
// made each group touch one cache line per task.
template <class T>
constexpr unsigned kStencilLanes = 64 / sizeof(T);
template <class T>
using StencilMask = std::conditional_t<sizeof(T) == 8, std::uint8_t, std::uint16_t>;

// Bonds that broke (or yielded) in this evaluation: lanes of mask word `word` of the run.
struct StencilBreak {
  std::uint32_t word;
  std::uint32_t lanes;
};

// Accumulators are one thread's, covering kernel indices [base, base + size): fx, fy, fz and
// the minimum stretch of intact bonds. `broken` is the run's first mask word; the pass sets
// the bits of bonds that break and appends them to `breaks`, and the bonds whose plastic set
// moved to `yields` (each with room for one entry per bond of the run).
template <class T>
struct StencilOutput {
  T* fx;
  T* fy;
  T* fz;
  T* sMin;
  std::uint32_t base;
  StencilMask<T>* broken;
  StencilBreak* breaks;
  std::uint32_t breakCount;  // entries appended to `breaks`
  StencilBreak* yields;
  std::uint32_t yieldCount;  // entries appended to `yields`
  T elastic;                 // sum of 0.5 c |xi| beta V^2 s^2 [J], added to
  T repulsion;               // bonded short-range energy [J], added to
  T plasticWork;             // of the bonds that yielded in compression [J], added to
  T tailWork;                // of the bonds that softened past their peak stretch [J], added to
};

void stencilPassGeneric(const StencilInput<double>& in, const StencilRun& run,
                        StencilOutput<double>& out);
void stencilPassGeneric(const StencilInput<float>& in, const StencilRun& run,
                        StencilOutput<float>& out);
using StencilPassDouble = void (*)(const StencilInput<double>&, const StencilRun&,
                                   StencilOutput<double>&);
using StencilPassFloat = void (*)(const StencilInput<float>&, const StencilRun&,
                                  StencilOutput<float>&);
// The stencil pass of `target` (one this CPU runs), the generic one for SimdTarget::Scalar.
StencilPassDouble stencilPassDouble(SimdTarget target);
StencilPassFloat stencilPassFloat(SimdTarget target);

// Elements every buffer the vector passes read must have before and after the range they
// address: a masked-off lane may lie up to a lane group outside it, and targets without masked
// loads (SSE4, NEON) load it whole (pmb_stencil_pass_vector.cpp).
constexpr unsigned kStencilGuard = 16;

}  // namespace propice
