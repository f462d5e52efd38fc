// Two SIMD packets as one lane type (2 x FloatPack lanes). Every operation is applied to both
// halves, so each step of a kernel carries two independent dependency chains: the estimators'
// iteration loops are latency-bound on one packet (docs/PERFORMANCE.md), and the second chain fills
// the pipeline's idle slots.
#pragma once

#include "core/lanes.h"

namespace rm {

// Always inlined: in the large kernel functions GCC otherwise leaves some of these as calls.
#define RM_TWIN_INLINE [[gnu::always_inline]] inline

struct TwinMask {
  MaskPack a, b;
  [[gnu::always_inline]] TwinMask operator&(const TwinMask& o) const {
    return {a && o.a, b && o.b};
  }
  [[gnu::always_inline]] TwinMask operator|(const TwinMask& o) const {
    return {a || o.a, b || o.b};
  }
  [[gnu::always_inline]] TwinMask operator!() const { return {!a, !b}; }
  [[gnu::always_inline]] TwinMask operator==(const TwinMask& o) const {
    return {a == o.a, b == o.b};
  }
  [[gnu::always_inline]] TwinMask operator!=(const TwinMask& o) const {
    return {a != o.a, b != o.b};
  }
};

struct TwinPack {
  FloatPack a, b;
  TwinPack() = default;
  TwinPack(float s) : a(s), b(s) {}  // NOLINT: broadcast, like FloatPack
  TwinPack(const FloatPack& x, const FloatPack& y) : a(x), b(y) {}
  static TwinPack load(const float* p) {
    return {FloatPack::load_aligned(p), FloatPack::load_aligned(p + kPackWidth)};
  }
  void store(float* p) const {
    a.store_aligned(p);
    b.store_aligned(p + kPackWidth);
  }
  [[gnu::always_inline]] TwinPack operator+(const TwinPack& o) const { return {a + o.a, b + o.b}; }
  [[gnu::always_inline]] TwinPack operator-(const TwinPack& o) const { return {a - o.a, b - o.b}; }
  [[gnu::always_inline]] TwinPack operator*(const TwinPack& o) const { return {a * o.a, b * o.b}; }
  [[gnu::always_inline]] TwinPack operator/(const TwinPack& o) const { return {a / o.a, b / o.b}; }
  [[gnu::always_inline]] TwinPack operator-() const { return {-a, -b}; }
  [[gnu::always_inline]] TwinPack& operator+=(const TwinPack& o) { return *this = *this + o; }
  [[gnu::always_inline]] TwinPack& operator-=(const TwinPack& o) { return *this = *this - o; }
  [[gnu::always_inline]] TwinPack& operator*=(const TwinPack& o) { return *this = *this * o; }
  [[gnu::always_inline]] TwinMask operator<(const TwinPack& o) const { return {a < o.a, b < o.b}; }
  [[gnu::always_inline]] TwinMask operator<=(const TwinPack& o) const {
    return {a <= o.a, b <= o.b};
  }
  [[gnu::always_inline]] TwinMask operator>(const TwinPack& o) const { return {a > o.a, b > o.b}; }
  [[gnu::always_inline]] TwinMask operator>=(const TwinPack& o) const {
    return {a >= o.a, b >= o.b};
  }
  [[gnu::always_inline]] TwinMask operator==(const TwinPack& o) const {
    return {a == o.a, b == o.b};
  }
  [[gnu::always_inline]] TwinMask operator!=(const TwinPack& o) const {
    return {a != o.a, b != o.b};
  }
};

inline constexpr int kTwinWidth = 2 * kPackWidth;

inline TwinPack gather(const float* base, const TwinPack& row, const TwinPack& col, int stride) {
  return {gather(base, row.a, col.a, stride), gather(base, row.b, col.b, stride)};
}

RM_TWIN_INLINE TwinPack select(const TwinMask& m, const TwinPack& x, const TwinPack& y) {
  return {select(m.a, x.a, y.a), select(m.b, x.b, y.b)};
}
RM_TWIN_INLINE bool any(const TwinMask& m) { return any(m.a || m.b); }
RM_TWIN_INLINE bool all(const TwinMask& m) { return all(m.a && m.b); }
RM_TWIN_INLINE bool none(const TwinMask& m) { return !any(m); }
RM_TWIN_INLINE int countActive(const TwinMask& m) { return countActive(m.a) + countActive(m.b); }

#define RM_TWIN_UNARY(fn) \
  RM_TWIN_INLINE TwinPack fn(const TwinPack& x) { return {fn(x.a), fn(x.b)}; }
#define RM_TWIN_BINARY(fn)                                           \
  RM_TWIN_INLINE TwinPack fn(const TwinPack& x, const TwinPack& y) { \
    return {fn(x.a, y.a), fn(x.b, y.b)};                             \
  }
RM_TWIN_UNARY(sqrt)
RM_TWIN_UNARY(abs)
RM_TWIN_UNARY(floor)
RM_TWIN_UNARY(round)
RM_TWIN_BINARY(min)
RM_TWIN_BINARY(max)
#undef RM_TWIN_UNARY
#undef RM_TWIN_BINARY

RM_TWIN_INLINE TwinPack clamp(const TwinPack& x, const TwinPack& lo, const TwinPack& hi) {
  return {clamp(x.a, lo.a, hi.a), clamp(x.b, lo.b, hi.b)};
}
RM_TWIN_INLINE TwinPack fma(const TwinPack& x, const TwinPack& y, const TwinPack& z) {
  return {fma(x.a, y.a, z.a), fma(x.b, y.b, z.b)};
}
RM_TWIN_INLINE TwinPack fnma(const TwinPack& x, const TwinPack& y, const TwinPack& z) {
  return {fnma(x.a, y.a, z.a), fnma(x.b, y.b, z.b)};
}
RM_TWIN_INLINE TwinPack fms(const TwinPack& x, const TwinPack& y, const TwinPack& z) {
  return {fms(x.a, y.a, z.a), fms(x.b, y.b, z.b)};
}
RM_TWIN_INLINE TwinPack mix(const TwinPack& x, const TwinPack& y, const TwinPack& t) {
  return {mix(x.a, y.a, t.a), mix(x.b, y.b, t.b)};
}
RM_TWIN_INLINE TwinMask isFinite(const TwinPack& x) { return {isFinite(x.a), isFinite(x.b)}; }
RM_TWIN_INLINE TwinPack splitMantissa(const TwinPack& x, TwinPack& e) {
  return {splitMantissa(x.a, e.a), splitMantissa(x.b, e.b)};
}
RM_TWIN_INLINE TwinPack exp2i(const TwinPack& n) { return {exp2i(n.a), exp2i(n.b)}; }

// The transcendental functions (math.h) on both halves at once: two independent chains.
RM_LANE_MATH(TwinPack, const TwinPack&)

}  // namespace rm
