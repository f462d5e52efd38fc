// A counting lane type, for measurement only (tests/flop_count_test.cpp, bench/de_bench.cpp): a
// scalar float whose every operation increments a thread-local counter. Instantiating a kernel
// template on it counts the floating-point operations one lane executes, by the convention of
// docs/PERFORMANCE.md: add, sub, mul, div, sqrt, min and max are 1 flop, an FMA (fma, fnma, fms)
// is 2; compares, selects, abs, floor, negation and the exact bit operations (splitMantissa,
// exp2i) are counted apart, as non-flops. Each operation computes what the float lane type of
// lanes.h computes, so a kernel gives the same bits on both (tests/flop_count_test.cpp checks it).
//
// What it counts is the source's arithmetic, lane by lane, as the scalar reference runs it: a lane
// that has finished (escaped, or beyond a bound) counts nothing more, so over a set of points the
// sum is the useful work, whatever lanes a packet wastes after divergence. The compiler may merge
// some of it (common subexpressions, e.g. sin and cos of one argument share their reduction).
#pragma once

#include <stdint.h>

#include "core/lanes.h"

namespace rm {

struct FlopCounts {
  // Flops.
  uint64_t add = 0, sub = 0, mul = 0, div = 0, sqrt = 0, fma = 0, min = 0, max = 0;
  // Not flops.
  uint64_t cmp = 0, select = 0, abs = 0, floor = 0, neg = 0, bits = 0;

  uint64_t flops() const { return add + sub + mul + div + sqrt + min + max + 2 * fma; }
  uint64_t others() const { return cmp + select + abs + floor + neg + bits; }
  // Each count plus sign times o's (sign 1 or -1; the counts wrap as unsigned numbers do).
  FlopCounts& accumulate(const FlopCounts& o, uint64_t sign) {
    add += sign * o.add, sub += sign * o.sub, mul += sign * o.mul, div += sign * o.div;
    sqrt += sign * o.sqrt, fma += sign * o.fma, min += sign * o.min, max += sign * o.max;
    cmp += sign * o.cmp, select += sign * o.select, abs += sign * o.abs;
    floor += sign * o.floor, neg += sign * o.neg, bits += sign * o.bits;
    return *this;
  }
  FlopCounts& operator+=(const FlopCounts& o) { return accumulate(o, 1); }
  FlopCounts& operator-=(const FlopCounts& o) { return accumulate(o, ~uint64_t{0}); }
  FlopCounts operator-(const FlopCounts& o) const { return FlopCounts(*this) -= o; }
};

// This thread's counts since it started (take differences around the code measured).
inline thread_local FlopCounts flopCounts;

// The counting lane: a float with counted operators. Its mask is a bool, as the float lane's.
struct CountedFloat {
  float v;
  CountedFloat() = default;
  CountedFloat(float x) : v(x) {}  // NOLINT: broadcast, like the other lane types

  friend CountedFloat operator+(CountedFloat a, CountedFloat b) {
    ++flopCounts.add;
    return a.v + b.v;
  }
  friend CountedFloat operator-(CountedFloat a, CountedFloat b) {
    ++flopCounts.sub;
    return a.v - b.v;
  }
  friend CountedFloat operator*(CountedFloat a, CountedFloat b) {
    ++flopCounts.mul;
    return a.v * b.v;
  }
  friend CountedFloat operator/(CountedFloat a, CountedFloat b) {
    ++flopCounts.div;
    return a.v / b.v;
  }
  CountedFloat operator-() const {
    ++flopCounts.neg;
    return -v;
  }
  CountedFloat& operator+=(CountedFloat o) { return *this = *this + o; }
  CountedFloat& operator-=(CountedFloat o) { return *this = *this - o; }
  CountedFloat& operator*=(CountedFloat o) { return *this = *this * o; }
  CountedFloat& operator/=(CountedFloat o) { return *this = *this / o; }

#define RM_COUNTED_COMPARE(op)                              \
  friend bool operator op(CountedFloat a, CountedFloat b) { \
    ++flopCounts.cmp;                                       \
    return a.v op b.v;                                      \
  }
  RM_COUNTED_COMPARE(<)
  RM_COUNTED_COMPARE(<=)
  RM_COUNTED_COMPARE(>)
  RM_COUNTED_COMPARE(>=)
  RM_COUNTED_COMPARE(==)
  RM_COUNTED_COMPARE(!=)
#undef RM_COUNTED_COMPARE
};

inline CountedFloat select(bool m, CountedFloat a, CountedFloat b) {
  ++flopCounts.select;
  return m ? a : b;
}
inline CountedFloat sqrt(CountedFloat x) {
  ++flopCounts.sqrt;
  return rm::sqrt(x.v);
}
inline CountedFloat abs(CountedFloat x) {
  ++flopCounts.abs;
  return rm::abs(x.v);
}
inline CountedFloat min(CountedFloat a, CountedFloat b) {
  ++flopCounts.min;
  return rm::min(a.v, b.v);
}
inline CountedFloat max(CountedFloat a, CountedFloat b) {
  ++flopCounts.max;
  return rm::max(a.v, b.v);
}
inline CountedFloat clamp(CountedFloat x, CountedFloat lo, CountedFloat hi) {
  return min(max(x, lo), hi);
}
inline CountedFloat floor(CountedFloat x) {
  ++flopCounts.floor;
  return rm::floor(x.v);
}
inline CountedFloat round(CountedFloat x) { return floor(x + CountedFloat(0.5f)); }
inline CountedFloat fma(CountedFloat a, CountedFloat b, CountedFloat c) {
  ++flopCounts.fma;
  return rm::fma(a.v, b.v, c.v);
}
inline CountedFloat fnma(CountedFloat a, CountedFloat b, CountedFloat c) {
  ++flopCounts.fma;
  return rm::fnma(a.v, b.v, c.v);
}
inline CountedFloat fms(CountedFloat a, CountedFloat b, CountedFloat c) {
  ++flopCounts.fma;
  return rm::fms(a.v, b.v, c.v);
}
inline CountedFloat mix(CountedFloat a, CountedFloat b, CountedFloat t) { return a + (b - a) * t; }
inline CountedFloat gather(const float* base, CountedFloat row, CountedFloat col, int stride) {
  return rm::gather(base, row.v, col.v, stride);
}
inline bool isFinite(CountedFloat x) { return x - x == CountedFloat(0.0f); }
inline CountedFloat splitMantissa(CountedFloat x, CountedFloat& e) {
  ++flopCounts.bits;
  float ef;
  const float m = rm::splitMantissa(x.v, ef);
  e = ef;
  return m;
}
inline CountedFloat exp2i(CountedFloat n) {
  ++flopCounts.bits;
  return rm::exp2i(n.v);
}

RM_LANE_MATH(CountedFloat, const CountedFloat&)

}  // namespace rm
