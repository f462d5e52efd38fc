// Mandelbulber 2's "Bristorbrot" (its formula 21): Doug Bristor's power-2 triplex map
// (x^2 - y^2 - z^2, y (2x - z), z (2x + y)); dr 2 r dr, as Mandelbulber keeps it (r = |z| before
// the map). The point is added after it (the importer's add_c).
// Source: Doug Bristor, "Bristorbrot", fractalforums.com, 2012; as in Mandelbulber 2.20's
// BristorbrotIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct Bristorbrot {
  static constexpr const char* kName = "bristorbrot";
  static constexpr const char* kDoc =
      "Doug Bristor's power-2 map (x^2 - y^2 - z^2, y (2x - z), z (2x + y)), Mandelbulber's form";
  static constexpr int kFloats = 1;
  static constexpr bool kUsesW = false;

  static void encode(StepArgs&, float*) {}

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float*, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    dr = dr * F(2.0f) * piece::radius<kW>(z, w);
    z = Vec3<F>(fnma(z.z, z.z, fnma(z.y, z.y, z.x * z.x)), z.y * fms(F(2.0f), z.x, z.z),
                z.z * fma(F(2.0f), z.x, z.y));
  }
};

}  // namespace rm::mbf
