// The fast kernel's bond loop on a lattice: the stencil (core/ice/lattice_stencil.hpp) walked by
// the stencil pass (core/physics/pmb_stencil_pass.hpp), in the kernel's own particle order and
// structure-of-arrays buffers. The fast kernel (pmb_forces_fast.cpp) uses it whenever the
// model's bonds are a lattice stencil and falls back to its partner-list rows otherwise; the
// physics and the thread design (runs split by bond count, reactions past a thread's block
// in its halo, halos merged in thread order) are the same.
//
// The stencil keeps its own per-bond broken flags, in stencil bond order. State::broken
// stays the record: bonds that break are written back to it, and the flags are rebuilt from
// it whenever State::brokenBonds shows that something else changed it. For an ice that
// crushes it keeps the bonds' plastic sets the same way: State::plasticSet is the record, read
// once when the loop is made and written back for every bond that yields.
#pragma once
#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "core/ice/lattice_stencil.hpp"
#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/physics/pmb_stencil_pass.hpp"

namespace propice {

template <class T>
class StencilBondLoop {
 public:
  // nullptr when the model's bonds are not a lattice stencil. `origin` is subtracted from
  // positions (float keeps its digits near the block); `classes` as the row pass's.
  static std::unique_ptr<StencilBondLoop> create(const Model& model, int threads, Vec3 origin,
                                                 std::vector<ClassConstants<T>> classes);

  // Serial, before the force region: rebuilds the flags if State::broken changed elsewhere,
  // and sizes the kernel-order active mask when the active region is on.
  void beforeEvaluation(const Model& model, const State& state, bool activeRegion);

  // Called by every thread of the force region (it holds barriers): packs this thread's
  // particles, runs its runs, merges the halos and writes State::force and s0. Bonds that
  // break are appended to `broken` as model particle pairs.
  void runThread(int thread, const Model& model, State& state, const std::uint8_t* rowActive,
                 SimdTarget simd, std::vector<std::pair<std::uint32_t, std::uint32_t>>& broken,
                 double& elastic, double& repulsion, double& plasticWork);

  // Serial, after the bookkeeping of State::brokenCount and brokenBonds: marks this step's
  // broken bonds in State::broken.
  void commitBroken(const Model& model, State& state,
                    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& broken);

  const LatticeStencil& stencil() const { return stencil_; }

 private:
  // A buffer with kStencilGuard spare elements before and after its range, which the vector
  // passes may address with masked-off lanes (pmb_stencil_pass.hpp).
  struct Guarded {
    std::vector<T> storage;
    void assign(std::size_t n, T value) { storage.assign(n + 2 * kStencilGuard, value); }
    void fill(T value) { std::fill(storage.begin(), storage.end(), value); }
    std::size_t size() const { return storage.size() - 2 * kStencilGuard; }
    T* data() { return storage.data() + kStencilGuard; }
    const T* data() const { return storage.data() + kStencilGuard; }
    T& operator[](std::size_t i) { return storage[i + kStencilGuard]; }
    const T& operator[](std::size_t i) const { return storage[i + kStencilGuard]; }
  };
  struct Accumulators {  // one thread's: kernel indices [base, end)
    std::uint32_t base = 0;
    Guarded fx, fy, fz, sMin;
  };
  LatticeStencil stencil_;
  Vec3 origin_ = Vec3::Zero();
  std::vector<ClassConstants<T>> classes_;
  std::vector<std::uint32_t> runBegin_;    // threads + 1 run boundaries, balanced by bonds
  std::vector<std::uint32_t> indexBegin_;  // the same as kernel indices
  std::vector<Accumulators> accumulators_;
  Guarded x_, y_, z_, s0_;
  std::vector<std::uint8_t> rowActive_;  // kernel order, when the active region is on
  // Broken bits (pmb_stencil_pass.hpp's layout); run r's words start at flagBase_[r].
  std::vector<StencilMask<T>> flags_;
  std::vector<std::uint32_t> flagBase_;
  std::vector<std::vector<StencilBreak>> breaks_;  // per thread, room for its longest run
  std::size_t syncedBrokenBonds_ = 0;
  // An ice that crushes: the plastic sets, one per lane of each mask word (slot), and the
  // State::plasticSet index of each slot's bond (kNoBond for lanes without one).
  std::vector<T> sets_;
  std::vector<std::uint32_t> slotBond_;
  std::vector<std::vector<StencilBreak>> yields_;  // per thread, as breaks_
  bool setsRead_ = false;
  static constexpr std::uint32_t kNoBond = 0xffffffffu;

  // The model particles of bond (run r, mask word w, lane l).
  std::pair<std::uint32_t, std::uint32_t> particlesOf(std::uint32_t r, std::uint32_t word,
                                                      unsigned lane) const;
};

}  // namespace propice
