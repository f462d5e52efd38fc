// Mandelbulber 2's "Xenodreambuie" (its formula 11): the power map in spherical coordinates with
// the polar angle folded into [-pi/2, pi/2] before the power (phi -> +-pi - phi where
// |phi| > pi/2), both angles offset first; the derivative r^(n-1) n dr + 1.
// Source: Xenodreambuie (Garth Thornton), fractalforums.com, "True 3D mandelbrot type fractal",
// 2009, page 273; as in Mandelbulber 2.20's XenodreambuieIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct Xenodreambuie {
  static constexpr const char* kName = "xenodreambuie";
  static constexpr const char* kDoc =
      "Mandelbulber's Xenodreambuie: the power map with the polar angle folded into "
      "[-pi/2, pi/2], angle offsets";
  static constexpr int kFloats = 3;
  static constexpr bool kUsesW = false;

  // q: power, alpha (polar) and beta (about z) offsets in radians.
  static void encode(StepArgs& a, float* q) { encodeBulb(a, q); }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const F n(q[0]);
    F rp;
    const F r = powerRadius<kW>(q[0], z, w, dr, rp);
    const F th = (atan2(z.y, z.x) + F(q[2])) * n;
    F ph = acos(clamp(z.z / r, F(-1.0f), F(1.0f))) + F(q[1]);
    const F half(math::kHalfPi), pi(math::kPi);
    ph = select(ph > half, pi - ph, select(ph < -half, -pi - ph, ph)) * n;
    const F sph = sin(ph) * rp;
    z = Vec3<F>(cos(th) * sph, sin(th) * sph, cos(ph) * rp);
  }
};

}  // namespace rm::mbf
