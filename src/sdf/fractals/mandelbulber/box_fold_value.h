// Mandelbulber 2's transform "T>Box Fold" (its formula 1020): the box fold with Mandelbulber's
// parameters, sign(v) value - v where |v| > limit, the z axis's limit and value times z_scale.
// Source: Tom Lowe's Mandelbox fold ("Amazing fractal", fractalforums.com, 2010); as in
// Mandelbulber 2.20's TransfBoxFoldIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct BoxFoldValue {
  static constexpr const char* kName = "box_fold_value";
  static constexpr const char* kDoc =
      "Mandelbulber's box fold transform: limit, value, z_scale (the z axis's limit and value "
      "times it)";
  static constexpr int kFloats = 4;
  static constexpr bool kUsesW = false;

  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("limit", 1.0f, -1e6f, 1e6f);
    q[1] = a.number("value", 2.0f, -1e6f, 1e6f);
    const float s = a.number("z_scale", 1.0f, -1e6f, 1e6f);
    q[2] = q[0] * s;
    q[3] = q[1] * s;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int) {
    z = Vec3<F>(piece::boxFold(z.x, q[0], q[1]), piece::boxFold(z.y, q[0], q[1]),
                piece::boxFold(z.z, q[2], q[3]));
  }
};

}  // namespace rm::mbf
