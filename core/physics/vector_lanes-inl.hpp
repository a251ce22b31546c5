// Lane helpers shared by the Highway bond passes (pmb_row_pass_vector.cpp,
// pmb_stencil_pass_vector.cpp), compiled once per target with them. Highway's per-target
// include guard instead of #pragma once: foreach_target.h includes each pass once per
// target, and this header must come with it every time.
#if defined(PROPICE_PHYSICS_VECTOR_LANES_INL_HPP_) == defined(HWY_TARGET_TOGGLE)
#ifdef PROPICE_PHYSICS_VECTOR_LANES_INL_HPP_
#undef PROPICE_PHYSICS_VECTOR_LANES_INL_HPP_
#else
#define PROPICE_PHYSICS_VECTOR_LANES_INL_HPP_
#endif

#include <hwy/highway.h>

#include <cstdint>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace propice {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Bits 0 .. n-1 set (n <= 64).
HWY_INLINE std::uint64_t lowBits(unsigned n) {
  return n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
}

// The mask whose lane l is bit l of `bits` (lanes of d <= 64).
template <class D>
HWY_INLINE hn::Mask<D> maskFromBits(D d, std::uint64_t bits) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  // AVX-512 masks are bit words already (k registers): no trip through memory.
  (void)d;
  hn::Mask<D> m;
  m.raw = static_cast<decltype(m.raw)>(bits);
  return m;
#endif
  std::uint8_t bytes[8];
  std::memcpy(bytes, &bits, sizeof bytes);  // little-endian: lane l is bit l % 8 of byte l / 8
  return hn::LoadMaskBits(d, bytes);
}

// Bit l set where lane l of m is.
template <class D>
HWY_INLINE std::uint64_t bitsFromMask(D d, hn::Mask<D> m) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  return static_cast<std::uint64_t>(m.raw) & lowBits(static_cast<unsigned>(hn::Lanes(d)));
#endif
  std::uint8_t bytes[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  hn::StoreMaskBits(d, m, bytes);
  std::uint64_t bits = 0;
  std::memcpy(&bits, bytes, sizeof bits);
  return bits;
}

// Bit l set where p[l] == 0, for l < n (reads only those n bytes).
HWY_INLINE std::uint64_t zeroByteBits(const std::uint8_t* p, unsigned n) {
  std::uint64_t bits = 0;
  for (unsigned l = 0; l < n; ++l) bits |= std::uint64_t{p[l] == 0} << l;
  return bits;
}

// 1 / sqrt(a) in the precision of T, from the CPU's estimate and Newton steps (each three
// FMAs), which cost less than a square root and a division: those share one slow unit. The
// estimate is 12 bits on SSE4 and AVX2, 14 on AVX-512, 8 on NEON and SVE; each step doubles
// the bits. Double has no estimate of its own in Highway 1.0: AVX-512's 14-bit one is used
// where there is one, else a square root and a division.
template <class D>
HWY_INLINE hn::Vec<D> newtonInverseSqrt(D d, hn::Vec<D> a, hn::Vec<D> y, int steps) {
  using T = hn::TFromD<D>;
  const auto half = hn::Set(d, T(0.5)), one = hn::Set(d, T(1));
  for (int step = 0; step < steps; ++step) {
    const auto e = hn::NegMulAdd(a, hn::Mul(y, y), one);
    y = hn::MulAdd(hn::Mul(y, half), e, y);
  }
  return y;
}

template <class D>
HWY_INLINE hn::Vec<D> inverseSqrt(D d, hn::Vec<D> a) {
  using T = hn::TFromD<D>;
#if HWY_ARCH_X86
  constexpr int kFloatSteps = 1;  // 12 or 14 bits to float's 24
#else
  constexpr int kFloatSteps = 2;  // 8 bits
#endif
  if constexpr (sizeof(T) == 4) {
    return newtonInverseSqrt(d, a, hn::ApproximateReciprocalSqrt(a), kFloatSteps);
  } else {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if constexpr (hn::MaxLanes(d) == 8) {
      return newtonInverseSqrt(d, a, hn::Vec<D>{_mm512_rsqrt14_pd(a.raw)}, 2);  // 14 -> 56 bits
    }
#endif
    // Measured on AVX2 (Zen 5): float's estimate, converted, and three steps cost 1.25x a
    // square root and a division.
    return hn::Div(hn::Set(d, T(1)), hn::Sqrt(a));
  }
}

// The lanes of p where m is set, zero elsewhere, from any address. AVX2 and AVX-512 load
// only those lanes; SSE4's and NEON's MaskedLoad (Highway 1.0) is an aligned whole load, so
// there, and on SVE alike (its vectors are capped at a lane group, 16 lanes at most), the
// whole vector is loaded unaligned and masked after: the buffers have guard elements for the
// lanes that lie outside them (pmb_stencil_pass.hpp, kStencilGuard).
template <class D>
HWY_INLINE hn::Vec<D> maskedLoad(hn::Mask<D> m, D d, const hn::TFromD<D>* p) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
  return hn::MaskedLoad(m, d, p);
#else
  return hn::IfThenElseZero(m, hn::LoadU(d, p));
#endif
}

template <class D>
HWY_INLINE hn::TFromD<D> sumOfLanes(D d, hn::Vec<D> v) {
  return hn::GetLane(hn::SumOfLanes(d, v));
}
template <class D>
HWY_INLINE hn::TFromD<D> minOfLanes(D d, hn::Vec<D> v) {
  return hn::GetLane(hn::MinOfLanes(d, v));
}
// a + b where m, else a.
template <class V, class M>
HWY_INLINE V addWhere(M m, V a, V b) {
  return hn::Add(a, hn::IfThenElseZero(m, b));
}

}  // namespace HWY_NAMESPACE
}  // namespace propice
HWY_AFTER_NAMESPACE();

#endif
