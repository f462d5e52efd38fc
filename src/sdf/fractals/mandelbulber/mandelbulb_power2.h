// Mandelbulber 2's "Mandelbulb - Power 2" (its formula 3): the power-2 Mandelbulb in closed form
// (White and Nylander's squaring, no trigonometry): with rho^2 = x^2 + y^2,
//   z -> ((x^2 - y^2)(1 - z^2 / rho^2), 2 x y (1 - z^2 / rho^2), -2 z rho),
// and the derivative 2 r dr (no 1: Mandelbulber's own derivative for it).
// Source: Daniel White, "True 3D mandelbrot type fractal", fractalforums.com, 2009; as in
// Mandelbulber 2.20's MandelbulbPower2Iteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

// The power-2 map on z (Mandelbulber's MandelbulbPower2Iteration, also inside its Box Fold Bulb
// Pow 2); on the z axis (rho = 0) rho^2 is kept from 0, where Mandelbulber divides by 0.
template <class F>
RM_HD RM_INLINE Vec3<F> bulbPower2(const Vec3<F>& z) {
  const F x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
  const F rho2 = x2 + y2;
  const F t = F(1.0f) - z2 / max(rho2, F(1e-30f));
  return Vec3<F>((x2 - y2) * t, F(2.0f) * z.x * z.y * t, F(-2.0f) * z.z * sqrt(rho2));
}

struct MandelbulbPower2 : NoKeys {
  static constexpr const char* kName = "mandelbulb_power2";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbulb power 2: White's squaring in closed form";
  static constexpr bool kUsesW = false;

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float*, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    dr = dr * F(2.0f) * orbitRadius<kW>(z, w);
    z = bulbPower2(z);
  }
};

}  // namespace rm::mbf
