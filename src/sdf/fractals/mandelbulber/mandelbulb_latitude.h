// Mandelbulber 2's "Mandelbulb" (its formula 2): the power map in spherical coordinates with the
// latitude angle asin(z / r) (the built-in `mandelbulb` step uses the polar angle acos(z / r),
// a different set for most powers), both angles offset before the power; the derivative as
// Mandelbulber keeps it, r^(n-1) n dr + 1 (the 1 for the point it adds after).
// Source: Daniel White and Paul Nylander, "The Mandelbulb", 2009 (fractalforums.com, "True 3D
// mandelbrot type fractal"); the angles and parameters as in Mandelbulber 2.20's
// MandelbulbIteration (Krzysztof Marczak, src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct MandelbulbLatitude {
  static constexpr const char* kName = "mandelbulb_latitude";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbulb: the power map with the latitude angle asin(z / r), angle "
      "offsets";
  static constexpr int kFloats = 3;
  static constexpr bool kUsesW = false;

  // q: power, alpha (about z) and beta (latitude) offsets in radians.
  static void encode(StepArgs& a, float* q) { encodeBulb(a, q); }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const F n(q[0]);
    F rp;
    const F r = powerRadius<kW>(q[0], z, w, dr, rp);
    const F th = (asinOf(z.z / r) + F(q[2])) * n;
    const F ph = (atan2(z.y, z.x) + F(q[1])) * n;
    const F cth = cos(th);
    z = Vec3<F>(cth * cos(ph) * rp, cth * sin(ph) * rp, sin(th) * rp);
  }
};

}  // namespace rm::mbf
