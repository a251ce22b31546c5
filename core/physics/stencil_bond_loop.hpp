// The fast kernel's bond loop on a lattice: the stencil (core/ice/lattice_stencil.hpp) walked by
// the stencil pass (core/physics/pmb_stencil_pass.hpp), in the kernel's own particle order and
// structure-of-arrays buffers. The fast kernel (pmb_forces_fast.cpp) uses it whenever the
// model's bonds are a lattice stencil and falls back to its partner-list rows otherwise; the
// physics are the same. The runs are split into chunks by bond count; threads take chunks as
// they come free, each chunk sums the reactions past its block into its halo, and the halos
// are merged in chunk order, so the result does not depend on which thread ran a chunk.
//
// The stencil keeps its own per-bond broken flags, in stencil bond order. State::broken
// stays the record: bonds that break are written back to it, and the flags are rebuilt from
// it whenever State::brokenBonds shows that something else changed it. For an ice that
// crushes or softens it keeps the bonds' plastic sets the same way: State::plasticSet is the
// record, read once when the loop is made and written back for every bond whose set moves.
#pragma once
#include <algorithm>
#include <atomic>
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

  // Called by every thread of the force region (it holds barriers): packs this thread's share
  // of the particles, takes chunks until none is left, merges the halos of its share and
  // writes State::force and s0. Thread 0 adds every chunk's sums, in chunk order, to the
  // energies and appends the bonds that broke to `broken` as model particle pairs.
  void runThread(int thread, const Model& model, State& state, const std::uint8_t* rowActive,
                 SimdTarget simd, std::vector<std::pair<std::uint32_t, std::uint32_t>>& broken,
                 double& elastic, double& repulsion, double& plasticWork, double& tailWork);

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
  struct Accumulators {  // one chunk's: kernel indices [base, end)
    std::uint32_t base = 0;
    Guarded fx, fy, fz, sMin;
  };
  // Runs [runBegin, runEnd), particles [acc.base, indexEnd) and their halo; what its runs
  // summed and broke in the last evaluation.
  struct Chunk {
    std::uint32_t runBegin = 0, runEnd = 0, indexEnd = 0;
    Accumulators acc;
    double elastic = 0, repulsion = 0, plasticWork = 0, tailWork = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> broken;
  };
  // A few chunks a thread let the threads even out their speeds, each at least this many
  // halos long (the default scene, 20 lattice planes with a halo of 3, keeps one chunk a
  // thread: there smaller chunks measured 7 % slower with the cores equally fast).
  static constexpr std::size_t kChunksPerThread = 4;
  static constexpr std::size_t kChunkHalos = 4;
  LatticeStencil stencil_;
  Vec3 origin_ = Vec3::Zero();
  std::vector<ClassConstants<T>> classes_;
  std::vector<Chunk> chunks_;
  std::vector<std::uint32_t> chunkBegin_;  // threads + 1: the chunks each thread packs and merges
  std::atomic<std::size_t> nextChunk_{0};  // the next chunk to take in this evaluation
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

  // The first kernel index of a chunk (the particle count past the last).
  std::uint32_t indexBeginOf(std::size_t chunk) const;
  // The model particles of bond (run r, mask word w, lane l).
  std::pair<std::uint32_t, std::uint32_t> particlesOf(std::uint32_t r, std::uint32_t word,
                                                      unsigned lane) const;
};

}  // namespace propice
