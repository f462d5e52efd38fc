// Mandelbulber 2's "Aexion" (its formula 19): Aexion's quadray set. On the first iteration the
// point and the orbit are taken to quadray coordinates (four components: |x + y + z|,
// |-x - y + z|, |-x + y - z|, |x - y - z|, each plus cadd); every iteration squares in them,
//   (x^2 - y^2 + 2 w z, y^2 - x^2 + 2 w z, z^2 - w^2 + 2 x y, w^2 - z^2 + 2 x y) + c4,
// adding the quadray point itself (Mandelbulber adds no point after it). Its derivative, when
// analytic (the default): (1.1 r + (|z'| / r - 1.1 r) scale) 2 dr + offset, r the radius before.
// The quadray point is a function of the starting point, so it is recomputed each iteration
// rather than kept as Mandelbulber keeps it (aux.c, aux.cw).
// Source: Aexion, "Quadray sets", fractalforums.com, 2010 (msg31458); as in Mandelbulber 2.20's
// AexionIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct Aexion {
  static constexpr const char* kName = "aexion";
  static constexpr const char* kDoc =
      "Mandelbulber's Aexion: Aexion's quadray set (4D, the point in quadray coordinates)";
  static constexpr int kFloats = 4;
  static constexpr bool kUsesW = true;

  // q: cadd, analytic?, scale, offset.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("cadd", -1.3f, -1e6f, 1e6f);
    q[1] = a.flag("analytic", true) ? 1.0f : 0.0f;
    q[2] = a.number("analytic_scale", 1.0f, -1e6f, 1e6f);
    q[3] = a.number("analytic_offset", 1.0f, -1e6f, 1e6f);
  }

  // v in quadray coordinates plus k (x, y, z into a, b, c, d).
  template <class F>
  RM_HD RM_INLINE static void quadray(const Vec3<F>& v, const F& k, F& a, F& b, F& c, F& d) {
    a = abs(v.x + v.y + v.z) + k;
    b = abs(-v.x - v.y + v.z) + k;
    c = abs(-v.x + v.y - v.z) + k;
    d = abs(v.x - v.y - v.z) + k;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& p,
                                    int i) {
    const F r = orbitRadius<kW>(z, w);
    const F k(q[0]);
    F cx, cy, cz, cw;
    quadray(p, k, cx, cy, cz, cw);
    if (i == 0) quadray(Vec3<F>(z), k, z.x, z.y, z.z, w);
    const F wz2 = F(2.0f) * w * z.z, xy2 = F(2.0f) * z.x * z.y;
    const F x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z, w2 = w * w;
    z = Vec3<F>(x2 - y2 + wz2 + cx, y2 - x2 + wz2 + cy, z2 - w2 + xy2 + cz);
    w = w2 - z2 + xy2 + cw;
    if (q[1] != 0.0f) {
      const F rs = max(r, F(1e-30f));
      const F de1 = F(1.1f) * r, de2 = orbitRadius<true>(z, w) / rs;
      dr = fma((de1 + (de2 - de1) * F(q[2])) * F(2.0f), dr, F(q[3]));
    }
  }
};

}  // namespace rm::mbf
