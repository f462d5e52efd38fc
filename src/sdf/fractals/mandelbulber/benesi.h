// Mandelbulber 2's "Benesi - Pwr2" (its formula 20): Benesi's power-2 map: x -> x^2 - (y^2 +
// z^2), or its negative where c.x >= 0 and x >= sqrt(y^2 + z^2); (y, z) -> -2 |x| / sqrt(y^2 +
// z^2) (y^2 - z^2, 2yz); dr 2 r dr, as Mandelbulber keeps it. The point is added after it.
// Source: M. Benesi, "Benesi's pwr2 Mandelbulb", fractalforums.com, 2011; as in Mandelbulber
// 2.20's BenesiIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct Benesi {
  static constexpr const char* kName = "benesi";
  static constexpr const char* kDoc = "Benesi's power-2 map, Mandelbulber's form";
  static constexpr int kFloats = 1;
  static constexpr bool kUsesW = false;

  static void encode(StepArgs&, float*) {}

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float*, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c, int) {
    dr = dr * F(2.0f) * piece::radius<kW>(z, w);
    const F r1 = fma(z.y, z.y, z.z * z.z);
    const F rt = sqrt(r1);
    const F x2 = z.x * z.x;
    const F nx = select((c.x < F(0.0f)) | (z.x < rt), x2 - r1, r1 - x2);
    const F k = F(-2.0f) / rt * abs(z.x);
    z = Vec3<F>(nx, k * fms(z.y, z.y, z.z * z.z), k * F(2.0f) * z.y * z.z);
  }
};

}  // namespace rm::mbf
