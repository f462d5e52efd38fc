// Mandelbulber 2's "JosLeys-Kleinian" (its formula 122): Jos Leys' Kleinian group limit set as
// Knighty wrote it for Fragmentarium: z wrapped into the box of the group's translations, turned
// half round about (-b/2, a/2) above the sine-shaped separation line, then the inversion
// z -> (-b, a, 0) - z / |z|^2 (as Mandelbulber writes it: -z / |z|^2, then x -> -b - x and
// y -> a + y); dr / |z|^2. An optional sphere inversion at the first iteration as Mandelbulber
// offers it. Its estimate is Mandelbulber's Jos-Kleinian one (`estimate_constants`).
// Source: Jos Leys and Knighty, "Kleinian groups", fractalforums.com, 2012 (Fragmentarium's
// Knighty collection); as in Mandelbulber 2.20's JosKleinianIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct JosKleinian {
  static constexpr const char* kName = "jos_kleinian";
  static constexpr const char* kDoc =
      "Jos Leys' Kleinian limit set as Mandelbulber draws it: box wrap (box_size), half turn "
      "above the separation line, inversion (fold_value a, offset b); optional first inversion";
  static constexpr int kFloats = 17;
  static constexpr bool kUsesW = false;

  // q: first inversion (10), its dr scale, a, b, sign(b), box size.xyz.
  static void encode(StepArgs& a, float* q) {
    piece::encodeFirstInversion(a, q);
    q[10] = a.number("inversion_de_scale", 1.0f, -1e6f, 1e6f);
    q[11] = a.number("fold_value", 2.0f, -1e6f, 1e6f);
    q[12] = a.number("offset", 0.0f, -1e6f, 1e6f);
    q[13] = q[12] > 0.0f ? 1.0f : q[12] < 0.0f ? -1.0f : 0.0f;
    piece::put(q + 14, a.vec3("box_size", Vec3f(1.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    F f;
    if (firstInversion(q, z, f, i)) dr = dr * (f * F(q[10]));
    const float fa = q[11], b = q[12], bx = q[14], by = q[15], bz = q[16];
    // Mandelbulber's wrap(x, a, s): x - s wrapped into [0, a), plus s.
    const auto wrap = [](const F& v, float period, float start) {
      const F x = v - F(start);
      return fnma(F(period), floor(x / F(period)), x) + F(start);
    };
    z = Vec3<F>(wrap(z.x, 2.0f * bx, -bx), wrap(z.y, fa * by, 1.0f - by),
                wrap(z.z, 2.0f * bz, -bz));
    const F line =
        F(fa) * fma(F(0.2f), sin(F(q[13] * math::kPi) * (z.x + F(b * 0.5f)) / F(bx)), F(0.5f));
    const MaskOf<F> above = z.y >= line;
    z = select(above, Vec3<F>(F(-b) - z.x, F(fa) - z.y, -z.z), z);
    const F inv = F(1.0f) / dot(z, z);
    z = z * -inv;
    z.x = F(-b) - z.x;
    z.y = F(fa) + z.y;
    dr = dr * abs(inv);
  }
};

}  // namespace rm::mbf
