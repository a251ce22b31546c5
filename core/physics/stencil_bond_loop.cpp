#include "core/physics/stencil_bond_loop.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <type_traits>

#include "core/physics/bond_tail.hpp"
#include "core/physics/pmb_stencil_pass.hpp"

namespace propice {

namespace {

// CSR index of bond (a, b), a < b, or bonds.size() when there is none.
std::size_t bondIndex(const BondList& bonds, std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  const auto first = bonds.partner.begin() + bonds.offset[a];
  const auto last = bonds.partner.begin() + bonds.offset[a + 1];
  const auto it = std::lower_bound(first, last, b);
  return it != last && *it == b ? static_cast<std::size_t>(it - bonds.partner.begin())
                                : bonds.size();
}

template <class T>
auto passOf(SimdTarget simd) {
  if constexpr (std::is_same_v<T, float>) {
    return stencilPassFloat(simd);
  } else {
    return stencilPassDouble(simd);
  }
}

}  // namespace

template <class T>
std::unique_ptr<StencilBondLoop<T>> StencilBondLoop<T>::create(
    const Model& model, int threads, Vec3 origin, std::vector<ClassConstants<T>> classes) {
  auto stencil = buildLatticeStencil(model.reference, model.bonds, model.material.dx,
                                     model.material.horizon, nullptr);
  if (!stencil) return nullptr;
  auto loop = std::unique_ptr<StencilBondLoop>(new StencilBondLoop());
  StencilBondLoop& s = *loop;
  s.stencil_ = std::move(*stencil);
  s.origin_ = origin;
  s.classes_ = std::move(classes);
  const std::vector<StencilRun>& runs = s.stencil_.runs;
  const std::vector<StencilTask>& tasks = s.stencil_.tasks;
  const std::size_t n = model.particleCount();
  // Runs split into chunks of about the same number of bonds, a few per thread: the threads
  // take chunks as they come free, so a core that runs slower (a shared host's, a small core of
  // a hybrid CPU) takes fewer. Each chunk sums into its own accumulators, merged in chunk order,
  // so the forces do not depend on which thread ran which chunk.
  const auto bondsBefore = [&](std::size_t r) -> std::size_t {
    return r < runs.size() ? tasks[runs[r].firstTask].firstBond : s.stencil_.bonds;
  };
  // A chunk's halo is as long as the farthest partner offset: chunks much shorter than that
  // cost more in zeroing and merging halos than they even out.
  std::size_t reach = 1;
  for (const StencilTask& task : tasks) {
    reach = std::max(reach, static_cast<std::size_t>(task.delta));
  }
  const std::size_t chunks =
      threads <= 1
          ? 1
          : std::clamp<std::size_t>(n / (kChunkHalos * reach), static_cast<std::size_t>(threads),
                                    static_cast<std::size_t>(threads) * kChunksPerThread);
  s.chunks_.resize(chunks);
  std::vector<std::uint32_t> runBegin(chunks + 1, 0);
  runBegin.back() = static_cast<std::uint32_t>(runs.size());
  for (std::size_t c = 1; c < chunks; ++c) {
    const double target = static_cast<double>(s.stencil_.bonds) * static_cast<double>(c) /
                          static_cast<double>(chunks);
    std::size_t r = runBegin[c - 1];
    while (r < runs.size() &&
           (runs[r].taskCount == 0 || static_cast<double>(bondsBefore(r)) < target)) {
      ++r;
    }
    runBegin[c] = static_cast<std::uint32_t>(r);
  }
  const auto indexOf = [&](std::uint32_t r) {
    return r < runs.size() ? runs[r].start : static_cast<std::uint32_t>(n);
  };
  for (std::size_t c = 0; c < chunks; ++c) {
    Chunk& chunk = s.chunks_[c];
    chunk.runBegin = runBegin[c];
    chunk.runEnd = runBegin[c + 1];
    chunk.indexEnd = indexOf(chunk.runEnd);
    std::uint32_t end = chunk.indexEnd;
    for (std::uint32_t r = chunk.runBegin; r < chunk.runEnd; ++r) {
      for (std::uint32_t k = runs[r].firstTask; k < runs[r].firstTask + runs[r].taskCount; ++k) {
        const StencilTask& task = tasks[k];
        end = std::max(end, runs[r].start + task.end + static_cast<std::uint32_t>(task.delta));
      }
    }
    Accumulators& acc = chunk.acc;
    acc.base = indexOf(chunk.runBegin);
    const std::size_t size = end - acc.base;
    acc.fx.assign(size, 0);
    acc.fy.assign(size, 0);
    acc.fz.assign(size, 0);
    acc.sMin.assign(size, 0);
  }
  // Threads pack and merge the particles of consecutive chunks, a fixed share each.
  s.chunkBegin_.resize(static_cast<std::size_t>(threads) + 1);
  for (std::size_t t = 0; t <= static_cast<std::size_t>(threads); ++t) {
    s.chunkBegin_[t] = static_cast<std::uint32_t>(t * chunks / static_cast<std::size_t>(threads));
  }
  s.x_.assign(n, 0);
  s.y_.assign(n, 0);
  s.z_.assign(n, 0);
  s.s0_.assign(n, 0);
  constexpr unsigned W = kStencilLanes<T>;
  s.flagBase_.resize(runs.size() + 1, 0);
  std::size_t words = 0, longest = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    s.flagBase_[r] = static_cast<std::uint32_t>(words);
    const std::size_t runWords = (runs[r].length + W - 1) / W * runs[r].taskCount;
    words += runWords;
    longest = std::max(longest, runWords * W);
  }
  s.flagBase_.back() = static_cast<std::uint32_t>(words);
  s.flags_.assign(words, 0);
  s.breaks_.assign(static_cast<std::size_t>(threads), std::vector<StencilBreak>(longest));
  if (model.material.hasPlasticSets()) {
    s.sets_.assign(words * W, T(0));
    s.slotBond_.assign(words * W, kNoBond);
    for (std::uint32_t r = 0; r < runs.size(); ++r) {
      for (std::uint32_t t = 0; t < runs[r].taskCount; ++t) {
        const StencilTask& task = tasks[runs[r].firstTask + t];
        for (std::uint32_t k = task.begin; k < task.end; ++k) {
          const std::uint32_t word = (k / W) * runs[r].taskCount + t;
          const auto [a, b] = s.particlesOf(r, word, k % W);
          const std::size_t bond = bondIndex(model.bonds, a, b);
          if (bond < model.bonds.size()) {
            s.slotBond_[(s.flagBase_[r] + word) * W + k % W] = static_cast<std::uint32_t>(bond);
          }
        }
      }
    }
    s.yields_.assign(static_cast<std::size_t>(threads), std::vector<StencilBreak>(longest));
  }
  return loop;
}

template <class T>
void StencilBondLoop<T>::beforeEvaluation(const Model& model, const State& state,
                                          bool activeRegion) {
  nextChunk_.store(0, std::memory_order_relaxed);
  if (activeRegion && rowActive_.size() != x_.size()) rowActive_.assign(x_.size(), 0);
  if (!sets_.empty() && !setsRead_) {
    for (std::size_t slot = 0; slot < sets_.size(); ++slot) {
      const std::uint32_t bond = slotBond_[slot];
      sets_[slot] = bond == kNoBond ? T(0) : static_cast<T>(state.plasticSet[bond]);
    }
    setsRead_ = true;
  }
  if (state.brokenBonds == syncedBrokenBonds_) return;
  constexpr unsigned W = kStencilLanes<T>;
  std::fill(flags_.begin(), flags_.end(), StencilMask<T>(0));
  for (std::uint32_t r = 0; r < stencil_.runs.size(); ++r) {
    const StencilRun& run = stencil_.runs[r];
    for (std::uint32_t t = 0; t < run.taskCount; ++t) {
      const StencilTask& task = stencil_.tasks[run.firstTask + t];
      for (std::uint32_t k = task.begin; k < task.end; ++k) {
        const std::uint32_t word = (k / W) * run.taskCount + t;
        const auto [a, b] = particlesOf(r, word, k % W);
        const std::size_t bond = bondIndex(model.bonds, a, b);
        if (bond < state.broken.size() && state.broken[bond]) {
          StencilMask<T>& flags = flags_[flagBase_[r] + word];
          flags = static_cast<StencilMask<T>>(flags | (1u << (k % W)));
        }
      }
    }
  }
  syncedBrokenBonds_ = state.brokenBonds;
}

template <class T>
std::pair<std::uint32_t, std::uint32_t> StencilBondLoop<T>::particlesOf(std::uint32_t r,
                                                                        std::uint32_t word,
                                                                        unsigned lane) const {
  const StencilRun& run = stencil_.runs[r];
  const StencilTask& task = stencil_.tasks[run.firstTask + word % run.taskCount];
  const std::uint32_t p = run.start + (word / run.taskCount) * kStencilLanes<T> + lane;
  return {stencil_.order[p], stencil_.order[p + static_cast<std::uint32_t>(task.delta)]};
}

template <class T>
std::uint32_t StencilBondLoop<T>::indexBeginOf(std::size_t chunk) const {
  return chunk < chunks_.size() ? chunks_[chunk].acc.base : static_cast<std::uint32_t>(x_.size());
}

template <class T>
void StencilBondLoop<T>::runThread(int thread, const Model& model, State& state,
                                   const std::uint8_t* rowActive, SimdTarget simd,
                                   std::vector<std::pair<std::uint32_t, std::uint32_t>>& broken,
                                   double& elastic, double& repulsion, double& plasticWork,
                                   double& tailWork) {
  const auto t = static_cast<std::size_t>(thread);
  const std::uint32_t* order = stencil_.order.data();
  const std::uint32_t firstChunk = chunkBegin_[t], lastChunk = chunkBegin_[t + 1];
  const std::uint32_t begin = indexBeginOf(firstChunk), end = indexBeginOf(lastChunk);
  const T infinity = std::numeric_limits<T>::infinity();
  for (std::uint32_t p = begin; p < end; ++p) {
    const std::uint32_t i = order[p];
    const Vec3 q = state.position[i] - origin_;
    x_[p] = static_cast<T>(q.x());
    y_[p] = static_cast<T>(q.y());
    z_[p] = static_cast<T>(q.z());
    s0_[p] = static_cast<T>(state.stretchLimit[i]);
    if (rowActive) rowActive_[p] = rowActive[i];
  }
#pragma omp barrier
  const PmbMaterial& mat = model.material;
  StencilInput<T> in{};
  in.x = x_.data();
  in.y = y_.data();
  in.z = z_.data();
  in.s0 = s0_.data();
  in.rowActive = rowActive ? rowActive_.data() : nullptr;
  in.tasks = stencil_.tasks.data();
  in.classes = classes_.data();
  in.srStiffness = static_cast<T>(pmbShortRangeStiffness(mat));
  in.nearZero = static_cast<T>(2.2204e-16);  // LAMMPS NEAR_ZERO
  in.shortRange = model.scene.ice.shortRange;
  in.yieldStretch = static_cast<T>(mat.yieldStretch);
  in.softens = mat.softens();
  if (in.softens) in.tail = tensionTail<T>(mat.softeningRatio);
  const bool plastic = !sets_.empty();
  constexpr unsigned W = kStencilLanes<T>;
  const auto pass = passOf<T>(simd);
  for (std::size_t c = nextChunk_.fetch_add(1, std::memory_order_relaxed); c < chunks_.size();
       c = nextChunk_.fetch_add(1, std::memory_order_relaxed)) {
    Chunk& chunk = chunks_[c];
    Accumulators& acc = chunk.acc;
    acc.fx.fill(T(0));
    acc.fy.fill(T(0));
    acc.fz.fill(T(0));
    acc.sMin.fill(infinity);
    chunk.broken.clear();
    StencilOutput<T> out{};
    out.fx = acc.fx.data();
    out.fy = acc.fy.data();
    out.fz = acc.fz.data();
    out.sMin = acc.sMin.data();
    out.base = acc.base;
    out.breaks = breaks_[t].data();
    out.yields = plastic ? yields_[t].data() : nullptr;
    for (std::uint32_t r = chunk.runBegin; r < chunk.runEnd; ++r) {
      out.broken = flags_.data() + flagBase_[r];
      out.breakCount = 0;
      out.yieldCount = 0;
      in.plasticSet = plastic ? sets_.data() + std::size_t{flagBase_[r]} * W : nullptr;
      pass(in, stencil_.runs[r], out);
      // Distinct bonds in every chunk: the record is written without a lock.
      for (std::uint32_t e = 0; e < out.yieldCount; ++e) {
        const StencilBreak& y = out.yields[e];
        for (unsigned lane = 0; lane < W; ++lane) {
          if (!(y.lanes >> lane & 1u)) continue;
          const std::size_t slot = (std::size_t{flagBase_[r]} + y.word) * W + lane;
          state.plasticSet[slotBond_[slot]] = static_cast<double>(sets_[slot]);
        }
      }
      for (std::uint32_t e = 0; e < out.breakCount; ++e) {
        const StencilBreak& b = out.breaks[e];
        for (unsigned lane = 0; lane < kStencilLanes<T>; ++lane) {
          if (b.lanes >> lane & 1u) chunk.broken.push_back(particlesOf(r, b.word, lane));
        }
      }
    }
    chunk.elastic = static_cast<double>(out.elastic);
    chunk.repulsion = static_cast<double>(out.repulsion);
    chunk.plasticWork = static_cast<double>(out.plasticWork);
    chunk.tailWork = static_cast<double>(out.tailWork);
  }
#pragma omp barrier
  // The sums and the broken bonds in chunk order, on one thread.
  if (t == 0) {
    for (const Chunk& chunk : chunks_) {
      elastic += chunk.elastic;
      repulsion += chunk.repulsion;
      plasticWork += chunk.plasticWork;
      tailWork += chunk.tailWork;
      broken.insert(broken.end(), chunk.broken.begin(), chunk.broken.end());
    }
  }
  // This thread's particles: their own chunk's sums, then the lower chunks' halos in order.
  const bool trackFloor = mat.alpha > 0;
  for (std::uint32_t c = firstChunk; c < lastChunk; ++c) {
    const Accumulators& own = chunks_[c].acc;
    for (std::uint32_t p = own.base; p < chunks_[c].indexEnd; ++p) {
      const std::uint32_t k = p - own.base;
      T fx = own.fx[k], fy = own.fy[k], fz = own.fz[k], sMin = own.sMin[k];
      for (std::uint32_t u = 0; u < c; ++u) {
        const Accumulators& h = chunks_[u].acc;
        const std::size_t hk = p - h.base;
        if (hk >= h.fx.size()) continue;
        fx += h.fx[hk];
        fy += h.fy[hk];
        fz += h.fz[hk];
        sMin = std::min(sMin, h.sMin[hk]);
      }
      const std::uint32_t i = order[p];
      state.force[i] = Vec3(fx, fy, fz);
      // Particles with no intact bond keep their last limit.
      if (trackFloor && sMin < infinity) {
        state.stretchLimit[i] = mat.criticalStretch - mat.alpha * static_cast<double>(sMin);
      }
    }
  }
}

template <class T>
void StencilBondLoop<T>::commitBroken(
    const Model& model, State& state,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& broken) {
  for (const auto& [a, b] : broken) {
    const std::size_t k = bondIndex(model.bonds, a, b);
    if (k < state.broken.size()) state.broken[k] = 1;
  }
  syncedBrokenBonds_ = state.brokenBonds;
}

template class StencilBondLoop<double>;
template class StencilBondLoop<float>;

}  // namespace propice
