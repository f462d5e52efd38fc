// Mandelbulber 2's transform "T>Surf Fold Multi" (its formula 1046): folds of x and y only, any of
// five in order: the tglad fold, fold - ||v| - fold|, |v + fold|, the box fold onto a value, and
// DarkBeam's double fold; then dr de_scale + de_offset.
// Source: Mandelbulber 2.20's TransfSurfFoldMultiIteration (Graeme McLaren,
// src/fractal_formulas.cpp), after Kali and Tglad's Amazing Surface (fractalforums.com, 2015).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct SurfFoldMulti {
  static constexpr const char* kName = "surf_fold_multi";
  static constexpr const char* kDoc =
      "Mandelbulber's surf fold multi transform: x and y folds (tglad, fold, abs, box onto a "
      "value, double fold) at limit, then de_scale and de_offset";
  static constexpr int kFloats = 7;
  static constexpr bool kUsesW = false;

  // q: fold bits, limit.xy, value, outer (double fold), de scale, de offset.
  static void encode(StepArgs& a, float* q) {
    static const char* const kFolds[5] = {"tglad", "fold", "abs", "box", "double"};
    int bits = 0;
    for (int k = 0; k < 5; ++k) bits |= a.flag(kFolds[k], k == 0) ? 1 << k : 0;
    q[0] = static_cast<float>(bits);
    const Vec3f l = a.vec3("limit", Vec3f(1.0f));
    q[1] = l.x, q[2] = l.y;
    q[3] = a.number("value", 2.0f, -1e6f, 1e6f);
    q[4] = a.number("outer", 2.0f, -1e6f, 1e6f);
    q[5] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[6] = a.number("de_offset", 0.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int) {
    const int bits = static_cast<int>(q[0]);
    F* v[2] = {&z.x, &z.y};
    for (int k = 0; k < 2; ++k) {
      F& c = *v[k];
      const F l(q[1 + k]);
      if (bits & 1) c = piece::tglad(c, q[1 + k]);
      if (bits & 2) c = l - abs(abs(c) - l);
      if (bits & 4) c = abs(c + l);
      if (bits & 8) c = select(c > l, F(q[3]) - c, select(c < -l, F(-q[3]) - c, c));
      if (bits & 16) c = F(q[4]) - abs(abs(c + l) - F(q[4])) - l;
    }
    dr = fma(dr, F(q[5]), F(q[6]));
  }
};

}  // namespace rm::mbf
