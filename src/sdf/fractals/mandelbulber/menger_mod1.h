// Mandelbulber 2's "Menger - Mod 1" (its formula 61): the folding Menger sponge of its formula 7
// with the shift by 2 scaled per axis, a rotation and a translation after it, and two options:
// a "box offset" (each component pushed away from its axis plane by an amount of its own, the
// derivative times the length ratio plus 1) and a final scale that adds the orbit of two chosen
// iterations back times a factor. The rotation and the box offset run over iteration ranges of
// their own (from start, to before stop, counted from 0 as Mandelbulber counts).
// Source: Knighty's folding sponge (fractalforums.com, 2010), modified by Graeme McLaren; as in
// Mandelbulber 2.20's MengerMod1Iteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/folds.h"
#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct MengerMod1 {
  static constexpr const char* kName = "menger_mod1";
  static constexpr const char* kDoc =
      "Mandelbulber's Menger Mod 1: the folding sponge with a per-axis shift, rotation, "
      "translation, box offset and a final scale";
  static constexpr int kFloats = 31;
  static constexpr bool kUsesW = false;  // it folds and scales w (4D, as Mandelbulber)

  // q: scale, 2 shift.xyz, rotated?, first, stop, 9 rotation, translation.xyz, box offset?,
  // first, stop, box offset.xyz, final scale?, factor, iteration A, its factor, iteration B,
  // its factor.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("scale", 3.0f, -100.0f, 100.0f);
    const Vec3f k = a.vec3("shift", Vec3f(1.0f));
    q[1] = 2.0f * k.x, q[2] = 2.0f * k.y, q[3] = 2.0f * k.z;
    const bool rotated = storeRotation(q + 7, a.vec3("rotation", Vec3f(0.0f)));
    q[4] = rotated ? 1.0f : 0.0f;
    q[5] = static_cast<float>(a.integer("rotation_start", 0, 0, 1000));
    q[6] = static_cast<float>(a.integer("rotation_stop", 250, 0, 1000));
    const Vec3f t = a.vec3("translation", Vec3f(0.0f));
    q[16] = t.x, q[17] = t.y, q[18] = t.z;
    const Vec3f b = a.vec3("box_offset", Vec3f(0.0f));
    q[19] = a.flag("box_offset_enabled", false) ? 1.0f : 0.0f;
    q[20] = static_cast<float>(a.integer("box_offset_start", 0, 0, 1000));
    q[21] = static_cast<float>(a.integer("box_offset_stop", 250, 0, 1000));
    q[22] = b.x, q[23] = b.y, q[24] = b.z;
    q[25] = a.flag("final_scale", false) ? 1.0f : 0.0f;
    q[26] = a.number("final_factor", 1.0f, -100.0f, 100.0f);
    q[27] = static_cast<float>(a.integer("add_iteration_a", 0, 0, 1000));
    q[28] = a.number("add_factor_a", 0.0f, -100.0f, 100.0f);
    q[29] = static_cast<float>(a.integer("add_iteration_b", 0, 0, 1000));
    q[30] = a.number("add_factor_b", 0.0f, -100.0f, 100.0f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&,
                                    int i) {
    F x = abs(z.x), y = abs(z.y), c = abs(z.z);
    fold::sortDescending(x, y, c);
    const F s(q[0]);
    x = x * s - F(q[1]);
    y = y * s - F(q[2]);
    c = c * s;
    c = select(c > F(1.0f), c - F(q[3]), c);
    z = Vec3<F>(x, y, c);
    if (kW) w = abs(w) * s;
    dr = dr * s;
    const float fi = static_cast<float>(i);
    if (q[4] != 0.0f && fi >= q[5] && fi < q[6]) z = turned(q + 7, z);
    z = z + Vec3<F>(F(q[16]), F(q[17]), F(q[18]));
    if (q[19] != 0.0f && fi >= q[20] && fi < q[21]) {
      const Vec3<F> before = z;
      const auto push = [](const F& v, float o) {
        return select(v > F(0.0f), v + F(o), select(v < F(0.0f), v - F(o), v));
      };
      z = Vec3<F>(push(z.x, q[22]), push(z.y, q[23]), push(z.z, q[24]));
      if (q[25] != 0.0f)
        dr = fma(dr, orbitRadius<kW>(z, w) / max(orbitRadius<kW>(before, w), F(1e-30f)), F(1.0f));
    }
    if (q[25] != 0.0f) {
      const float k = q[26] + (fi == q[27] ? q[28] : 0.0f) + (fi == q[29] ? q[30] : 0.0f);
      z = z * F(k);
      if (kW) w = w * F(k);
      dr = dr * F(q[26]);
    }
  }
};

}  // namespace rm::mbf
