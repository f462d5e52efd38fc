// Mandelbulber 2's "Quaternion" (its formula 5): the quaternion square in its 3D slice (the
// fourth component neither read nor written), (x^2 - y^2 - z^2, 2 x y, 2 x z), and the derivative
// 2 r dr (r with the fourth component, as Mandelbulber's aux.r): with the point added after it,
// the quaternion Mandelbrot set's w = 0 slice.
// Source: the quaternion Julia sets (Norton, 1982; Hart, Sandin and Kauffman, 1989); as in
// Mandelbulber 2.20's QuaternionIteration (Krzysztof Marczak, src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct Quaternion : NoKeys {
  static constexpr const char* kName = "quaternion";
  static constexpr const char* kDoc =
      "Mandelbulber's quaternion: the quaternion square in its 3D slice";
  static constexpr bool kUsesW = false;

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float*, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    dr = dr * F(2.0f) * orbitRadius<kW>(z, w);
    const F x = z.x;
    z = Vec3<F>(x * x - z.y * z.y - z.z * z.z, F(2.0f) * x * z.y, F(2.0f) * x * z.z);
  }
};

}  // namespace rm::mbf
