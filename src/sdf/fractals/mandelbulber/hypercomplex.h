// Mandelbulber 2's "Hypercomplex" (its formula 4): David Makin's commutative square of
// x + y i + z j + w k in four dimensions,
//   (x^2 - y^2 - z^2 - w^2, 2 x y - 2 w z, 2 x z - 2 y w, 2 x w - 2 y z),
// and the derivative 2 r dr (r with the fourth component, as Mandelbulber's aux.r).
// Source: David Makin, fractalforums.com, "True 3D mandelbrot type fractal", 2009
// (msg7235); as in Mandelbulber 2.20's HypercomplexIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct Hypercomplex : NoKeys {
  static constexpr const char* kName = "hypercomplex";
  static constexpr const char* kDoc =
      "Mandelbulber's hypercomplex square (Makin's commutative 4D square)";
  static constexpr bool kUsesW = true;

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float*, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    dr = dr * F(2.0f) * orbitRadius<kW>(z, w);
    const F x = z.x, y = z.y, c = z.z, d = kW ? w : F(0.0f);
    z = Vec3<F>(x * x - y * y - c * c - d * d, F(2.0f) * x * y - F(2.0f) * d * c,
                F(2.0f) * x * c - F(2.0f) * y * d);
    if (kW) w = F(2.0f) * x * d - F(2.0f) * y * c;
  }
};

}  // namespace rm::mbf
