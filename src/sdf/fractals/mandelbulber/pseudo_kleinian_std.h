// Mandelbulber 2's "Pseudo Kleinian std DE" (its formula 101), after the parts of
// pseudo_kleinian_pre.h and the Benesi transforms: an abs-add fold (per axis |z + a| - |z - b| -
// s z, each term optional), a Menger fold, and the pseudo-Kleinian fold (Knighty's box reflection
// and inversion, in Mandelbulber's two variants), then an offset; dr as Mandelbulber keeps it.
// Its estimate is linear, as Mandelbulber's (which takes |z| in the xy plane for this formula).
// Source: Mandelbulber 2.20's PseudoKleinianStdDEIteration (Graeme McLaren and the Mandelbulber
// team, src/fractal_formulas.cpp), after Knighty's pseudo Kleinian (fractalforums.com, 2011).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct PseudoKleinianStd {
  static constexpr const char* kName = "pseudo_kleinian_std";
  static constexpr const char* kDoc =
      "Mandelbulber's Pseudo Kleinian std DE after its first parts: abs-add fold, Menger fold, "
      "pseudo-Kleinian fold (size, min_r, de_tweak; inside or outside variant), offset";
  static constexpr int kFloats = 38;
  static constexpr bool kUsesW = false;

  // q: abs-add window, its terms as bits, a.xyz, b.xyz, s.xyz, add.xyz (15); Menger window,
  // scale, offsets.xyz, de scale, add.xyz (10); de_scale (1); fold window, size.xyz, min_r,
  // tweak (7); outside-fold window (2); offset (3).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "abs_add", false, 0, 250);
    static const char* const kTerms[6] = {"abs_add_ax", "abs_add_bx", "abs_add_ay",
                                          "abs_add_by", "abs_add_az", "abs_add_bz"};
    int bits = 0;
    for (int k = 0; k < 6; ++k) bits |= a.flag(kTerms[k], true) ? 1 << k : 0;
    q[2] = static_cast<float>(bits);
    put(q + 3, a.vec3("abs_add_a", Vec3f(0.0f)));
    put(q + 6, a.vec3("abs_add_b", Vec3f(0.0f)));
    put(q + 9, a.vec3("abs_add_scale", Vec3f(1.0f)));
    put(q + 12, a.vec3("abs_add_offset", Vec3f(0.0f)));
    part(a, q + 15, "menger", true, 0, 250);
    q[17] = a.number("menger_scale", 3.0f, -100.0f, 100.0f);
    put(q + 18, a.vec3("menger_offset", Vec3f(1.0f)));
    q[21] = a.number("menger_de_scale", 1.0f, -1e6f, 1e6f);
    put(q + 22, a.vec3("menger_add", Vec3f(0.0f)));
    q[25] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    part(a, q + 26, "kleinian", true, 0, 250);
    put(q + 28, a.vec3("size", Vec3f(0.7f)));
    q[31] = a.number("min_r", 0.5f, -1e6f, 1e6f);
    q[32] = a.number("de_tweak", 0.05f, -1e6f, 1e6f);
    part(a, q + 33, "kleinian_outside", false, 0, 250);
    put(q + 35, a.vec3("offset", Vec3f(0.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    if (within(q, i)) {
      const int bits = static_cast<int>(q[2]);
      const auto term = [&](const F& v, int axis) {
        const F ta = (bits >> (2 * axis) & 1) ? abs(v + F(q[3 + axis])) : F(0.0f);
        const F tb = (bits >> (2 * axis + 1) & 1) ? abs(v - F(q[6 + axis])) : F(0.0f);
        return ta - tb - v * F(q[9 + axis]);
      };
      z = Vec3<F>(term(z.x, 0), term(z.y, 1), term(z.z, 2)) + get<F>(q + 12);
    }
    if (within(q + 15, i)) {
      z = abs(z);
      mengerFold(z, q[17], q + 18, true);
      dr = dr * F(q[17] * q[21]);
      z = z + get<F>(q + 22);
    }
    dr = dr * F(q[25]);
    if (within(q + 26, i)) kleinianFold(z, dr, q + 28, q[31], q[32], q[25]);
    if (within(q + 33, i)) kleinianFoldOutside(z, dr, q + 28, q[31], q[32]);
    z = z + get<F>(q + 35);
  }
};

}  // namespace rm::mbf
