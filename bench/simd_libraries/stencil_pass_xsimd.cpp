// The stencil pass with xsimd 8.1 (see stencil_pass_xsimd.hpp), line for line the Highway
// pass of core/physics/pmb_stencil_pass_vector.cpp: a lane group of kStencilLanes<T> run
// positions taken in batches of the instruction set's width, each walking the run's tasks with
// contiguous masked loads and stores, the broken bits, the break list, the short-range branch
// and 1/r as there. Compiled once per instruction set: PROPICE_XSIMD_SET is 1 (SSE4.2),
// 2 (AVX2 + FMA) or 3 (AVX-512), with that set's -m flags (bench/CMakeLists.txt).
//
// What xsimd 8.1 does not have, and is done here with the instruction set's intrinsics on
// the batches' registers (the shim below): masked loads and stores, and a mask from or to a
// word of bits. Its AVX-512 rsqrt does not build with -mavx512f (double calls the Xeon Phi
// instruction of AVX-512ER, float an intrinsic GCC does not have), so the 14-bit estimate is
// an intrinsic too; its AVX-512 fma and fnma are a multiply and an add (no kernel for the
// set), so they are intrinsics there as well. Everything but the pass's entry points is in an
// anonymous namespace: the same inline code compiled with -mavx512f and without must not be
// merged by the linker.
#include "bench/simd_libraries/stencil_pass_xsimd.hpp"

#include <immintrin.h>

#include <cstdint>
#include <type_traits>
#include <xsimd/xsimd.hpp>

#if PROPICE_XSIMD_SET == 1
#define PROPICE_XSIMD_ENTRY xsimdStencilPassSse4
#elif PROPICE_XSIMD_SET == 2
#define PROPICE_XSIMD_ENTRY xsimdStencilPassAvx2
#elif PROPICE_XSIMD_SET == 3
#define PROPICE_XSIMD_ENTRY xsimdStencilPassAvx512
#else
#error "PROPICE_XSIMD_SET must be 1 (SSE4.2), 2 (AVX2) or 3 (AVX-512)"
#endif

namespace propice::bench {

namespace {

#if PROPICE_XSIMD_SET == 1
using Arch = xsimd::sse4_2;
#elif PROPICE_XSIMD_SET == 2
using Arch = xsimd::fma3<xsimd::avx2>;  // plain xsimd::avx2 would not fuse fma
#else
using Arch = xsimd::avx512f;
#endif
template <class T>
using Vec = xsimd::batch<T, Arch>;
template <class T>
using Mask = xsimd::batch_bool<T, Arch>;

// Bits 0 .. n-1 set (n <= 64).
inline std::uint64_t lowBits(unsigned n) {
  return n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
}

// Bit l set where p[l] == 0, for l < n.
inline std::uint64_t zeroByteBits(const std::uint8_t* p, unsigned n) {
  std::uint64_t bits = 0;
  for (unsigned l = 0; l < n; ++l) bits |= std::uint64_t{p[l] == 0} << l;
  return bits;
}

// ---- The shim: what xsimd 8.1 lacks, per instruction set.

// The mask whose lane l is bit l of `bits`.
template <class T>
inline Mask<T> maskFromBits(std::uint64_t bits) {
#if PROPICE_XSIMD_SET == 3
  // AVX-512 masks are bit words already (xsimd's batch_bool holds a __mmask8 / __mmask16).
  return Mask<T>(static_cast<typename Mask<T>::register_type>(bits));
#else
  // Lane l tests bit l of the broadcast word, as Highway's LoadMaskBits does.
  using I = std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t>;
  alignas(64) static constexpr I kLaneBit[16] = {1,   2,   4,    8,    16,   32,   64,    128,
                                                 256, 512, 1024, 2048, 4096, 8192, 16384, 32768};
  const auto lane = xsimd::batch<I, Arch>::load_aligned(kLaneBit);
  const auto word = xsimd::batch<I, Arch>(static_cast<I>(bits));
  return xsimd::bool_cast((word & lane) == lane);
#endif
}

// Bit l set where lane l of m is.
template <class T>
inline std::uint64_t bitsFromMask(Mask<T> m) {
#if PROPICE_XSIMD_SET == 3
  return static_cast<std::uint64_t>(m.data);
#elif PROPICE_XSIMD_SET == 2
  if constexpr (sizeof(T) == 8) {
    return static_cast<std::uint64_t>(_mm256_movemask_pd(m));
  } else {
    return static_cast<std::uint64_t>(_mm256_movemask_ps(m));
  }
#else
  if constexpr (sizeof(T) == 8) {
    return static_cast<std::uint64_t>(_mm_movemask_pd(m));
  } else {
    return static_cast<std::uint64_t>(_mm_movemask_ps(m));
  }
#endif
}

// p[l] where m, else 0. SSE4 has no masked load: it loads whole and blends, which the
// buffers' guard elements (kStencilGuard) make safe, as for Highway's SSE4 target.
template <class T>
inline Vec<T> maskedLoad(Mask<T> m, const T* p) {
#if PROPICE_XSIMD_SET == 3
  if constexpr (sizeof(T) == 8) {
    return _mm512_maskz_loadu_pd(m.data, p);
  } else {
    return _mm512_maskz_loadu_ps(m.data, p);
  }
#elif PROPICE_XSIMD_SET == 2
  if constexpr (sizeof(T) == 8) {
    return _mm256_maskload_pd(p, _mm256_castpd_si256(m));
  } else {
    return _mm256_maskload_ps(p, _mm256_castps_si256(m));
  }
#else
  return xsimd::select(m, Vec<T>::load_unaligned(p), Vec<T>(T(0)));
#endif
}

// p[l] = v[l] where m; the other elements are not written. SSE4: lane by lane, as Highway
// (maskmov bypasses the caches).
template <class T>
inline void maskedStore(Vec<T> v, Mask<T> m, T* p) {
#if PROPICE_XSIMD_SET == 3
  if constexpr (sizeof(T) == 8) {
    _mm512_mask_storeu_pd(p, m.data, v);
  } else {
    _mm512_mask_storeu_ps(p, m.data, v);
  }
#elif PROPICE_XSIMD_SET == 2
  if constexpr (sizeof(T) == 8) {
    _mm256_maskstore_pd(p, _mm256_castpd_si256(m), v);
  } else {
    _mm256_maskstore_ps(p, _mm256_castps_si256(m), v);
  }
#else
  alignas(16) T lanes[Vec<T>::size];
  v.store_aligned(lanes);
  const std::uint64_t bits = bitsFromMask<T>(m);
  for (unsigned l = 0; l < Vec<T>::size; ++l) {
    if (bits >> l & 1u) p[l] = lanes[l];
  }
#endif
}

// a b + c and c - a b.
template <class T>
inline Vec<T> mulAdd(Vec<T> a, Vec<T> b, Vec<T> c) {
#if PROPICE_XSIMD_SET == 3
  if constexpr (sizeof(T) == 8) {
    return _mm512_fmadd_pd(a, b, c);
  } else {
    return _mm512_fmadd_ps(a, b, c);
  }
#else
  return xsimd::fma(a, b, c);
#endif
}
template <class T>
inline Vec<T> negMulAdd(Vec<T> a, Vec<T> b, Vec<T> c) {
#if PROPICE_XSIMD_SET == 3
  if constexpr (sizeof(T) == 8) {
    return _mm512_fnmadd_pd(a, b, c);
  } else {
    return _mm512_fnmadd_ps(a, b, c);
  }
#else
  return xsimd::fnma(a, b, c);
#endif
}

// 1 / sqrt(a) as vector_lanes-inl.hpp's inverseSqrt: float, the CPU's estimate and two Newton
// steps; double, a square root and a division, except on AVX-512 (14-bit estimate).
template <class T>
inline Vec<T> inverseSqrt(Vec<T> a) {
  bool estimate = sizeof(T) == 4;
  Vec<T> y;
#if PROPICE_XSIMD_SET == 3
  estimate = true;
  if constexpr (sizeof(T) == 8) {
    y = _mm512_rsqrt14_pd(a);
  } else {
    y = _mm512_rsqrt14_ps(a);
  }
#else
  if constexpr (sizeof(T) == 4) y = xsimd::rsqrt(a);
#endif
  if (!estimate) return Vec<T>(T(1)) / xsimd::sqrt(a);
  for (int step = 0; step < 2; ++step) {
    const Vec<T> e = negMulAdd(a, y * y, Vec<T>(T(1)));
    y = mulAdd(y * Vec<T>(T(0.5)), e, y);
  }
  return y;
}

// ---- The pass: pmb_stencil_pass_vector.cpp's stencilPassLanes with xsimd batches.

template <class T>
inline void stencilPassLanes(const StencilInput<T>& in, const StencilRun& run,
                             StencilOutput<T>& out) {
  constexpr unsigned W = kStencilLanes<T>;
  using V = Vec<T>;
  using M = Mask<T>;
  using Word = StencilMask<T>;
  constexpr unsigned N = V::size;
  static_assert(W % N == 0, "a lane group is a whole number of batches");
  const V zero(T(0)), infinity(static_cast<T>(__builtin_inf()));
  const V nearZero(in.nearZero);
  const V srStiffness(in.srStiffness);
  const V halfSrStiffness(T(0.5) * in.srStiffness);
  V elastic = zero, repulsion = zero;
  const StencilTask* tasks = in.tasks + run.firstTask;
  // Local copies, as in the Highway pass: the stores may alias anything for the compiler.
  const T* const px = in.x;
  const T* const py = in.y;
  const T* const pz = in.z;
  const T* const ps0 = in.s0;
  const ClassConstants<T>* const classes = in.classes;
  T* const fxOut = out.fx;
  T* const fyOut = out.fy;
  T* const fzOut = out.fz;
  T* const sMinOut = out.sMin;
  const std::uint32_t base = out.base;
  Word* const brokenFlags = out.broken;
  StencilBreak* const breakList = out.breaks;
  std::uint32_t breakCount = out.breakCount;
  const bool shortRange = in.shortRange;
  for (unsigned g = 0; g < run.length; g += W) {
    Word* const groupFlags = brokenFlags + (g / W) * run.taskCount;
    for (unsigned c = 0; c < W && g + c < run.length; c += N) {
      const unsigned p0 = g + c;
      const std::uint32_t i0 = run.start + p0;
      const unsigned valid = run.length - p0 < N ? run.length - p0 : N;
      std::uint64_t mineBits = lowBits(valid);
      if (in.rowActive) mineBits &= ~zeroByteBits(in.rowActive + i0, valid);
      if (!mineBits) continue;
      const M mine = maskFromBits<T>(mineBits);
      const V xi = maskedLoad(mine, px + i0), yi = maskedLoad(mine, py + i0);
      const V zi = maskedLoad(mine, pz + i0), s0i = maskedLoad(mine, ps0 + i0);
      V fx = zero, fy = zero, fz = zero, sMin = infinity;
      for (unsigned t = 0; t < run.taskCount; ++t) {
        const StencilTask& task = tasks[t];
        if (task.end <= p0 || task.begin >= p0 + N) continue;
        const unsigned lo = task.begin > p0 ? task.begin - p0 : 0;
        const unsigned hi = task.end - p0 < N ? task.end - p0 : N;
        const std::uint64_t laneBits = mineBits & lowBits(hi) & ~lowBits(lo);
        if (!laneBits) continue;
        const M m = maskFromBits<T>(laneBits);
        const std::uint64_t brokenBits = (groupFlags[t] >> c) & lowBits(N);
        const M intact = maskFromBits<T>(laneBits & ~brokenBits);
        const std::uint32_t j0 = i0 + static_cast<std::uint32_t>(task.delta);
        const V xj = maskedLoad(m, px + j0), yj = maskedLoad(m, py + j0);
        const V zj = maskedLoad(m, pz + j0), s0j = maskedLoad(m, ps0 + j0);
        const ClassConstants<T>& bondClass = classes[task.lengthClass];
        const V dx = xj - xi, dy = yj - yi, dz = zj - zi;
        const V r2 = mulAdd(dx, dx, mulAdd(dy, dy, dz * dz));
        const M apart = m & (zero < r2);
        const V rInverse = inverseSqrt(r2);
        const V r = xsimd::select(apart, r2 * rInverse, zero);
        V dr = r - V(bondClass.r0);
        dr = xsimd::select(m & (nearZero <= xsimd::abs(dr)), dr, zero);
        const V s = dr * V(bondClass.inverse);
        V scale = xsimd::select(intact, V(bondClass.cbv2) * s, zero);
        elastic = elastic + xsimd::select(intact, V(bondClass.energy) * (s * s), zero);
        const V sBond = xsimd::select(intact, s, infinity);
        sMin = xsimd::min(sMin, sBond);
        const M breaks = intact & ((s0i < s) | (s0j < s));
        if (shortRange) {
          const V gap = V(bondClass.contact) - r;
          const M touching = m & (zero < gap);
          if (xsimd::any(touching)) {
            scale = xsimd::select(touching, negMulAdd(srStiffness, gap, scale), scale);
            repulsion = repulsion + xsimd::select(touching, halfSrStiffness * (gap * gap), zero);
          }
        }
        const V q = xsimd::select(apart, scale * rInverse, zero);
        const V gx = q * dx, gy = q * dy, gz = q * dz;
        fx = fx + gx;
        fy = fy + gy;
        fz = fz + gz;
        const std::uint32_t jj = j0 - base;
        maskedStore(maskedLoad(m, fxOut + jj) - gx, m, fxOut + jj);
        maskedStore(maskedLoad(m, fyOut + jj) - gy, m, fyOut + jj);
        maskedStore(maskedLoad(m, fzOut + jj) - gz, m, fzOut + jj);
        maskedStore(xsimd::min(maskedLoad(m, sMinOut + jj), sBond), m, sMinOut + jj);
        if (xsimd::any(breaks)) {
          const auto lanes = static_cast<Word>(bitsFromMask<T>(breaks) << c);
          groupFlags[t] = static_cast<Word>(groupFlags[t] | lanes);
          breakList[breakCount++] = {static_cast<std::uint32_t>(&groupFlags[t] - brokenFlags),
                                     lanes};
        }
      }
      const std::uint32_t ii = i0 - base;
      maskedStore(maskedLoad(mine, fxOut + ii) + fx, mine, fxOut + ii);
      maskedStore(maskedLoad(mine, fyOut + ii) + fy, mine, fyOut + ii);
      maskedStore(maskedLoad(mine, fzOut + ii) + fz, mine, fzOut + ii);
      maskedStore(xsimd::min(maskedLoad(mine, sMinOut + ii), sMin), mine, sMinOut + ii);
    }
  }
  out.elastic += xsimd::hadd(elastic);
  out.repulsion += xsimd::hadd(repulsion);
  out.breakCount = breakCount;
}

}  // namespace

void PROPICE_XSIMD_ENTRY(const StencilInput<double>& in, const StencilRun& run,
                         StencilOutput<double>& out) {
  stencilPassLanes(in, run, out);
}
void PROPICE_XSIMD_ENTRY(const StencilInput<float>& in, const StencilRun& run,
                         StencilOutput<float>& out) {
  stencilPassLanes(in, run, out);
}

}  // namespace propice::bench
