// Mandelbulber 2's "Box Fold Bulb Pow 2" (its formula 16): a hybrid of the Mandelbox and the
// power-2 Mandelbulb: a box fold (at the folding factor, onto twice it), the Mandelbox's sphere
// fold with its fixed radii (0.5 and 1), a scale by 2, the power-2 map (White's closed form) and
// the third axis times the z factor. Mandelbulber estimates it by its delta DE; its optional
// analytic derivative (analytic: true) is (dr + 1) 5 r scale sqrt(z_factor^2 + 2 + offset2) +
// offset1, r the radius before the step.
// Source: Mandelbulber 2.20's BoxFoldBulbPow2Iteration (Krzysztof Marczak,
// src/fractal_formulas.cpp), after Tom Lowe's Mandelbox and Daniel White's Mandelbulb.
#pragma once

#include <cmath>

#include "sdf/fractals/mandelbulber/mandelbulb_power2.h"

namespace rm::mbf {

struct BoxFoldBulbPow2 {
  static constexpr const char* kName = "box_fold_bulb_pow2";
  static constexpr const char* kDoc =
      "Mandelbulber's Box Fold Bulb Pow 2: box fold, sphere fold, scale 2, the power-2 "
      "Mandelbulb map, z factor";
  static constexpr int kFloats = 5;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  // q: folding factor, z factor, analytic?, 5 scale sqrt(z^2 + 2 + offset2), offset1.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("folding_factor", 2.0f, -1e6f, 1e6f);
    q[1] = a.number("z_factor", 5.0f, -1e6f, 1e6f);
    q[2] = a.flag("analytic", false) ? 1.0f : 0.0f;
    const double scale = a.number("analytic_scale", 1.0f, -1e6f, 1e6f);
    const double off2 = a.number("analytic_offset2", 1.0f, -1e6f, 1e6f);
    const double zf = q[1];
    q[3] = static_cast<float>(5.0 * scale * std::sqrt(std::fabs(zf * zf + 2.0 + off2)));
    q[4] = a.number("analytic_offset1", 1.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const F r0 = q[2] != 0.0f ? orbitRadius<kW>(z, w) : F(0.0f);
    const F lim(q[0]), val(F(2.0f) * F(q[0]));
    z = Vec3<F>(foldOnto(z.x, lim, val), foldOnto(z.y, lim, val), foldOnto(z.z, lim, val));
    const F r2 = kW ? fma(w, w, dot(z, z)) : dot(z, z);
    const F f =
        select(r2 < F(0.25f), F(4.0f), select(r2 < F(1.0f), F(1.0f) / max(r2, F(1e-30f)), F(1.0f)));
    z = z * (f * F(2.0f));
    if (kW) w = w * (f * F(2.0f));
    dr = dr * f;
    z = bulbPower2(z);
    z.z = z.z * F(q[1]);
    if (q[2] != 0.0f) dr = fma((dr + F(1.0f)) * r0, F(q[3]), F(q[4]));
  }
};

}  // namespace rm::mbf
