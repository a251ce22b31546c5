// The fast PMB kernel: the reference kernel's physics (pmb_forces.cpp) with the memory
// traffic cut down. Two bond loops share the rest of the step: on a lattice whose bonds are
// every pair within the horizon, the stencil loop (stencil_bond_loop.hpp: contiguous
// partners, no gathers); otherwise, or with BondLayout::Rows, the partner-list rows below.
// Per step the rows loop
//   1. packs positions and s0 into 32-byte (double) or 16-byte (float) records, so one
//      aligned load gives a partner's x, y, z and s0;
//   2. runs the bond loop with per-class constants (c beta V^2, 1/|xi|, contact distance)
//      and one sqrt and one division per bond, the bonded short-range force folded into
//      the same scalar; each thread owns a block of rows balanced by bond count, writes its
//      own rows directly and the partners past its block into a halo buffer;
//   3. merges the halos in thread order (deterministic), converts to State::force and sets
//      s0 = s00 - alpha * s_min from the per-particle minimum stretch kept in the 4th lane;
//   4. adds the unbonded short-range pairs (damaged particles only; a Verlet list, see
//      unbonded_pairs.hpp) in thread order.
// Active region (scene ice.active_region, ice.active_tolerance): before the bond loop,
// particles that have departed from the rigid motion by more than the tolerance are marked
// active for good, and a row is evaluated once it or one of its partners is active. A skipped
// bond has both its particles within the tolerance of the rigid motion (its strain below
// 2 tol / |xi|). With the feature off or tolerance 0 every row is evaluated: the same code
// path as before, so the result is bit-identical to the full computation.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/ice/boundary.hpp"
#include "core/ice/lattice_stencil.hpp"
#include "core/physics/bond_tail.hpp"
#include "core/physics/granular_contact.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_row_pass.hpp"
#include "core/physics/stencil_bond_loop.hpp"
#include "core/physics/unbonded_pairs.hpp"

namespace propice {

namespace {

template <class T>
struct Buffers {
  std::vector<Packed4<T>> position;           // x - origin, y, z, s0
  std::vector<Packed4<T>> accumulator;        // fx, fy, fz, s_min over intact bonds
  std::vector<std::vector<Packed4<T>>> halo;  // per thread: rows [rowEnd, haloEnd)
  std::vector<ClassConstants<T>> classes;
  std::vector<T> classTable;                        // the same, [kClassFields][kClassTableSize]
  std::vector<std::vector<std::uint8_t>> breaking;  // per thread: a row's breaking flags
};

struct ThreadLists {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> broken;  // (i, j) broken this step
  std::vector<std::pair<std::uint32_t, Vec3>> push;             // unbonded short-range forces
};

}  // namespace

struct FastKernelScratch::Data {
  const Model* model = nullptr;
  std::size_t bonds = 0;
  const std::uint32_t* partnerData = nullptr;
  double micromodulus = 0, volume = 0, horizon = 0;
  int threads = 0;
  Precision precision = Precision::Double;
  std::vector<std::uint32_t> rowBegin;  // threads + 1 row boundaries, balanced by bonds
  std::vector<std::uint32_t> haloEnd;   // per thread: one past the largest partner
  Vec3 origin = Vec3::Zero();           // float positions are relative to this point
  Buffers<double> d;
  Buffers<float> f;
  std::vector<ThreadLists> lists;
  UnbondedPairs unbonded;  // unbonded short-range candidates
  // The lattice stencil's bond loop, when the model's bonds are one (else nullptr).
  std::unique_ptr<StencilBondLoop<double>> stencilDouble;
  std::unique_ptr<StencilBondLoop<float>> stencilFloat;
};

FastKernelScratch::FastKernelScratch() = default;
FastKernelScratch::~FastKernelScratch() = default;
FastKernelScratch::FastKernelScratch(const FastKernelScratch&) {}
FastKernelScratch& FastKernelScratch::operator=(const FastKernelScratch& other) {
  if (this != &other) data.reset();
  return *this;
}
FastKernelScratch::FastKernelScratch(FastKernelScratch&&) noexcept = default;
FastKernelScratch& FastKernelScratch::operator=(FastKernelScratch&&) noexcept = default;

namespace {

constexpr double kNearZero = 2.2204e-16;  // LAMMPS NEAR_ZERO

template <class T>
Buffers<T>& buffersOf(FastKernelScratch::Data& s);
template <class T>
std::unique_ptr<StencilBondLoop<T>>& stencilOf(FastKernelScratch::Data& s) {
  if constexpr (std::is_same_v<T, float>) {
    return s.stencilFloat;
  } else {
    return s.stencilDouble;
  }
}
template <>
Buffers<double>& buffersOf<double>(FastKernelScratch::Data& s) {
  return s.d;
}
template <>
Buffers<float>& buffersOf<float>(FastKernelScratch::Data& s) {
  return s.f;
}

// The rows' packed records, accumulators and halos: allocated on the rows' first use, so
// that a model walked by the stencil does not carry them (~100 bytes a particle in double).
template <class T>
void allocateRowBuffers(const Model& model, FastKernelScratch::Data& s) {
  Buffers<T>& b = buffersOf<T>(s);
  const std::size_t n = model.particleCount();
  if (b.position.size() == n) return;
  b.position.assign(n, {});
  b.accumulator.assign(n, {});
  b.halo.resize(static_cast<std::size_t>(s.threads));
  b.breaking.assign(static_cast<std::size_t>(s.threads), {});
  for (int t = 0; t < s.threads; ++t) {
    b.halo[static_cast<std::size_t>(t)].assign(s.haloEnd[t] - s.rowBegin[t + 1], {});
  }
}

// The per-class constants and, where the bonds are a lattice stencil, its bond loop.
template <class T>
void allocate(const Model& model, FastKernelScratch::Data& s) {
  Buffers<T>& b = buffersOf<T>(s);
  const PmbMaterial& mat = model.material;
  const BondList& bonds = model.bonds;
  b.classes.clear();
  for (std::size_t c = 0; c < bonds.classLength.size(); ++c) {
    const double r0 = bonds.classLength[c];
    const double beta = bonds.classFactor[c];
    ClassConstants<T> k{};
    k.r0 = static_cast<T>(r0);
    k.inverse = static_cast<T>(1.0 / r0);
    k.cbv2 = static_cast<T>(mat.micromodulus * beta * mat.volume * mat.volume);
    k.energy = static_cast<T>(0.5 * mat.micromodulus * r0 * beta * mat.volume * mat.volume);
    k.contact = static_cast<T>(shortRangeDistance(r0, mat.dx));
    b.classes.push_back(k);
  }
  b.classTable.assign(kClassFields * kClassTableSize, T(0));
  for (std::size_t c = 0; c < b.classes.size() && c < kClassTableSize; ++c) {
    const ClassConstants<T>& k = b.classes[c];
    const T fields[kClassFields] = {k.r0, k.inverse, k.cbv2, k.energy, k.contact};
    for (int f = 0; f < kClassFields; ++f) b.classTable[f * kClassTableSize + c] = fields[f];
  }
  const Vec3 origin = std::is_same_v<T, float> ? s.origin : Vec3::Zero();
  stencilOf<T>(s) = StencilBondLoop<T>::create(model, s.threads, origin, b.classes);
}

FastKernelScratch::Data& prepare(const Model& model, State& state, Precision precision,
                                 int threads) {
  auto& holder = state.work.fast.data;
  // Keyed on the model's identity and everything the scratch derives from it, so that a new
  // model at a recycled address (the GUI rebuilding one) never reuses stale constants.
  if (holder && holder->model == &model && holder->bonds == model.bonds.size() &&
      holder->partnerData == model.bonds.partner.data() && holder->threads == threads &&
      holder->precision == precision && holder->micromodulus == model.material.micromodulus &&
      holder->volume == model.material.volume && holder->horizon == model.material.horizon) {
    return *holder;
  }
  // A list put back from a checkpoint (restoreUnbondedPairs) waits in a scratch of no model.
  UnbondedPairs restored;
  if (holder && holder->model == nullptr) restored = std::move(holder->unbonded);
  holder = std::make_unique<FastKernelScratch::Data>();
  FastKernelScratch::Data& s = *holder;
  s.unbonded = std::move(restored);
  s.model = &model;
  s.bonds = model.bonds.size();
  s.partnerData = model.bonds.partner.data();
  s.micromodulus = model.material.micromodulus;
  s.volume = model.material.volume;
  s.horizon = model.material.horizon;
  s.threads = threads;
  s.precision = precision;
  const BondList& bonds = model.bonds;
  const std::size_t n = model.particleCount();
  // Rows split so that each thread gets about the same number of bonds.
  s.rowBegin.assign(static_cast<std::size_t>(threads) + 1, 0);
  for (int t = 1; t < threads; ++t) {
    const double target = static_cast<double>(bonds.size()) * t / threads;
    const auto it = std::lower_bound(bonds.offset.begin(), bonds.offset.end(),
                                     static_cast<std::uint32_t>(target));
    s.rowBegin[static_cast<std::size_t>(t)] = static_cast<std::uint32_t>(
        std::min<std::size_t>(static_cast<std::size_t>(it - bonds.offset.begin()), n));
  }
  s.rowBegin[static_cast<std::size_t>(threads)] = static_cast<std::uint32_t>(n);
  for (int t = 1; t <= threads; ++t) {
    s.rowBegin[t] = std::max(s.rowBegin[t], s.rowBegin[t - 1]);
  }
  s.haloEnd.assign(static_cast<std::size_t>(threads), 0);
  for (int t = 0; t < threads; ++t) {
    std::uint32_t end = s.rowBegin[t + 1];
    for (std::uint32_t i = s.rowBegin[t]; i < s.rowBegin[t + 1]; ++i) {
      if (bonds.offset[i + 1] > bonds.offset[i]) {
        end = std::max(end, bonds.partner[bonds.offset[i + 1] - 1] + 1);
      }
    }
    s.haloEnd[t] = end;
  }
  if (n > 0) s.origin = boundsOf(model.reference).center();
  if (precision == Precision::Float) {
    allocate<float>(model, s);
  } else {
    allocate<double>(model, s);
  }
  s.lists.assign(static_cast<std::size_t>(threads), {});
  return s;
}

struct RowSums {
  double elastic = 0;
  double repulsion = 0;
  double plasticWork = 0;
  double tailWork = 0;
};

template <class T>
auto rowPass(SimdTarget simd) {
  if constexpr (std::is_same_v<T, float>) {
    return rowPassFloat(simd);
  } else {
    return rowPassDouble(simd);
  }
}

// The bond loop of one thread over rows [begin, end). Partners j < end are written to
// `acc` directly (this thread owns those rows), the rest to `halo` (index j - end).
template <class T>
void bondRows(const Model& model, State& state, const Buffers<T>& b, Packed4<T>* acc,
              Packed4<T>* halo, std::uint32_t begin, std::uint32_t end, bool shortRange,
              const std::uint8_t* rowActive, SimdTarget simd, std::vector<std::uint8_t>& breaking,
              ThreadLists& lists, RowSums& sums) {
  const BondList& bonds = model.bonds;
  const std::uint32_t* offset = bonds.offset.data();
  const std::uint32_t* partner = bonds.partner.data();
  std::uint8_t* broken = state.broken.data();
  const PmbMaterial& mat = model.material;
  RowInput<T> in{};
  in.position = b.position.data();
  in.classes = b.classes.data();
  in.classTable = b.classTable.data();
  in.classCount = static_cast<std::uint32_t>(b.classes.size());
  in.srStiffness = static_cast<T>(pmbShortRangeStiffness(mat));
  in.nearZero = static_cast<T>(kNearZero);
  in.shortRange = shortRange;
  in.yieldStretch = static_cast<T>(mat.yieldStretch);
  in.softens = mat.softens();
  if (in.softens) in.tail = tensionTail<T>(mat.softeningRatio);
  double* plasticSet = mat.hasPlasticSets() ? state.plasticSet.data() : nullptr;
  const bool vectorFits =
      in.classCount <= kClassTableSize && model.particleCount() < kRowPassVectorParticles;
  const auto pass = rowPass<T>(vectorFits ? simd : SimdTarget::Scalar);
  RowOutput<T> out{};
  out.accumulator = acc;
  out.halo = halo;
  out.ownedEnd = end;
  for (std::uint32_t i = begin; i < end; ++i) {
    if (rowActive && !rowActive[i]) continue;  // i and its partners move rigidly
    const std::uint32_t k0 = offset[i];
    in.partner = partner + k0;
    in.lengthClass = bonds.lengthClass.data() + k0;
    in.broken = broken + k0;
    in.plasticSet = plasticSet ? plasticSet + k0 : nullptr;
    in.i = i;
    in.count = offset[i + 1] - k0;
    if (breaking.size() < in.count) breaking.resize((in.count + 15) / 16 * 16);
    out.breaking = breaking.data();
    pass(in, out);
    sums.elastic += static_cast<double>(out.elastic);
    sums.repulsion += static_cast<double>(out.repulsion);
    sums.plasticWork += static_cast<double>(out.plasticWork);
    sums.tailWork += static_cast<double>(out.tailWork);
    if (out.anyBreaking) {
      for (std::uint32_t k = 0; k < in.count; ++k) {
        if (!out.breaking[k]) continue;
        broken[k0 + k] = 1;
        lists.broken.emplace_back(i, in.partner[k]);
      }
    }
    // Row i's own bonds come after the contributions of earlier rows, as in the reference.
    Packed4<T>& mine = acc[i];
    mine.v[0] += out.force[0];
    mine.v[1] += out.force[1];
    mine.v[2] += out.force[2];
    mine.v[3] = std::min(mine.v[3], out.minStretch);
  }
}

// Updates the active flags and the evaluated rows; returns the row mask, or nullptr when
// every row is to be evaluated (feature off, tolerance 0, or everything awake).
const std::uint8_t* updateActiveRegion(const Model& model, State& state, int threads) {
  const IceSpec& ice = model.scene.ice;
  const std::size_t n = model.particleCount();
  if (!ice.activeRegion || !(ice.activeTolerance > 0) || n == 0) {
    state.active.clear();
    state.rowActive.clear();
    state.activeFraction = 1;
    return nullptr;
  }
  if (state.active.size() != n || state.rowActive.size() != n) {
    state.active.assign(n, 0);
    state.rowActive.assign(n, 0);
  }
  const Vec3 shift = rigidVelocity(model.scene) * state.time;
  const double tolerance2 = ice.activeTolerance * ice.activeTolerance;
  const BondList& bonds = model.bonds;
  std::uint8_t* active = state.active.data();
  std::uint8_t* rows = state.rowActive.data();
  std::size_t evaluated = 0;
#pragma omp parallel num_threads(threads) reduction(+ : evaluated)
  {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (active[i]) continue;
      if (state.brokenCount[i] > 0 ||
          (state.position[i] - model.reference[i] - shift).squaredNorm() > tolerance2) {
        active[i] = 1;
      }
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!rows[i]) {
        bool on = active[i] != 0;
        for (std::uint32_t k = bonds.offset[i]; k < bonds.offset[i + 1] && !on; ++k) {
          on = active[bonds.partner[k]] != 0;
        }
        rows[i] = on ? 1 : 0;
      }
      evaluated += rows[i];
    }
  }
  state.activeFraction = static_cast<double>(evaluated) / static_cast<double>(n);
  return evaluated == n ? nullptr : rows;
}

// The partner-list bond loop of one thread of the force region (it holds barriers): packs
// its rows, runs them, merges the lower threads' halos and writes State::force and s0.
template <class T>
void rowsThread(int t, const Model& model, State& state, FastKernelScratch::Data& s,
                const std::uint8_t* rowActive, SimdTarget simd, ThreadLists& lists, double& elastic,
                double& repulsion, double& plasticWork, double& tailWork) {
  Buffers<T>& b = buffersOf<T>(s);
  const PmbMaterial& mat = model.material;
  const bool shortRange = model.scene.ice.shortRange;
  const double alpha = mat.alpha;
  const double s00 = mat.criticalStretch;
  const bool trackFloor = alpha > 0;
  const Vec3 origin = std::is_same_v<T, float> ? s.origin : Vec3::Zero();
  const T infinity = std::numeric_limits<T>::infinity();
  const std::uint32_t begin = s.rowBegin[t], end = s.rowBegin[t + 1];
  for (std::uint32_t i = begin; i < end; ++i) {
    const Vec3 p = state.position[i] - origin;
    b.position[i] = {{static_cast<T>(p.x()), static_cast<T>(p.y()), static_cast<T>(p.z()),
                      static_cast<T>(state.stretchLimit[i])}};
    b.accumulator[i] = {{0, 0, 0, infinity}};
  }
  std::vector<Packed4<T>>& halo = b.halo[static_cast<std::size_t>(t)];
  std::fill(halo.begin(), halo.end(), Packed4<T>{{0, 0, 0, infinity}});
#pragma omp barrier
  RowSums sums;
  bondRows<T>(model, state, b, b.accumulator.data(), halo.data(), begin, end, shortRange, rowActive,
              simd, b.breaking[static_cast<std::size_t>(t)], lists, sums);
  elastic += sums.elastic;
  plasticWork += sums.plasticWork;
  tailWork += sums.tailWork;
  repulsion += sums.repulsion;
#pragma omp barrier
  // Each thread adds the lower threads' halos into its own rows, in thread order.
  for (int u = 0; u < t; ++u) {
    const std::uint32_t hb = s.rowBegin[u + 1], he = s.haloEnd[u];
    const std::uint32_t lo = std::max(hb, begin), hi = std::min(he, end);
    const Packed4<T>* h = b.halo[static_cast<std::size_t>(u)].data();
    for (std::uint32_t i = lo; i < hi; ++i) {
      Packed4<T>& a = b.accumulator[i];
      const Packed4<T>& g = h[i - hb];
      a.v[0] += g.v[0];
      a.v[1] += g.v[1];
      a.v[2] += g.v[2];
      a.v[3] = std::min(a.v[3], g.v[3]);
    }
  }
  for (std::uint32_t i = begin; i < end; ++i) {
    const Packed4<T>& a = b.accumulator[i];
    state.force[i] = Vec3(a.v[0], a.v[1], a.v[2]);
    // Particles with no intact bond keep their last limit.
    if (trackFloor && a.v[3] < infinity) {
      state.stretchLimit[i] = s00 - alpha * static_cast<double>(a.v[3]);
    }
  }
}

template <class T>
Vec3 run(const Model& model, State& state, FastKernelScratch::Data& s, SimdTarget simd,
         BondLayout layout) {
  const PmbMaterial& mat = model.material;
  const std::size_t n = model.particleCount();
  const bool shortRange = model.scene.ice.shortRange;

  // Unbonded pairs can only come close where bonds have broken.
  std::vector<std::uint32_t>& damaged = state.work.damaged;
  damaged.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (state.brokenCount[i] > 0) damaged.push_back(static_cast<std::uint32_t>(i));
  }
  const std::vector<UnbondedPairs::Pair>* unbonded =
      shortRange && !damaged.empty() ? &s.unbonded.update(model, state.position, damaged) : nullptr;
  const std::uint8_t* rowActive = updateActiveRegion(model, state, s.threads);
  StencilBondLoop<T>* stencil = layout == BondLayout::Best ? stencilOf<T>(s).get() : nullptr;
  if (stencil) {
    stencil->beforeEvaluation(model, state, rowActive != nullptr);
  } else {
    allocateRowBuffers<T>(model, s);
  }

  const GranularLaw granular = granularLaw(mat, model.scene.ice, model.particleMass);
  double elastic = 0, repulsion = 0, granularPower = 0, plasticWork = 0, tailWork = 0;
#pragma omp parallel num_threads(s.threads) reduction(+ : elastic, repulsion, granularPower, \
                                                          plasticWork, tailWork)
  {
    const int t = omp_get_thread_num();
    ThreadLists& lists = s.lists[static_cast<std::size_t>(t)];
    lists.broken.clear();
    lists.push.clear();
    if (stencil) {
      stencil->runThread(t, model, state, rowActive, simd, lists.broken, elastic, repulsion,
                         plasticWork, tailWork);
    } else {
      rowsThread<T>(t, model, state, s, rowActive, simd, lists, elastic, repulsion, plasticWork,
                    tailWork);
    }

    if (unbonded) {
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < unbonded->size(); ++k) {
        const UnbondedPairs::Pair& pair = (*unbonded)[k];
        const GranularForce g =
            granularForce(state.position[pair.j] - state.position[pair.i],
                          state.velocity[pair.j] - state.velocity[pair.i], pair.contact, granular);
        if (g.touching) {
          lists.push.emplace_back(pair.i, -g.onJ);
          lists.push.emplace_back(pair.j, g.onJ);
          repulsion += g.energy;
          granularPower += g.power;
        }
      }
    }
  }

  for (const ThreadLists& lists : s.lists) {
    for (const auto& [i, f] : lists.push) state.force[i] += f;
  }
  for (const ThreadLists& lists : s.lists) {
    for (const auto& [i, j] : lists.broken) {
      ++state.brokenCount[i];
      ++state.brokenCount[j];
      ++state.brokenBonds;
      state.ledger.fracture += bondEnergy(model, state, i, j);
    }
  }
  if (stencil) {
    for (const ThreadLists& lists : s.lists) stencil->commitBroken(model, state, lists.broken);
  }
  state.elasticEnergy = elastic;
  state.shortRangeEnergy = repulsion;
  state.ledger.granularLoss += granularPower * model.time.dt;
  state.ledger.crushing += plasticWork;
  state.ledger.softening += tailWork;

  return heldForceSum(model, state);
}

}  // namespace

Vec3 computeForcesFast(const Model& model, State& state, Precision precision, SimdTarget simd,
                       BondLayout layout) {
  const int threads = std::max(1, omp_get_max_threads());
  FastKernelScratch::Data& s = prepare(model, state, precision, threads);
  if (precision == Precision::Float) return run<float>(model, state, s, simd, layout);
  return run<double>(model, state, s, simd, layout);
}

Vec3 computeForcesFast(const Model& model, State& state, Precision precision) {
  return computeForcesFast(model, state, precision, model.simd, model.bondLayout);
}

UnbondedPairs::Record unbondedPairsRecord(const State& state) {
  const auto& holder = state.work.fast.data;
  return holder ? holder->unbonded.record() : UnbondedPairs::Record{};
}

void restoreUnbondedPairs(const Model& model, State& state, UnbondedPairs::Record record) {
  auto& holder = state.work.fast.data;
  holder = std::make_unique<FastKernelScratch::Data>();
  holder->unbonded.restore(model, std::move(record));
}

namespace {
template <class T>
KernelFootprint footprintIn(bool rows, bool plasticSets) {
  KernelFootprint k;
  // The unbonded-pair list: float positions of its last build, the listed flags, and the
  // double copy and cell list (an index a particle) its rebuild makes.
  k.bytesPerParticle =
      sizeof(Eigen::Vector3f) + sizeof(std::uint8_t) + sizeof(Vec3) + sizeof(std::uint32_t);
  if (rows) {
    // Packed positions and accumulators (Buffers<T>); the halos are a thread's few rows.
    k.bytesPerParticle += 2 * sizeof(Packed4<T>);
  } else {
    // Structure-of-arrays positions and s0, each thread's accumulators (fx, fy, fz, s_min),
    // the kernel order, and a broken bit a bond in words of StencilMask<T>.
    k.bytesPerParticle += 8 * sizeof(T) + sizeof(std::uint32_t);
    k.bytesPerBond += 1.0 / 8.0;
    // An ice that crushes or softens: the plastic sets in stencil order and each one's bond
    // index.
    if (plasticSets) k.bytesPerBond += sizeof(T) + sizeof(std::uint32_t);
  }
  return k;
}
}  // namespace

KernelFootprint fastKernelFootprint(Precision precision, bool rows, bool plasticSets) {
  return precision == Precision::Float ? footprintIn<float>(rows, plasticSets)
                                       : footprintIn<double>(rows, plasticSets);
}

bool usesLatticeStencil(const Model& model, std::string* whyNot) {
  return buildLatticeStencil(model.reference, model.bonds, model.material.dx,
                             model.material.horizon, whyNot)
      .has_value();
}

}  // namespace propice
