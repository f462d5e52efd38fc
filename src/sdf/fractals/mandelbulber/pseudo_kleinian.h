// Mandelbulber 2's "Pseudo Kleinian" (its formula 103): Knighty's pseudo-Kleinian fold (a box
// reflection and a sphere inversion) with Mandelbulber's optional parts before it (a sphere
// inversion at the first iteration, the prism fold, a tglad fold, a box fold) and a rotation and
// an offset after it; the derivative as Mandelbulber keeps it (dr (k + tweak) for the inversion's
// factor k). Its estimate is Mandelbulber's pseudo-Kleinian one, with the fractal's `size` as
// aux.pseudoKleinianDE (the formula's analyticDE_scale_1).
// Source: Knighty, "Pseudo Kleinian", fractalforums.com, 2011 (after Theli-at's); the parts and
// their order as in Mandelbulber 2.20's PseudoKleinianIteration (Graeme McLaren and the
// Mandelbulber team, src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct PseudoKleinian {
  static constexpr const char* kName = "pseudo_kleinian";
  static constexpr const char* kDoc =
      "Mandelbulber's Pseudo Kleinian: box reflection and sphere inversion (size, min_r, "
      "de_tweak), optional first-iteration inversion, prism, tglad and box folds, rotation, offset";
  static constexpr int kFloats = 46;
  static constexpr bool kUsesW = false;

  // q: first inversion (10), prism window and prism (6), tglad window, limits, z? (6), box fold
  // window, limit, value, z scale (5), size, min_r, tweak (5), rotation window and matrix (11),
  // offset (3).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    encodeFirstInversion(a, q);
    part(a, q + 10, "prism", false, 0, 1);
    encodePrism(a, q + 12);
    part(a, q + 16, "tglad", false, 0, 250);
    put(q + 18, a.vec3("tglad_limit", Vec3f(1.0f)));
    q[21] = a.flag("tglad_z", true) ? 1.0f : 0.0f;
    part(a, q + 22, "box_fold", false, 0, 250);
    q[24] = a.number("folding_limit", 1.0f, -1e6f, 1e6f);
    q[25] = a.number("folding_value", 2.0f, -1e6f, 1e6f);
    q[26] = a.number("box_fold_z_scale", 1.0f, -1e6f, 1e6f);
    put(q + 27, a.vec3("size", Vec3f(0.7f)));
    q[30] = a.number("min_r", 0.5f, -1e6f, 1e6f);
    q[31] = a.number("de_tweak", 0.05f, -1e6f, 1e6f);
    part(a, q + 32, "rotate", false, 0, 250);
    encodeRotation(a, q + 34, "rotation");
    put(q + 43, a.vec3("offset", Vec3f(0.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    F f;
    if (firstInversion(q, z, f, i)) dr = fma(dr, f, F(q[9]));
    if (within(q + 10, i)) prism(z, q + 12);
    if (within(q + 16, i)) {
      z.x = tglad(z.x, q[18]);
      z.y = tglad(z.y, q[19]);
      if (q[21] != 0.0f) z.z = tglad(z.z, q[20]);
    }
    if (within(q + 22, i)) {
      z.x = boxFold(z.x, q[24], q[25]);
      z.y = boxFold(z.y, q[24], q[25]);
      z.z = boxFold(z.z, q[24] * q[26], q[25] * q[26]);
    }
    kleinianFold(z, dr, q + 27, q[30], q[31]);
    if (within(q + 32, i)) z = rotate(q + 34, z);
    z = z + get<F>(q + 43);
  }
};

}  // namespace rm::mbf
