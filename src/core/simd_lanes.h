// SIMD lane type for the CPU: an xsimd batch of floats with the lane primitives of lanes.h, so
// kernel templates instantiate on packets of 16 (AVX-512), 8 (AVX2) or 4 (SSE) pixels. Included by
// lanes.h (which adds the transcendental functions); include lanes.h rather than this file.
#pragma once

#include <xsimd/xsimd.hpp>

namespace rm {

using PackArch = xsimd::default_arch;
using FloatPack = xsimd::batch<float, PackArch>;
using MaskPack = xsimd::batch_bool<float, PackArch>;
using IntPack = xsimd::batch<int32_t, PackArch>;
inline constexpr int kPackWidth = static_cast<int>(FloatPack::size);

inline FloatPack select(const MaskPack& m, const FloatPack& a, const FloatPack& b) {
  return xsimd::select(m, a, b);
}
inline bool any(const MaskPack& m) { return xsimd::any(m); }
inline bool all(const MaskPack& m) { return xsimd::all(m); }
inline bool none(const MaskPack& m) { return !xsimd::any(m); }
inline int countActive(const MaskPack& m) {
  return static_cast<int>(xsimd::hadd(xsimd::select(m, FloatPack(1.0f), FloatPack(0.0f))));
}

inline FloatPack sqrt(const FloatPack& x) { return xsimd::sqrt(x); }
inline FloatPack abs(const FloatPack& x) { return xsimd::abs(x); }
inline FloatPack min(const FloatPack& a, const FloatPack& b) { return xsimd::min(a, b); }
inline FloatPack max(const FloatPack& a, const FloatPack& b) { return xsimd::max(a, b); }
inline FloatPack clamp(const FloatPack& x, const FloatPack& lo, const FloatPack& hi) {
  return xsimd::min(xsimd::max(x, lo), hi);
}
inline FloatPack floor(const FloatPack& x) { return xsimd::floor(x); }
inline FloatPack round(const FloatPack& x) { return xsimd::floor(x + FloatPack(0.5f)); }
// Fused where the target has FMA, like the scalar fma() in lanes.h (xsimd 8.1's fma on AVX-512 is
// an unfused a * b + c, so that case is written out).
inline FloatPack fma(const FloatPack& a, const FloatPack& b, const FloatPack& c) {
#if XSIMD_WITH_AVX512F
  return _mm512_fmadd_ps(a, b, c);
#elif defined(__FMA__)
  static_assert(XSIMD_WITH_FMA3_AVX || XSIMD_WITH_FMA3_SSE, "expected xsimd's fused fma");
  return xsimd::fma(a, b, c);
#else
  return a * b + c;
#endif
}
inline FloatPack fnma(const FloatPack& a, const FloatPack& b, const FloatPack& c) {
#if XSIMD_WITH_AVX512F
  return _mm512_fnmadd_ps(a, b, c);
#elif defined(__FMA__)
  return xsimd::fnma(a, b, c);
#else
  return c - a * b;
#endif
}
inline FloatPack fms(const FloatPack& a, const FloatPack& b, const FloatPack& c) {
#if XSIMD_WITH_AVX512F
  return _mm512_fmsub_ps(a, b, c);
#elif defined(__FMA__)
  return xsimd::fms(a, b, c);
#else
  return a * b - c;
#endif
}
inline FloatPack mix(const FloatPack& a, const FloatPack& b, const FloatPack& t) {
  return a + (b - a) * t;
}
inline MaskPack isFinite(const FloatPack& x) { return (x - x) == FloatPack(0.0f); }
inline FloatPack gather(const float* base, const FloatPack& row, const FloatPack& col, int stride) {
  alignas(64) float r[kPackWidth], c[kPackWidth], out[kPackWidth];
  row.store_aligned(r);
  col.store_aligned(c);
  for (int i = 0; i < kPackWidth; ++i)
    out[i] =
        base[static_cast<size_t>(r[i]) * static_cast<size_t>(stride) + static_cast<size_t>(c[i])];
  return FloatPack::load_aligned(out);
}

// As the scalar splitMantissa and exp2i in lanes.h, per lane.
inline FloatPack splitMantissa(const FloatPack& x, FloatPack& e) {
  const IntPack b = xsimd::bitwise_cast<IntPack>(x);
  e = xsimd::to_float((b >> 23) & IntPack(0xff)) - FloatPack(126.0f);
  return xsimd::bitwise_cast<FloatPack>((b & IntPack(static_cast<int32_t>(0x807fffffu))) |
                                        IntPack(0x3f000000));
}
inline FloatPack exp2i(const FloatPack& n) {
  return xsimd::bitwise_cast<FloatPack>((xsimd::to_int(n) + IntPack(127)) << 23);
}

}  // namespace rm
