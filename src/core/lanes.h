// Lane abstraction: the operations kernel code may use on its number type, so that one source
// serves scalar floats (the reference, CUDA threads) and SIMD packets (simd_lanes.h, twin_lanes.h).
// A lane type provides the primitives below (arithmetic and comparisons as operators, masks with
// & | !; fma, fnma and fms fused exactly where the others are); the transcendental functions are
// written once on top of them (math.h), so every lane type computes the same bits.
#pragma once

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__CUDACC__)
#define RM_HD __host__ __device__
#define RM_INLINE __forceinline__
#define RM_NOINLINE __noinline__
#else
#define RM_HD
// For hot kernel functions the compiler would otherwise leave as calls (with packet arguments
// passed through memory).
#define RM_INLINE [[gnu::always_inline]] inline
// For large dispatchers called from many places: one copy of their code, not one per call site.
#define RM_NOINLINE [[gnu::noinline]]
#endif

namespace rm {

// Scalar lane: a mask is a bool. SIMD lane types add overloads of the same names.
RM_HD inline float select(bool m, float a, float b) { return m ? a : b; }
RM_HD inline bool any(bool m) { return m; }
RM_HD inline bool all(bool m) { return m; }
RM_HD inline bool none(bool m) { return !m; }
// Number of active lanes, for evaluation counters.
RM_HD inline int countActive(bool m) { return m ? 1 : 0; }

RM_HD inline float sqrt(float x) { return ::sqrtf(x); }
RM_HD inline float abs(float x) { return ::fabsf(x); }
// As the SIMD min/max instructions compute them (and inlined, unlike fminf/fmaxf calls).
RM_HD inline float min(float a, float b) { return a < b ? a : b; }
RM_HD inline float max(float a, float b) { return a > b ? a : b; }
RM_HD inline float clamp(float x, float lo, float hi) { return min(max(x, lo), hi); }
RM_HD inline float floor(float x) { return ::floorf(x); }
RM_HD inline float round(float x) { return ::floorf(x + 0.5f); }
// Fused where the target has FMA (as the packets' xsimd::fma is); a * b + c otherwise, as xsimd
// emulates it there. The build turns off implicit contraction, so this is the only fused op.
RM_HD inline float fma(float a, float b, float c) {
#if defined(__CUDA_ARCH__)
  return ::fmaf(a, b, c);
#elif defined(__FMA__)
  return __builtin_fmaf(a, b, c);
#else
  return a * b + c;
#endif
}
// c - a * b and a * b - c, fused like fma (single instructions where fused).
RM_HD inline float fnma(float a, float b, float c) {
#if defined(__CUDA_ARCH__)
  return ::fmaf(-a, b, c);
#elif defined(__FMA__)
  return __builtin_fmaf(-a, b, c);
#else
  return c - a * b;
#endif
}
RM_HD inline float fms(float a, float b, float c) {
#if defined(__CUDA_ARCH__)
  return ::fmaf(a, b, -c);
#elif defined(__FMA__)
  return __builtin_fmaf(a, b, -c);
#else
  return a * b - c;
#endif
}
RM_HD inline float mix(float a, float b, float t) { return a + (b - a) * t; }
// A table lookup per lane: base[row * stride + col], row and col holding whole numbers >= 0.
RM_HD inline float gather(const float* base, float row, float col, int stride) {
  return base[static_cast<size_t>(row) * static_cast<size_t>(stride) + static_cast<size_t>(col)];
}
RM_HD inline bool isFinite(float x) { return x - x == 0.0f; }

RM_HD inline uint32_t floatBits(float x) {
  uint32_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}
RM_HD inline float bitsFloat(uint32_t u) {
  float x;
  memcpy(&x, &u, sizeof x);
  return x;
}
// For positive normal x: the mantissa m in [0.5, 1) and exponent e with x = m 2^e (exact).
RM_HD inline float splitMantissa(float x, float& e) {
  const uint32_t b = floatBits(x);
  e = static_cast<float>(static_cast<int>((b >> 23) & 0xffu)) - 126.0f;
  return bitsFloat((b & 0x807fffffu) | 0x3f000000u);
}
// 2^n for integer-valued n in [-126, 127] (exact).
RM_HD inline float exp2i(float n) {
  return bitsFloat(static_cast<uint32_t>(static_cast<int>(n) + 127) << 23);
}

template <class F>
using MaskOf = decltype(F{} < F{});

}  // namespace rm

// The CPU's SIMD packet primitives. They must be declared before the templates that use them
// (math.h, the kernels): unqualified calls on xsimd types do not find rm:: functions by
// argument-dependent lookup.
#if !defined(__CUDACC__)
#include "core/simd_lanes.h"
#endif

#include "core/math.h"

namespace rm {

// The transcendental functions of the scalar and packet lane types: the one implementation.
#define RM_LANE_MATH(F, Arg)                                       \
  RM_HD inline F sin(Arg x) { return math::sin(x); }               \
  RM_HD inline F cos(Arg x) { return math::cos(x); }               \
  RM_HD inline F acos(Arg x) { return math::acos(x); }             \
  RM_HD inline F atan2(Arg y, Arg x) { return math::atan2(y, x); } \
  RM_HD inline F pow(Arg x, Arg y) { return math::pow(x, y); }     \
  RM_HD inline F log(Arg x) { return math::log(x); }               \
  RM_HD inline F exp(Arg x) { return math::exp(x); }
RM_LANE_MATH(float, float)
#if !defined(__CUDACC__)
RM_LANE_MATH(FloatPack, const FloatPack&)
#endif

}  // namespace rm
