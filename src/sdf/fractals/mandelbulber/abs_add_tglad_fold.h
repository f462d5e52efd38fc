// Mandelbulber 2's transform "T>Abs Add Tglad Fold" (its formula 1025): the tglad fold
// |v + l| - |v - l| - v of each axis at its limit, with Mandelbulber's optional smoothing in its
// window of iterations.
// Source: Mandelbulber 2.20's TransfAbsAddTgladFoldIteration (Graeme McLaren,
// src/fractal_formulas.cpp), after Tglad's fold (fractalforums.com, 2010).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct AbsAddTgladFold {
  static constexpr const char* kName = "abs_add_tglad_fold";
  static constexpr const char* kDoc =
      "Mandelbulber's abs add tglad fold transform: tglad fold at limit (per axis), optional "
      "smoothing (soften_scale, soften_start, soften_stop)";
  static constexpr int kFloats = 8;
  static constexpr bool kUsesW = false;

  // q: limit.xyz, smoothing window, scale.xyz.
  static void encode(StepArgs& a, float* q) {
    piece::put(q, a.vec3("limit", Vec3f(0.0f)));
    piece::part(a, q + 3, "soften", false, 0, 250);
    piece::put(q + 5, a.vec3("soften_scale", Vec3f(0.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int i) {
    using namespace piece;
    z = Vec3<F>(tglad(z.x, q[0]), tglad(z.y, q[1]), tglad(z.z, q[2]));
    if (within(q + 3, i))
      z = Vec3<F>(soften(z.x, q[0], q[5]), soften(z.y, q[1], q[6]), soften(z.z, q[2], q[7]));
  }
};

}  // namespace rm::mbf
