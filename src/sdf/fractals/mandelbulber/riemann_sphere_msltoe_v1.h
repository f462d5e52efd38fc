// Mandelbulber 2's "Riemann - Sphere Msltoe V1" (its formula 71): msltoe's Riemann sphere map: z
// scaled onto the sphere of radius `scale`, projected stereographically from its pole onto the
// plane (x, y), the height (r - 1.5) (1 + x^2 + y^2), optionally rotated, x and y wrapped into
// [-1/2, 1/2), then scaled per axis and moved; dr 4 scale |z'| / r dr, then times de_scale plus
// de_offset (as Mandelbulber keeps it, where its analytic estimate is on).
// Source: msltoe, "Riemann sphere fractals", fractalforums.com, 2012; as in Mandelbulber 2.20's
// RiemannSphereMsltoeV1Iteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct RiemannSphereMsltoeV1 {
  static constexpr const char* kName = "riemann_sphere_msltoe_v1";
  static constexpr const char* kDoc =
      "msltoe's Riemann sphere map (scale, optional rotation, multiplier per axis, offset), "
      "Mandelbulber's V1";
  static constexpr int kFloats = 20;
  static constexpr bool kUsesW = false;

  // q: scale, rotated?, matrix (9), multiplier.xyz, offset.xyz, derivative?, de scale, offset.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("scale", 1.0f, -1e6f, 1e6f);
    q[1] = a.flag("rotate", false) ? 1.0f : 0.0f;
    piece::encodeRotation(a, q + 2, "rotation");
    piece::put(q + 11, a.vec3("multiplier", Vec3f(4.0f, 4.0f, 1.0f)));
    piece::put(q + 14, a.vec3("offset", Vec3f(0.0f)));
    q[17] = a.flag("derivative", true) ? 1.0f : 0.0f;
    q[18] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[19] = a.number("de_offset", 1.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const F r = piece::radius<kW>(z, w);
    z = z * (F(q[0]) / r);
    const F k = F(1.0f) / (F(1.0f) - z.z);
    Vec3<F> t(z.x * k, z.y * k, F(0.0f));
    t.z = (r - F(1.5f)) * (F(1.0f) + fma(t.x, t.x, t.y * t.y));
    if (q[1] != 0.0f) t = piece::rotate(q + 2, t);
    t.x = t.x - floor(t.x + F(0.5f));
    t.y = t.y - floor(t.y + F(0.5f));
    z = t * piece::get<F>(q + 11) + piece::get<F>(q + 14);
    if (q[17] != 0.0f) {
      dr = dr * (F(4.0f * q[0]) * length(z) / r);
      dr = fma(dr, F(q[18]), F(q[19]));
    }
  }
};

}  // namespace rm::mbf
