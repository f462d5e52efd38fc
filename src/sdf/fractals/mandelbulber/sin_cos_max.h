// Mandelbulber 2's transform "T>Sin And Cos Max" (its formula 1084): each chosen axis replaced by
// the largest of a sine, a cosine and their product of it (each with its period and scale),
// optionally divided by |v| + 1; then a scale (dr |scale| dr), optionally combined with the
// old z (+ z, * z, + |z|, * |z|); optional dr tuning.
// Source: Mandelbulber 2.20's TransfSinAndCosMaxIteration (Graeme McLaren,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct SinCosMax {
  static constexpr const char* kName = "sin_cos_max";
  static constexpr const char* kDoc =
      "Mandelbulber's sin and cos max transform: per axis max(sin, cos, sin cos) (periods and "
      "scales), divide, scale, combine with z (combine 0-4)";
  static constexpr int kFloats = 16;
  static constexpr bool kUsesW = false;

  // q: axis bits, 2 pi / period A.xyz, 2 pi / period B.xyz, sin, cos, product scales, divide?,
  // scale, combine (0 none, 1 +, 2 *, 3 + abs, 4 * abs), de scale, de offset.
  static void encode(StepArgs& a, float* q) {
    int bits = 0;
    bits |= a.flag("x", true) ? 1 : 0;
    bits |= a.flag("y", false) ? 2 : 0;
    bits |= a.flag("z", false) ? 4 : 0;
    q[0] = static_cast<float>(bits);
    const Vec3f pa = a.vec3("sin_period", Vec3f(1.0f)), pb = a.vec3("cos_period", Vec3f(1.0f));
    const double tau = 2.0 * 3.14159265358979323846;
    const float* ap = &pa.x;
    const float* bp = &pb.x;
    for (int k = 0; k < 3; ++k) {
      q[1 + k] = static_cast<float>(tau / ap[k]);
      q[4 + k] = static_cast<float>(tau / bp[k]);
    }
    q[7] = a.number("sin_scale", 1.0f, -1e6f, 1e6f);
    q[8] = a.number("cos_scale", 1.0f, -1e6f, 1e6f);
    q[9] = a.number("product_scale", 1.0f, -1e6f, 1e6f);
    q[10] = a.flag("divide", false) ? 1.0f : 0.0f;
    q[11] = a.number("scale", 1.0f, -1e6f, 1e6f);
    q[12] = static_cast<float>(a.integer("combine", 0, 0, 4));
    q[13] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[14] = a.number("de_offset", 0.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int) {
    const int bits = static_cast<int>(q[0]);
    const Vec3<F> old = z;
    F m[3] = {z.x, z.y, z.z};
    const F o[3] = {z.x, z.y, z.z};
    for (int k = 0; k < 3; ++k) {
      if (!(bits >> k & 1)) continue;
      const F s = sin(o[k] * F(q[1 + k])) * F(q[7]);
      const F c = cos(o[k] * F(q[4 + k])) * F(q[8]);
      m[k] = max(max(s, c), s * c * F(q[9]));
      if (q[10] != 0.0f) m[k] = m[k] / (abs(o[k]) + F(1.0f));
    }
    Vec3<F> r = Vec3<F>(m[0], m[1], m[2]) * F(q[11]);
    dr = dr * F(::fabsf(q[11]));
    switch (static_cast<int>(q[12])) {
      case 1:
        r = r + old;
        break;
      case 2:
        r = r * old;
        break;
      case 3:
        r = r + abs(old);
        break;
      case 4:
        r = r * abs(old);
        break;
      default:
        break;
    }
    z = r;
    dr = fma(dr, F(q[13]), F(q[14]));
  }
};

}  // namespace rm::mbf
