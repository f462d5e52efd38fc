// Sample patterns and pixel filters for the per-sample pipeline (render/sample.h), scalar code
// run once per sample on every backend.
//
// Low discrepancy: the first two dimensions of the Sobol sequence with Owen scrambling, in the
// hash-based form of Brent Burley, "Practical Hash-based Owen Scrambling" (JCGT 9(4), 2020): a
// pixel's samples are points 0..n-1 of a (0, 2)-sequence whose index is shuffled and whose two
// coordinates are scrambled by nested uniform permutations seeded from (seed, pixel, pattern), so
// every pixel has its own, decorrelated pattern, keyed by the pixel alone (any thread count,
// order or backend gives the same samples), and any power-of-two count of samples is stratified
// over the pixel in every elementary interval (4 x 4, 2 x 8, 16 x 1, ... for 16). The 2D patterns
// of the pixel, the lens and the shutter each get their own seeds (Burley's "padding").
//
// Pixel filters by importance sampling (as PBRT-v4): a sample's offset from the pixel centre is
// drawn from the filter itself, separably in x and y, and every sample weighs 1, so a pixel still
// holds only its own samples (no splatting into neighbours, which tiles, tasks and cluster ranks
// rely on). Box (offsets uniform in the pixel, the filter of earlier versions), Gaussian
// (truncated at the radius, sigma = radius / 3) and Blackman-Harris (4 terms, zero at the radius).
#pragma once

#include <math.h>
#include <stdint.h>

#include "core/lanes.h"
#include "core/random.h"

namespace rm {

enum class Sampler : int32_t { Random = 0, Sobol = 1 };
enum class PixelFilter : int32_t { Box = 0, Gaussian = 1, BlackmanHarris = 2 };

namespace sampling {

RM_HD inline uint32_t reverseBits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Sobol's first dimension (the van der Corput sequence in base 2) and second (the primitive
// polynomial x + 1: direction numbers v_k = v_{k-1} ^ (v_{k-1} >> 1) from v_0 = 2^31), as
// 32-bit fractions.
// Bit-reversed, v_k is (1 + x)^k over GF(2): bit j of reverseBits(sobol1(i)) is the XOR of the
// bits i_k with C(k, j) odd, that is (Lucas) with j's bits a subset of k's. That sum over
// supersets takes five shift-and-XOR steps, one for each bit of the bit position, in place of a
// loop over the 32 bits of i (the same values: tests/sampling_test.cpp).
RM_HD inline uint32_t sobol1Reversed(uint32_t i) {
  i ^= (i >> 1) & 0x55555555u;
  i ^= (i >> 2) & 0x33333333u;
  i ^= (i >> 4) & 0x0f0f0f0fu;
  i ^= (i >> 8) & 0x00ff00ffu;
  i ^= (i >> 16) & 0x0000ffffu;
  return i;
}
RM_HD inline uint32_t sobol0(uint32_t i) { return reverseBits(i); }
RM_HD inline uint32_t sobol1(uint32_t i) { return reverseBits(sobol1Reversed(i)); }

// Laine and Karras's hash, a permutation of 32-bit integers in which each bit depends only on the
// bits below it; between two bit reversals it is a nested uniform (Owen) scramble.
RM_HD inline uint32_t laineKarras(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}
RM_HD inline uint32_t owenScramble(uint32_t x, uint32_t seed) {
  return reverseBits(laineKarras(reverseBits(x), seed));
}

RM_HD inline float toUnit(uint32_t x) {
  return static_cast<float>(x >> 8) * (1.0f / 16777216.0f);  // [0, 1), 24 bits
}

// Sample i of the 2D pattern `pattern` of a pixel keyed by `key`, in [0, 1)^2.
// (owenScramble(sobol0(index)) and owenScramble(sobol1(index)) written with the bit reversals
// that cancel left out: the same values.)
RM_HD inline void sobol2(uint32_t key, uint32_t pattern, uint32_t i, float& u, float& v) {
  const uint32_t s = hash32(key ^ hash32(pattern + 0x3c6ef372u));
  const uint32_t index = owenScramble(i, hash32(s ^ 0xa511e9b3u));
  u = toUnit(reverseBits(laineKarras(index, hash32(s ^ 0x63d83595u))));
  v = toUnit(reverseBits(laineKarras(sobol1Reversed(index), hash32(s ^ 0x9e3779b9u))));
}

// The filters' inverse CDFs on [0, 1) -> offsets in [-radius, radius] (pixels).
// Gaussian truncated at 3 sigma: the inverse of the normal CDF by Giles's single-precision
// erfinv ("Approximating the erfinv function", 2010), scaled into the truncated range.
RM_HD inline float erfinvf(float x) {
  float w = -logf((1.0f - x) * (1.0f + x)), p;
  if (w < 5.0f) {
    w = w - 2.5f;
    p = 2.81022636e-08f;
    p = 3.43273939e-07f + p * w;
    p = -3.5233877e-06f + p * w;
    p = -4.39150654e-06f + p * w;
    p = 0.00021858087f + p * w;
    p = -0.00125372503f + p * w;
    p = -0.00417768164f + p * w;
    p = 0.246640727f + p * w;
    p = 1.50140941f + p * w;
  } else {
    w = sqrtf(w) - 3.0f;
    p = -0.000200214257f;
    p = 0.000100950558f + p * w;
    p = 0.00134934322f + p * w;
    p = -0.00367342844f + p * w;
    p = 0.00573950773f + p * w;
    p = -0.0076224613f + p * w;
    p = 0.00943887047f + p * w;
    p = 1.00167406f + p * w;
    p = 2.83297682f + p * w;
  }
  return p * x;
}
constexpr float kErf3OverSqrt2 = 0.99730020f;  // erf(3 / sqrt 2): the mass within 3 sigma
RM_HD inline float gaussianOffset(float u, float radius) {
  const float x = erfinvf((2.0f * u - 1.0f) * kErf3OverSqrt2) * 1.41421356f;  // in sigmas
  return x * (radius / 3.0f);
}

// Blackman-Harris on t in [0, 1] (t = 0.5 the centre): w(t) = a0 - a1 cos 2 pi t + a2 cos 4 pi t
// - a3 cos 6 pi t; its CDF in closed form, inverted by Newton's method from the Gaussian guess
// (a few steps reach float precision: the two are close).
constexpr float kBh0 = 0.35875f, kBh1 = 0.48829f, kBh2 = 0.14128f, kBh3 = 0.01168f;
RM_HD inline float blackmanHarrisCdf(float t) {
  constexpr float k2Pi = 6.28318531f;
  return t - (kBh1 / (k2Pi * kBh0)) * sinf(k2Pi * t) +
         (kBh2 / (2.0f * k2Pi * kBh0)) * sinf(2.0f * k2Pi * t) -
         (kBh3 / (3.0f * k2Pi * kBh0)) * sinf(3.0f * k2Pi * t);
}
RM_HD inline float blackmanHarrisPdf(float t) {
  constexpr float k2Pi = 6.28318531f;
  return (kBh0 - kBh1 * cosf(k2Pi * t) + kBh2 * cosf(2.0f * k2Pi * t) -
          kBh3 * cosf(3.0f * k2Pi * t)) /
         kBh0;
}
RM_HD inline float blackmanHarrisOffset(float u, float radius) {
  // Start from the Gaussian of the window's spread (sigma 0.1385 of its width), then Newton's
  // method kept inside the bracket that holds the root.
  float t =
      0.5f + 0.1385f * 1.41421356f * erfinvf(fminf(fmaxf(2.0f * u - 1.0f, -0.9999f), 0.9999f));
  float lo = 0.0f, hi = 1.0f;
  t = fminf(fmaxf(t, 0.0f), 1.0f);
  for (int k = 0; k < 8; ++k) {
    const float f = blackmanHarrisCdf(t) - u;
    if (f > 0.0f)
      hi = t;
    else
      lo = t;
    const float next = t - f / fmaxf(blackmanHarrisPdf(t), 1e-6f);
    t = next >= lo && next <= hi ? next : 0.5f * (lo + hi);
  }
  return (2.0f * t - 1.0f) * radius;
}

// A sample's offset from the pixel centre for the filter, from u in [0, 1).
RM_HD inline float filterOffset(PixelFilter f, float u, float radius) {
  switch (f) {
    case PixelFilter::Gaussian:
      return gaussianOffset(u, radius);
    case PixelFilter::BlackmanHarris:
      return blackmanHarrisOffset(u, radius);
    default:  // uniform over [-radius, radius]: for 0.5, the whole pixel, as u + 0 exactly
      return u * (2.0f * radius) - radius;
  }
}

}  // namespace sampling
}  // namespace rm
