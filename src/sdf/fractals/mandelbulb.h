// Mandelbulb (White and Nylander, 2009) with the distance estimator of the seed document,
// appendix A: spherical-coordinate power map, dr = power * r^(power-1) * dr + 1, and
// DE = 0.5 * log(r) * r / dr. The loop keeps the seed's exact order (norm and bailout test at the
// top of each iteration), so with power 8, 22 iterations and bailout 2.5 it is the seed's function.
//
// Two forms of the power map z -> z^n (theta = acos(z/r), phi = atan2(y, x)):
//   trig:       r^n (sin n theta cos n phi, sin n theta sin n phi, cos n theta), any real n;
//   polynomial: for integer n (kFeaturePolynomialBulb), the same map without acos, atan2, pow,
//               sin or cos. With rho = sqrt(x^2 + y^2), (x + i y) / rho = e^(i phi) and
//               z + i rho = r e^(i theta) (rho >= 0, so this theta is acos(z / r)); hence
//                 A = (z + i rho)^n          = r^n (cos n theta + i sin n theta),
//                 B = ((x + i y) / rho)^n    = cos n phi + i sin n phi,
//               and the map is (Im A Re B, Im A Im B, Re A). Power 8 takes three complex
//               squarings for each; other integer powers binary exponentiation. On the z axis
//               (rho -> 0) phi = atan2(0, 0) = 0, B = 1. dr uses r^(n-1) by repeated squaring of
//               r^2 (times r for even n).
// The two agree to float rounding (tests/sdf_test.cpp compares them, and both with the seed's
// formula in double).
//
// Bound (kFeatureBounds, see bound.h): R = 2^(1/(n-1)). The map multiplies |z| by |z|^(n-1)
// exactly, so |z'| >= |z|^n - |p|. Let a = |p| > R, i.e. a^(n-1) > 2, and |z_k| = a + e_k with
// e_k >= 0 (e_0 = 0). Then |z_(k+1)| - a >= (a + e_k)^n - 2a >= a (a^(n-1) - 2) + n a^(n-1) e_k,
// so e_(k+1) >= a (a^(n-1) - 2) + 2n e_k: the orbit grows without bound, p is not in the set.
// It also never falls below |p| > 1, so the estimate 0.5 log(r) r / dr is positive there: the
// region where the estimate is <= 0 lies inside R too, whatever the iterations and bailout.
#pragma once

#include <math.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sdf/fractals/bound.h"
#include "sdf/shape.h"

namespace rm {

namespace bulb {

// Fused: re^2 - im^2 cancels where |re| ~ |im|, and one rounding there keeps the high powers
// accurate (tests/sdf_test.cpp, MandelbulbPolynomial).
template <class F>
RM_HD inline void csquare(F& re, F& im) {
  const F t = fnma(im, im, re * re);
  im = F(2.0f) * re * im;
  re = t;
}

template <class F>
RM_HD inline void cmul(F& re, F& im, const F& bre, const F& bim) {
  const F t = fnma(im, bim, re * bre);
  im = fma(re, bim, im * bre);
  re = t;
}

// (re + i im)^n, n >= 1, by binary exponentiation (n is the same for every lane).
template <class F>
RM_HD inline void cpow(F& re, F& im, int n) {
  F rr = re, ri = im;  // the result so far, starting from the lowest set bit
  while (!(n & 1)) {
    csquare(rr, ri);
    n >>= 1;
  }
  F br = rr, bi = ri;
  n >>= 1;
  while (n) {
    csquare(br, bi);
    if (n & 1) cmul(rr, ri, br, bi);
    n >>= 1;
  }
  re = rr;
  im = ri;
}

// x^n, n >= 0.
template <class F>
RM_HD inline F ipow(F x, int n) {
  F result(1.0f);
  while (n) {
    if (n & 1) result = result * x;
    n >>= 1;
    if (n) x = x * x;
  }
  return result;
}

}  // namespace bulb

struct Mandelbulb {
  static constexpr const char* kName = "mandelbulb";
  static constexpr ParamSpec kParams[] = {
      {"power", ParamType::Float, {8.0f}, 2.0f, 64.0f, 0, "exponent of the power map"},
      {"iterations", ParamType::Int, {22.0f}, 1.0f, 1000.0f, 0, "maximum iterations"},
      {"bailout", ParamType::Float, {2.5f}, 1.0f, kNoMax, 0, "escape radius"},
  };
  // Extras, after the parsed parameters: the bound (bound.h), then the integer power of the
  // polynomial form (0 = trig).
  static constexpr int kExtraParams = kBoundParams + 1;
  static constexpr int kBound = parsedFloats(kParams);
  static constexpr int kPolynomialPower = kBound + kBoundParams;
  static_assert(kPolynomialPower < kBound + kExtraParams);
  static constexpr bool kBoxBound = false;

  static void prepare(float* prm, uint32_t features) {
    const float power = prm[0];
    setBound<kBoxBound>(prm + kBound, ::powf(2.0f, 1.0f / (power - 1.0f)), features);
    const bool integer = power == ::floorf(power) && power >= 2.0f && power <= 64.0f;
    prm[kPolynomialPower] = (features & kFeaturePolynomialBulb) && integer ? power : 0.0f;
  }
  static float boundingRadius(const float* prm) { return boundRadius<kBoxBound>(prm + kBound); }
  // An orbit point may be as far out as the bailout before the map raises it to the power.
  static std::string check(const float* prm) {
    const double power = prm[0], bailout = prm[2];
    if (power * std::log10(bailout) <= 30.0) return {};
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "with power %g the bailout may be at most %.4g (bailout^power must stay below "
                  "1e30, or floats overflow)",
                  power, std::pow(10.0, 30.0 / power));
    return msg;
  }

  // Forms of the power map.
  static constexpr int kTrig = 0, kPower8 = 1, kIntegerPower = 2;

  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    return boundedDistance<Mandelbulb, kInfo>(p, prm, prm + kBound, info);
  }

  // The iterated estimate, in the form the extras choose.
  template <bool kInfo, class F>
  RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const float n = prm[kPolynomialPower];
    if (n == 8.0f) return iterate<kPower8, kInfo>(p, prm, info);
    if (n != 0.0f) return iterate<kIntegerPower, kInfo>(p, prm, info);
    return iterate<kTrig, kInfo>(p, prm, info);
  }

  template <int kForm, bool kInfo, class F>
  RM_HD static F iterate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const float power = prm[0];
    const int n = static_cast<int>(power);
    const int iterations = static_cast<int>(prm[1]);
    const F bailout(prm[2]);
    Vec3<F> z = p;
    F dr(1.0f);
    F r(0.0f);
    F trap(1e30f);
    F count(0.0f);
    MaskOf<F> active = F(0.0f) == F(0.0f);
    for (int i = 0; i < iterations; ++i) {
      r = select(active, length(z), r);
      active = active & (r <= bailout);
      if (none(active)) break;
      if (kInfo) {
        trap = select(active, min(trap, r), trap);
        count = select(active, count + F(1.0f), count);
      }
      Vec3<F> zn;
      F rpm1;  // r^(power - 1)
      if constexpr (kForm == kTrig) {
        const F rs = max(r, F(1e-20f));
        const F theta = acos(clamp(z.z / rs, F(-1.0f), F(1.0f))) * F(power);
        const F phi = atan2(z.y, z.x) * F(power);
        rpm1 = pow(rs, F(power - 1.0f));
        const F sinTheta = sin(theta);
        const F zr = rpm1 * rs;
        zn = Vec3<F>(zr * sinTheta * cos(phi), zr * sin(phi) * sinTheta, zr * cos(theta)) + p;
      } else {
        zn = polynomialMap<kForm>(z, r, n, p, rpm1);
      }
      dr = select(active, derivative(rpm1, power, dr), dr);
      z = select(active, zn, z);
    }
    if (kInfo) {
      const F rs = max(r, F(1e-20f));
      info.trap = trap;
      // Smooth (fractional) iteration count for escaped orbits, n + 1 - log(log r / log B) / log p
      // (the continuous escape time of Linas Vepstas' "Renormalizing the Mandelbrot escape"):
      // the outer surface of a power-8 bulb escapes after two or three iterations everywhere, so
      // whole counts would colour it in two flat bands.
      const float logB = log(prm[2]);
      const F ratio = max(log(rs) * F(1.0f / logB), F(1.0f));
      const F frac = clamp(F(1.0f) - log(ratio) * F(1.0f / log(power)), F(0.0f), F(1.0f));
      info.iterations = select(r > bailout, count + frac, count);
    }
    return logEstimate(r, dr);
  }

  // rho = sqrt(rho2) and 1 / rho, as the estimator takes them (IEEE square root and division).
  struct ExactRho {
    template <class F>
    RM_HD RM_INLINE void operator()(const F& rho2, F& rho, F& inv) const {
      rho = sqrt(rho2);
      inv = F(1.0f) / rho;
    }
  };

  // The polynomial form's map z^n + p (kPower8, or kIntegerPower n), for |z| = r, and r^(n-1).
  // (rhoOf: another way to take rho and 1 / rho, for bench/de_bench.cpp's experiments.)
  template <int kForm, class F, class Rho = ExactRho>
  RM_HD RM_INLINE static Vec3<F> polynomialMap(const Vec3<F>& z, const F& r, int n,
                                               const Vec3<F>& p, F& rpm1, const Rho& rhoOf = {}) {
    const F rho2 = fma(z.x, z.x, z.y * z.y);
    const MaskOf<F> onAxis = rho2 < F(1e-30f);
    F rho, inv;
    rhoOf(select(onAxis, F(1e-30f), rho2), rho, inv);  // select: no fmaxf call in scalar code
    F br = select(onAxis, F(1.0f), z.x * inv), bi = select(onAxis, F(0.0f), z.y * inv);
    F ar = z.z, ai = select(onAxis, F(0.0f), rho);
    if constexpr (kForm == kPower8) {
      bulb::csquare(br, bi);
      bulb::csquare(br, bi);
      bulb::csquare(br, bi);
      bulb::csquare(ar, ai);
      bulb::csquare(ar, ai);
      bulb::csquare(ar, ai);
      const F r2 = r * r;
      rpm1 = r2 * r2 * r2 * r;
    } else {
      bulb::cpow(br, bi, n);
      bulb::cpow(ar, ai, n);
      rpm1 = bulb::ipow(r * r, (n - 1) / 2);
      if (!(n & 1)) rpm1 = rpm1 * r;
    }
    return Vec3<F>(fma(ai, br, p.x), fma(ai, bi, p.y), ar + p.z);
  }
  // The running derivative's step, power r^(power-1) dr + 1.
  template <class F>
  RM_HD RM_INLINE static F derivative(const F& rpm1, float power, const F& dr) {
    return fma(rpm1 * F(power), dr, F(1.0f));
  }
  // The estimate from the last |z| and derivative, 0.5 log(r) r / dr.
  template <class F>
  RM_HD RM_INLINE static F logEstimate(const F& r, const F& dr) {
    const F rs = max(r, F(1e-20f));
    return F(0.5f) * log(rs) * rs / dr;
  }
};

}  // namespace rm
