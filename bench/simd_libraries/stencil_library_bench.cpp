// stencil_library_bench [scene.toml] [--rounds N] [--amplitude A] [--highway-sse4]: the stencil
// pass (core/physics/pmb_stencil_pass.hpp) in its generic form, in Highway (core/, one source for
// every target) and in xsimd 8.1 (stencil_pass_xsimd.cpp, one translation unit per instruction
// set), on the same inputs in one run, on one thread, in double and in float. The default scene
// is `propice bench`'s disk problem (103k particles); its positions are displaced at random by
// A dx (default 2e-4, a few per cent of the bonds then break) and every 97th particle is moved
// halfway to the next, as tests/kernel_test_support.hpp's deform does, so that the break test,
// the break list and the short-range branch all run. One bond in 20 starts broken, so that the
// pass reads broken bits as well as writing them.
//
// The buffers are stencil_bond_loop.cpp's for one thread: kernel order, structure of arrays,
// kStencilGuard elements around each, the broken bits in its layout. The versions run in
// interleaved rounds (A B C ... C B A ...) so that the machine's noise falls on all of them
// alike; the table shows the median and the fastest of the rounds in ns per bond, and the
// median of the rounds' ratios of the generic pass's time to the version's. Each version's
// forces, broken bits and break count are checked against the generic pass: max |dF| / max |F|
// below 1e-12 in double and 1e-5 in float, the same bits (in float a bond whose stretch is at
// its limit to round-off may break in one and not the other: counted as a tie, not a
// difference); a version that differs makes the exit status 1.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>
#include <xsimd/xsimd.hpp>

#include "bench/simd_libraries/stencil_pass_xsimd.hpp"
#include "core/base/simd_target.hpp"
#include "core/ice/lattice_stencil.hpp"
#include "core/ice/material.hpp"
#include "core/model/model.hpp"
#include "core/model/state.hpp"
#include "core/physics/pmb_forces.hpp"
#include "core/physics/pmb_stencil_pass.hpp"
#include "core/physics/pmb_vector_passes.hpp"
#include "core/scene/scene.hpp"

namespace {

using namespace propice;
using Clock = std::chrono::steady_clock;

// A buffer with kStencilGuard spare elements on each side, as StencilBondLoop's.
template <class T>
struct Guarded {
  std::vector<T> storage;
  void assign(std::size_t n, T value) { storage.assign(n + 2 * kStencilGuard, value); }
  void fill(T value) { std::fill(storage.begin(), storage.end(), value); }
  T* data() { return storage.data() + kStencilGuard; }
  T& operator[](std::size_t i) { return storage[i + kStencilGuard]; }
};

template <class T>
using Pass = void (*)(const StencilInput<T>&, const StencilRun&, StencilOutput<T>&);

template <class T>
struct Version {
  Version(std::string name_, Pass<T> pass_, std::string peer_ = "")
      : name(std::move(name_)), pass(pass_), peer(std::move(peer_)) {}
  std::string name;
  Pass<T> pass;
  std::string peer;             // the Highway version of the same width, for an xsimd one
  std::vector<double> seconds;  // one per round
  // The last evaluation's results.
  std::vector<T> fx, fy, fz;
  std::vector<StencilMask<T>> flags;
  std::size_t breaks = 0;
  double elastic = 0;
};

// The stencil pass's inputs for the whole model on one thread.
template <class T>
class Bench {
 public:
  Bench(const Model& model, const State& state, const LatticeStencil& stencil) : stencil_(stencil) {
    const std::size_t n = model.particleCount();
    const PmbMaterial& mat = model.material;
    for (std::size_t c = 0; c < model.bonds.classLength.size(); ++c) {
      const double r0 = model.bonds.classLength[c], beta = model.bonds.classFactor[c];
      ClassConstants<T> k{};
      k.r0 = static_cast<T>(r0);
      k.inverse = static_cast<T>(1.0 / r0);
      k.cbv2 = static_cast<T>(mat.micromodulus * beta * mat.volume * mat.volume);
      k.energy = static_cast<T>(0.5 * mat.micromodulus * r0 * beta * mat.volume * mat.volume);
      k.contact = static_cast<T>(shortRangeDistance(r0, mat.dx));
      classes_.push_back(k);
    }
    // Float positions relative to the block's centre, as the fast kernel's.
    const Vec3 origin =
        std::is_same_v<T, float> ? boundsOf(model.reference).center() : Vec3(Vec3::Zero());
    x_.assign(n, 0);
    y_.assign(n, 0);
    z_.assign(n, 0);
    s0_.assign(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint32_t i = stencil.order[p];
      const Vec3 q = state.position[i] - origin;
      x_[p] = static_cast<T>(q.x());
      y_[p] = static_cast<T>(q.y());
      z_[p] = static_cast<T>(q.z());
      s0_[p] = static_cast<T>(state.stretchLimit[i]);
    }
    std::size_t end = n;
    constexpr unsigned W = kStencilLanes<T>;
    std::size_t words = 0, longest = 0;
    for (const StencilRun& run : stencil.runs) {
      for (std::uint32_t k = run.firstTask; k < run.firstTask + run.taskCount; ++k) {
        const StencilTask& task = stencil.tasks[k];
        end = std::max<std::size_t>(end, run.start + task.end + task.delta);
      }
      flagBase_.push_back(static_cast<std::uint32_t>(words));
      const std::size_t runWords = (run.length + W - 1) / W * run.taskCount;
      words += runWords;
      longest = std::max(longest, runWords * W);
    }
    size_ = end;
    fx_.assign(end, 0);
    fy_.assign(end, 0);
    fz_.assign(end, 0);
    sMin_.assign(end, 0);
    // One bond in 20 broken beforehand, at random.
    initialFlags_.assign(words, 0);
    std::mt19937 rng(7);
    for (auto& word : initialFlags_) {
      for (unsigned lane = 0; lane < W; ++lane) {
        if (rng() % 20 == 0) word = static_cast<StencilMask<T>>(word | (1u << lane));
      }
    }
    breaks_.assign(longest, {});
    in_.x = x_.data();
    in_.y = y_.data();
    in_.z = z_.data();
    in_.s0 = s0_.data();
    in_.rowActive = nullptr;
    in_.tasks = stencil.tasks.data();
    in_.classes = classes_.data();
    in_.srStiffness = static_cast<T>(pmbShortRangeStiffness(mat));
    in_.nearZero = static_cast<T>(2.2204e-16);  // LAMMPS NEAR_ZERO, as stencil_bond_loop.cpp
    in_.shortRange = model.scene.ice.shortRange;
  }

  // One evaluation of every run by `v`: appends its time, keeps its results.
  void evaluate(Version<T>& v) {
    fx_.fill(0);
    fy_.fill(0);
    fz_.fill(0);
    sMin_.fill(std::numeric_limits<T>::infinity());
    flags_ = initialFlags_;
    StencilOutput<T> out{};
    out.fx = fx_.data();
    out.fy = fy_.data();
    out.fz = fz_.data();
    out.sMin = sMin_.data();
    out.base = 0;
    out.breaks = breaks_.data();
    std::size_t breaks = 0;
    const auto t0 = Clock::now();
    for (std::size_t r = 0; r < stencil_.runs.size(); ++r) {
      out.broken = flags_.data() + flagBase_[r];
      out.breakCount = 0;
      v.pass(in_, stencil_.runs[r], out);
      // An entry holds the lanes of one vector: the generic pass's one, the others' several.
      for (std::uint32_t e = 0; e < out.breakCount; ++e) {
        breaks += static_cast<std::size_t>(__builtin_popcount(out.breaks[e].lanes));
      }
    }
    const auto t1 = Clock::now();
    v.seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
    v.fx.assign(fx_.data(), fx_.data() + size_);
    v.fy.assign(fy_.data(), fy_.data() + size_);
    v.fz.assign(fz_.data(), fz_.data() + size_);
    v.flags = flags_;
    v.breaks = breaks;
    v.elastic = static_cast<double>(out.elastic);
  }

  std::size_t bitCount(const std::vector<StencilMask<T>>& flags) const {
    std::size_t bits = 0;
    for (const auto w : flags) bits += static_cast<std::size_t>(__builtin_popcount(w));
    return bits;
  }
  const std::vector<StencilMask<T>>& initialFlags() const { return initialFlags_; }

  // Whether every bit where `a` and `b` differ is a bond whose break test is a tie in T: its
  // stretch, in double from the same T positions, within T's resolution of s of the limit
  // (an ulp of r is r / r0 ulps of s, since s = (r - r0) / r0).
  bool tiesOnly(const std::vector<StencilMask<T>>& a, const std::vector<StencilMask<T>>& b) {
    constexpr unsigned W = kStencilLanes<T>;
    const double eps = std::numeric_limits<T>::epsilon();
    for (std::size_t r = 0; r < stencil_.runs.size(); ++r) {
      const StencilRun& run = stencil_.runs[r];
      const std::size_t end = r + 1 < flagBase_.size() ? flagBase_[r + 1] : a.size();
      for (std::size_t w = flagBase_[r]; w < end; ++w) {
        const unsigned differ = a[w] ^ b[w];
        const std::uint32_t word = static_cast<std::uint32_t>(w - flagBase_[r]);
        const StencilTask& task = stencil_.tasks[run.firstTask + word % run.taskCount];
        for (unsigned lane = 0; lane < W; ++lane) {
          if (!(differ >> lane & 1u)) continue;
          const std::uint32_t i = run.start + (word / run.taskCount) * W + lane;
          const std::uint32_t j = i + static_cast<std::uint32_t>(task.delta);
          const double dx = double(x_[j]) - double(x_[i]), dy = double(y_[j]) - double(y_[i]),
                       dz = double(z_[j]) - double(z_[i]);
          const double r0 = classes_[task.lengthClass].r0;
          const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
          const double stretch = (length - r0) / r0;
          const double limit = std::min(double(s0_[i]), double(s0_[j]));
          if (std::abs(stretch - limit) > 8 * eps * length / r0) return false;
        }
      }
    }
    return true;
  }

 private:
  const LatticeStencil& stencil_;
  std::vector<ClassConstants<T>> classes_;
  Guarded<T> x_, y_, z_, s0_, fx_, fy_, fz_, sMin_;
  std::size_t size_ = 0;
  std::vector<std::uint32_t> flagBase_;
  std::vector<StencilMask<T>> initialFlags_, flags_;
  std::vector<StencilBreak> breaks_;
  StencilInput<T> in_{};
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The median over the rounds of a's time / b's: each round runs them moments apart, under the
// same load, where the medians of their own times may come from different moments.
template <class T>
double pairedRatio(const Version<T>& a, const Version<T>& b) {
  std::vector<double> ratios;
  for (std::size_t k = 0; k < a.seconds.size(); ++k) ratios.push_back(a.seconds[k] / b.seconds[k]);
  return median(ratios);
}

// max |F_v - F_ref| / max |F_ref| over the particles.
template <class T>
double forceError(const Version<T>& v, const Version<T>& ref) {
  double diff = 0, scale = 0;
  for (std::size_t k = 0; k < ref.fx.size(); ++k) {
    const double ex = double(v.fx[k]) - double(ref.fx[k]), ey = double(v.fy[k]) - double(ref.fy[k]),
                 ez = double(v.fz[k]) - double(ref.fz[k]);
    diff = std::max(diff, std::sqrt(ex * ex + ey * ey + ez * ez));
    const double fx = ref.fx[k], fy = ref.fy[k], fz = ref.fz[k];
    scale = std::max(scale, std::sqrt(fx * fx + fy * fy + fz * fz));
  }
  return scale > 0 ? diff / scale : diff;
}

bool hasHighway(SimdTarget target) {
  const auto targets = runnableSimdTargets();
  return std::find(targets.begin(), targets.end(), target) != targets.end();
}

// Runs every version in `rounds` interleaved rounds after one warm-up round, prints the table
// and returns whether all agree with the generic pass.
template <class T>
bool run(const char* precision, const Model& model, const State& state,
         const LatticeStencil& stencil, int rounds, bool highwaySse4) {
  Bench<T> bench(model, state, stencil);
  const auto arch = xsimd::available_architectures();
  std::vector<Version<T>> versions;
  versions.emplace_back("generic", static_cast<Pass<T>>(stencilPassGeneric));
  const auto highway = [&](const char* name, SimdTarget target) {
    Pass<T> pass = nullptr;
    if constexpr (std::is_same_v<T, float>) {
      pass = vectorStencilPassFloat(target);
    } else {
      pass = vectorStencilPassDouble(target);
    }
    if (hasHighway(target) && pass) versions.emplace_back(name, pass);
  };
  // Highway 1.0.3's SSE4 MaskedLoad is IfThenElseZero(m, Load(d, p)), an aligned load
  // (movapd), and the partners' addresses are not aligned: that pass faults on this input.
  if (highwaySse4) {
    highway("Highway SSE4", SimdTarget::Sse4);
  } else {
    std::printf(
        "(Highway SSE4 left out: its MaskedLoad faults on unaligned addresses in "
        "Highway 1.0.3; --highway-sse4 runs it)\n");
  }
  highway("Highway AVX2", SimdTarget::Avx2);
  highway("Highway AVX-512", SimdTarget::Avx512);
  const auto xs = [&](const char* name, const char* peer, bool available, Pass<T> pass) {
    if (available) versions.emplace_back(name, pass, peer);
  };
  xs("xsimd SSE4.2", "Highway SSE4", arch.sse4_2,
     static_cast<Pass<T>>(bench::xsimdStencilPassSse4));
  xs("xsimd AVX2", "Highway AVX2", arch.fma3_avx2,
     static_cast<Pass<T>>(bench::xsimdStencilPassAvx2));
  // AVX-512 as Highway's AVX-512 target requires it: F, VL, DQ, BW.
  xs("xsimd AVX-512", "Highway AVX-512",
     arch.avx512f && arch.avx512dq && arch.avx512bw && hasHighway(SimdTarget::Avx512),
     static_cast<Pass<T>>(bench::xsimdStencilPassAvx512));
  for (int round = 0; round <= rounds; ++round) {
    // Forwards in even rounds, backwards in odd ones, so that no version always follows the
    // same one (the caches and the clock it leaves behind).
    for (std::size_t k = 0; k < versions.size(); ++k) {
      bench.evaluate(versions[round % 2 ? versions.size() - 1 - k : k]);
    }
    if (round == 0) {  // warm-up: not counted
      for (Version<T>& v : versions) v.seconds.clear();
    }
  }
  const double bonds = static_cast<double>(stencil.bonds);
  const Version<T>& ref = versions.front();
  const double tolerance = std::is_same_v<T, float> ? 1e-5 : 1e-12;
  std::printf(
      "\n%s: %zu bonds, %zu broken beforehand, %zu break in the evaluation; median of "
      "%d rounds\n",
      precision, stencil.bonds, bench.bitCount(bench.initialFlags()), ref.breaks, rounds);
  std::printf("  %-16s %9s %9s %9s %9s %14s %10s %12s\n", "version", "ns/bond", "min", "ratio",
              "Hwy/this", "max|dF|/max|F|", "bits", "dE/E");
  bool ok = true;
  for (const Version<T>& v : versions) {
    const double ns = 1e9 * median(v.seconds) / bonds;
    char peer[16] = "";  // > 1: this xsimd version is faster than Highway's
    for (const Version<T>& h : versions) {
      if (!v.peer.empty() && h.name == v.peer) {
        std::snprintf(peer, sizeof peer, "%.3f", pairedRatio(h, v));
      }
    }
    const double best = 1e9 * *std::min_element(v.seconds.begin(), v.seconds.end()) / bonds;
    const double error = forceError(v, ref);
    std::size_t bitsDiffer = 0;
    for (std::size_t w = 0; w < ref.flags.size(); ++w) {
      bitsDiffer += static_cast<std::size_t>(__builtin_popcount(v.flags[w] ^ ref.flags[w]));
    }
    // A float stretch at its limit may round either way; double's are far from ties.
    const bool ties = std::is_same_v<T, float> && bench.tiesOnly(v.flags, ref.flags);
    const bool sameBits = bitsDiffer == 0 && v.breaks == ref.breaks;
    const std::string bits =
        sameBits ? "same" : std::to_string(bitsDiffer) + (ties ? " ties" : " differ");
    const bool agrees = error < tolerance && (sameBits || ties);
    ok = ok && agrees;
    std::printf("  %-16s %9.3f %9.3f %9.3f %9.9s %14.2e %10s %12.2e%s\n", v.name.c_str(), ns, best,
                pairedRatio(ref, v), peer, error, bits.c_str(),
                std::abs(v.elastic - ref.elastic) / ref.elastic, agrees ? "" : "  <- differs");
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenePath =
      std::string(PROPICE_ASSET_DIR) + "/../bench/scenes/disk_impact_lammps.toml";
  int rounds = 11;
  double amplitude = 2e-4;
  bool highwaySse4 = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--rounds" && a + 1 < argc) {
      rounds = std::max(1, std::atoi(argv[++a]));
    } else if (arg == "--amplitude" && a + 1 < argc) {
      amplitude = std::atof(argv[++a]);
    } else if (arg == "--highway-sse4") {
      highwaySse4 = true;
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "usage: %s [scene.toml] [--rounds N] [--amplitude A] [--highway-sse4]\n",
                   argv[0]);
      return 2;
    } else {
      scenePath = arg;
    }
  }
  const auto model = buildModel(loadScene(scenePath));
  State state = makeInitialState(*model);
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, amplitude * model->material.dx);
  for (Vec3& p : state.position) p += Vec3(g(rng), g(rng), g(rng));
  for (std::size_t i = 0; i + 1 < state.position.size(); i += 97) {
    state.position[i] = 0.5 * (state.position[i] + state.position[i + 1]);
  }
  std::string whyNot;
  const auto stencil = buildLatticeStencil(model->reference, model->bonds, model->material.dx,
                                           model->material.horizon, &whyNot);
  if (!stencil) {
    std::fprintf(stderr, "%s: no lattice stencil: %s\n", scenePath.c_str(), whyNot.c_str());
    return 1;
  }
  std::printf("%s: %zu particles, %zu bonds, %zu runs; one thread; Highway targets: %s\n",
              scenePath.c_str(), model->particleCount(), stencil->bonds, stencil->runs.size(),
              runnableSimdTargetList().c_str());
  const bool okDouble = run<double>("double", *model, state, *stencil, rounds, highwaySse4);
  const bool okFloat = run<float>("float", *model, state, *stencil, rounds, highwaySse4);
  return okDouble && okFloat ? 0 : 1;
}
