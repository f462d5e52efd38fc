// Mandelbulber 2's Benesi "mag" transforms as some of its formulas use them (the "Benesi T1"
// and "T1 mod" parts of the pseudo-Kleinian formulas and of Box Fold Bulb Pow 2 V3): z turned
// onto the cube's diagonal, folded to its absolute value times a scale (and, for T1 mod, a tglad
// fold), turned back and moved by an offset; dr times the average scale |z'| / |z|, plus 1 where
// Mandelbulber adds it.
// Source: Benesi, "Mag transforms", fractalforums.com, 2014; as in Mandelbulber 2.20's
// PseudoKleinianStdDEIteration and BoxFoldBulbPow2V3Iteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct BenesiTransform {
  static constexpr const char* kName = "benesi_transform";
  static constexpr const char* kDoc =
      "Benesi's mag transform as Mandelbulber's formulas use it: to the diagonal, abs times scale, "
      "optional tglad fold (fold_limit), back, minus offset; start and stop iterations";
  static constexpr int kFloats = 13;
  static constexpr bool kUsesW = false;

  // q: window, scale.xyz, offset.xyz, fold?, fold limit.xyz, de_add.
  static void encode(StepArgs& a, float* q) {
    piece::range(a, q, "", 0, 1 << 20);
    piece::put(q + 2, a.vec3("scale", Vec3f(2.0f)));
    piece::put(q + 5, a.vec3("offset", Vec3f(0.0f)));
    q[8] = a.flag("fold", false) ? 1.0f : 0.0f;
    piece::put(q + 9, a.vec3("fold_limit", Vec3f(1.0f)));
    q[12] = a.number("de_add", 1.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    if (!piece::within(q, i)) return;
    const float s12 = 0.70710678118654752f, s13 = 0.57735026918962576f, s23 = 0.81649658092772603f;
    F t = fnma(z.z, F(s13), z.x * F(s23));
    z = Vec3<F>((t - z.y) * F(s12), (t + z.y) * F(s12), fma(z.x, F(s13), z.z * F(s23)));
    const F before = length(z);
    z = abs(z) * piece::get<F>(q + 2);
    dr = fma(dr, length(z) / before, F(q[12]));
    if (q[8] != 0.0f)
      z = Vec3<F>(piece::tglad(z.x, q[9]), piece::tglad(z.y, q[10]), piece::tglad(z.z, q[11]));
    t = (z.y + z.x) * F(s12);
    z = Vec3<F>(fma(z.z, F(s13), t * F(s23)), (z.y - z.x) * F(s12), fnma(t, F(s13), z.z * F(s23)));
    z = z - piece::get<F>(q + 5);
  }
};

}  // namespace rm::mbf
