// Mandelbulber 2's "Menger sponge" (its formula 7): Knighty's folding Menger sponge: the orbit
// folded into the positive octant and sorted (x >= y >= z), scaled (3 by default: the sponge's
// thirds) and shifted by 2, the smallest component only where it is above 1; the derivative
// times the scale, with no 1 added (Mandelbulber adds no point after it by default).
// Source: Knighty, "Kaleidoscopic (escape time) IFS", fractalforums.com, 2010; the parameters and
// their order as in Mandelbulber 2.20's MengerSpongeIteration (Krzysztof Marczak,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/folds.h"
#include "sdf/fractals/mandelbulber/step_api.h"

namespace rm::mbf {

struct MengerSponge {
  static constexpr const char* kName = "menger_sponge";
  static constexpr const char* kDoc =
      "Mandelbulber's Menger sponge: the folding sponge (abs, sort, scale, shift by 2)";
  static constexpr int kFloats = 1;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  static void encode(StepArgs& a, float* q) { q[0] = a.number("scale", 3.0f, -100.0f, 100.0f); }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    F x = abs(z.x), y = abs(z.y), c = abs(z.z);
    fold::sortDescending(x, y, c);
    const F s(q[0]);
    x = x * s - F(2.0f);
    y = y * s - F(2.0f);
    c = c * s;
    c = select(c > F(1.0f), c - F(2.0f), c);
    z = Vec3<F>(x, y, c);
    if (kW) w = w * s;
    dr = dr * s;
  }
};

}  // namespace rm::mbf
