// Mandelbulber 2's "Pseudo Kleinian Mod 2" (its formula 117), after the parts of
// pseudo_kleinian_pre.h and the Benesi transforms: the pseudo-Kleinian fold (Knighty's box
// reflection and inversion, in Mandelbulber's two variants), an offset, an optional tglad fold
// with its smoothing, and an optional symmetric addition of the point (z + sign(z) k |c|); dr as
// Mandelbulber keeps it. Its estimate is Mandelbulber's pseudo-Kleinian one, with the fractal's
// `size` as aux.pseudoKleinianDE (the formula's analyticDE_scale_1).
// Source: Mandelbulber 2.20's PseudoKleinianMod2Iteration (Graeme McLaren and the Mandelbulber
// team, src/fractal_formulas.cpp), after Knighty's pseudo Kleinian (fractalforums.com, 2011).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct PseudoKleinianMod2 {
  static constexpr const char* kName = "pseudo_kleinian_mod2";
  static constexpr const char* kDoc =
      "Mandelbulber's Pseudo Kleinian Mod 2 after its first parts: pseudo-Kleinian fold (size, "
      "min_r, de_tweak; inside or outside variant), offset, tglad fold and smoothing, symmetric "
      "add of the point";
  static constexpr int kFloats = 27;
  static constexpr bool kUsesW = false;

  // q: fold window, size.xyz, min_r, tweak (7); outside-fold window (2); offset (3); tglad
  // window, limit.xyz (5); smoothing window, scale.xyz (5); add_c?, abs bits, k.xyz (5).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "kleinian", true, 0, 250);
    put(q + 2, a.vec3("size", Vec3f(0.7f)));
    q[5] = a.number("min_r", 0.5f, -1e6f, 1e6f);
    q[6] = a.number("de_tweak", 0.05f, -1e6f, 1e6f);
    part(a, q + 7, "kleinian_outside", false, 0, 250);
    put(q + 9, a.vec3("offset", Vec3f(0.0f)));
    part(a, q + 12, "tglad", false, 0, 250);
    put(q + 14, a.vec3("tglad_limit", Vec3f(0.0f)));
    part(a, q + 17, "soften", false, 0, 250);
    put(q + 19, a.vec3("soften_scale", Vec3f(0.0f)));
    q[22] = a.flag("add_c", false) ? 1.0f : 0.0f;
    int bits = 0;
    bits |= a.flag("add_c_abs_x", true) ? 1 : 0;
    bits |= a.flag("add_c_abs_y", true) ? 2 : 0;
    bits |= a.flag("add_c_abs_z", true) ? 4 : 0;
    q[23] = static_cast<float>(bits);
    put(q + 24, a.vec3("add_c_scale", Vec3f(0.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>& c,
                                    int i) {
    using namespace piece;
    if (within(q, i)) kleinianFold(z, dr, q + 2, q[5], q[6]);
    if (within(q + 7, i)) kleinianFoldOutside(z, dr, q + 2, q[5], q[6]);
    z = z + get<F>(q + 9);
    if (within(q + 12, i)) {
      z = Vec3<F>(tglad(z.x, q[14]), tglad(z.y, q[15]), tglad(z.z, q[16]));
      if (within(q + 17, i))
        z = Vec3<F>(soften(z.x, q[14], q[19]), soften(z.y, q[15], q[20]),
                    soften(z.z, q[16], q[21]));
    }
    if (q[22] != 0.0f) {
      const int bits = static_cast<int>(q[23]);
      const Vec3<F> t((bits & 1) ? abs(c.x) : c.x, (bits & 2) ? abs(c.y) : c.y,
                      (bits & 4) ? abs(c.z) : c.z);
      const Vec3<F> k = t * get<F>(q + 24);
      z = Vec3<F>(fma(sign(z.x), k.x, z.x), fma(sign(z.y), k.y, z.y), fma(sign(z.z), k.z, z.z));
    }
  }
};

}  // namespace rm::mbf
