// The additions of the point some of Mandelbulber 2's formulas make inside themselves (their
// "addCpixel" and "invert c" parts, as in Amazing Surf Mod 2): the point c with its components
// reordered (Mandelbulber's orderOfXYZ), optionally rotated, times a scale per axis; and the
// point scaled per axis and inverted in the unit sphere. Neither changes the derivative (the
// formula's own +1 stands for it).
// Source: Mandelbulber 2.20's AmazingSurfMod2Iteration (Graeme McLaren and the Mandelbulber team,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct AddCPermuted {
  static constexpr const char* kName = "add_c_permuted";
  static constexpr const char* kDoc =
      "Mandelbulber's in-formula additions of the point: reordered (order 0-5), rotated, scaled "
      "per axis; and the scaled point inverted in the unit sphere (invert)";
  static constexpr int kFloats = 22;
  static constexpr bool kUsesW = false;

  // q: add window, order, scale.xyz (6); rotation window and matrix (11); invert window and
  // scale.xyz (5).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "add", true, 0, 250);
    q[2] = static_cast<float>(a.integer("add_order", 0, 0, 5));
    put(q + 3, a.vec3("add_scale", Vec3f(1.0f)));
    part(a, q + 6, "rotate", false, 0, 250);
    encodeRotation(a, q + 8, "rotation");
    part(a, q + 17, "invert", false, 0, 250);
    put(q + 19, a.vec3("invert_scale", Vec3f(1.0f)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>& c, int i) {
    using namespace piece;
    if (within(q, i)) {
      Vec3<F> t = reorder(c, static_cast<int>(q[2]));
      if (within(q + 6, i)) t = rotate(q + 8, t);
      z = z + t * get<F>(q + 3);
    }
    if (within(q + 17, i)) {
      const Vec3<F> t = c * get<F>(q + 19);
      z = z + t * (F(1.0f) / dot(t, t));
    }
  }
};

}  // namespace rm::mbf
