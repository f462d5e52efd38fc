// The parts Mandelbulber 2's "Pseudo Kleinian std DE" and "Pseudo Kleinian Mod 2" (its formulas
// 101 and 117) run before their Benesi transforms and the pseudo-Kleinian fold: a spherical fold
// (Mod 2's: about an offset, then a scale, dr |scale| + de_offset), the prism fold and a
// rotation, each in its window of iterations.
// Source: Mandelbulber 2.20's PseudoKleinianStdDEIteration and PseudoKleinianMod2Iteration
// (Graeme McLaren and the Mandelbulber team, src/fractal_formulas.cpp), after Knighty's pseudo
// Kleinian (fractalforums.com, 2011).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct PseudoKleinianPre {
  static constexpr const char* kName = "pseudo_kleinian_pre";
  static constexpr const char* kDoc =
      "the parts before Mandelbulber's pseudo-Kleinian std DE and Mod 2 folds: sphere fold "
      "(min_r2, max_r2, offset, scale), prism fold, rotation, each with its iterations";
  static constexpr int kFloats = 26;
  static constexpr bool kUsesW = false;

  // q: sphere window, min^2, max^2, offset.xyz, scale, de_offset (9); prism window and prism
  // (6); rotation window and matrix (11).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "sphere_fold", false, 0, 250);
    q[2] = a.number("min_r2", 0.25f, -1e6f, 1e6f);
    q[3] = a.number("max_r2", 1.0f, -1e6f, 1e6f);
    put(q + 4, a.vec3("sphere_offset", Vec3f(0.0f)));
    q[7] = a.number("sphere_scale", 1.0f, -1e6f, 1e6f);
    q[8] = a.number("sphere_de_offset", 0.0f, -1e6f, 1e6f);
    part(a, q + 9, "prism", false, 0, 1);
    encodePrism(a, q + 11);
    part(a, q + 15, "rotate", false, 0, 250);
    encodeRotation(a, q + 17, "rotation");
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    if (within(q, i)) {
      sphereFold(z, dr, dot(z, z), F(q[2]), q[3], q + 4);
      z = z * F(q[7]);
      dr = fma(dr, F(::fabsf(q[7])), F(q[8]));
    }
    if (within(q + 9, i)) prism(z, q + 11);
    if (within(q + 15, i)) z = rotate(q + 17, z);
  }
};

}  // namespace rm::mbf
