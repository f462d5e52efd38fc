// Mandelbulber 2's "Abox - Mod 11" (its formula 119): a Mandelbox variant by Tglad's fold: the
// tglad fold (z optional) with optional smoothing, an xz swap, the spherical fold about an
// offset, the scale (with DarkBeam's scale variation over the iterations), an offset, an
// optional addition of the reordered point, a rotation and a final scale; dr as Mandelbulber
// keeps it.
// Source: Tom Lowe's Mandelbox ("Amazing fractal", fractalforums.com, 2010) with DarkBeam's scale
// vary; the parts and their order as in Mandelbulber 2.20's AboxMod11Iteration (Graeme McLaren
// and the Mandelbulber team, src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct AboxMod11 {
  static constexpr const char* kName = "abox_mod11";
  static constexpr const char* kDoc =
      "Mandelbulber's Abox Mod 11: tglad fold (and smoothing), xz swap, sphere fold (min_r2, "
      "max_r2, offset), scale (and scale_vary), offset, add of the reordered point, rotation, "
      "final scale";
  static constexpr int kFloats = 48;
  static constexpr bool kUsesW = false;

  // q: scale, vary (2); tglad window, limit.xyz, z? (6); smoothing window, scale.xyz (5); swap
  // (1); sphere window, min^2, max^2, offset (7); scale window, dr factor, addend (4); offset
  // (3); add window, order, scale.xyz (6); rotation window and matrix (11); final scale window
  // and scale (3).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    q[0] = a.number("scale", 2.0f, -100.0f, 100.0f);
    q[1] = a.number("scale_vary", 0.0f, -100.0f, 100.0f);
    range(a, q + 2, "tglad", 0, 250);
    put(q + 4, a.vec3("tglad_limit", Vec3f(1.0f)));
    q[7] = a.flag("tglad_z", true) ? 1.0f : 0.0f;
    part(a, q + 8, "soften", false, 0, 1);
    put(q + 10, a.vec3("soften_scale", Vec3f(0.0f)));
    q[13] = a.flag("swap_xz", false) ? 1.0f : 0.0f;
    range(a, q + 14, "sphere_fold", 0, 250);
    q[16] = a.number("min_r2", 0.25f, -1e6f, 1e6f);
    q[17] = a.number("max_r2", 1.0f, -1e6f, 1e6f);
    put(q + 18, a.vec3("sphere_offset", Vec3f(0.0f)));
    range(a, q + 21, "scale", 0, 250);
    q[23] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[24] = a.number("de_add", 1.0f, -1e6f, 1e6f);
    put(q + 25, a.vec3("offset", Vec3f(0.0f)));
    part(a, q + 28, "add_c", false, 0, 250);
    q[30] = static_cast<float>(a.integer("add_c_order", 0, 0, 5));
    put(q + 31, a.vec3("add_c_scale", Vec3f(1.0f)));
    part(a, q + 34, "rotate", false, 0, 250);
    encodeRotation(a, q + 36, "rotation");
    range(a, q + 45, "final_scale", 0, 1);
    q[47] = a.number("final_scale", 1.0f, -100.0f, 100.0f);
  }

  // aux.actualScale at iteration i: scale + vary (|previous| - 1) once an iteration, from the
  // scale (the formula run at every iteration from the first).
  RM_HD static float actualScale(const float* q, int i) {
    float s = q[0];
    if (q[1] != 0.0f)
      for (int j = 0; j <= i; ++j) s = q[0] + q[1] * (::fabsf(s) - 1.0f);
    return s;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>& c,
                                    int i) {
    using namespace piece;
    const float s = actualScale(q, i);
    if (within(q + 2, i)) {
      z.x = tglad(z.x, q[4]);
      z.y = tglad(z.y, q[5]);
      if (q[7] != 0.0f) z.z = tglad(z.z, q[6]);
    }
    if (within(q + 8, i))
      z = Vec3<F>(soften(z.x, q[4], q[10]), soften(z.y, q[5], q[11]), soften(z.z, q[6], q[12]));
    if (q[13] != 0.0f) z = Vec3<F>(z.z, z.y, z.x);
    if (within(q + 14, i)) sphereFold(z, dr, dot(z, z), F(q[16]), q[17], q + 18);
    if (within(q + 21, i)) {
      z = z * F(s);
      dr = fma(dr, F(::fabsf(s) * q[23]), F(q[24]));
    }
    z = z + get<F>(q + 25);
    if (within(q + 28, i)) z = z + reorder(c, static_cast<int>(q[30])) * get<F>(q + 31);
    if (within(q + 34, i)) z = rotate(q + 36, z);
    if (within(q + 45, i)) {
      z = z * F(q[47]);
      dr = dr * F(::fabsf(q[47]));
    }
  }
};

}  // namespace rm::mbf
