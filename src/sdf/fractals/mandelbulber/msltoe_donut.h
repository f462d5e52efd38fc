// Mandelbulber 2's "Msltoe - Donut" (its formula 82): msltoe's donut: outside the ring's tube the
// point is turned into the nearest of `number` sectors about z, moved to the tube's centre line
// and scaled (x, z, y swapped in), inside it divided by the tube's implicit value. No
// derivative: Mandelbulber estimates it by the gradient (delta DE).
// Source: msltoe, "Donut fractal", fractalforums.com, 2013; as in Mandelbulber 2.20's
// MsltoeDonutIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct MsltoeDonut {
  static constexpr const char* kName = "msltoe_donut";
  static constexpr const char* kDoc =
      "msltoe's donut: ring_radius, ring_thickness, number of sectors, factor (use gradient: "
      "true)";
  static constexpr int kFloats = 5;
  static constexpr bool kUsesW = false;

  // q: ring radius, thickness^2, sector angle, 1 / sector angle, factor.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("ring_radius", 1.0f, -1e6f, 1e6f);
    const float t = a.number("ring_thickness", 0.1f, -1e6f, 1e6f);
    q[1] = t * t;
    const float n = a.number("number", 9.0f, -1e6f, 1e6f);
    if (n == 0.0f) a.fail("number must not be 0");
    const double sector = 2.0 * 3.14159265358979323846 / n;
    q[2] = static_cast<float>(sector);
    q[3] = static_cast<float>(1.0 / sector);
    q[4] = a.number("factor", 3.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int) {
    const F rxy = sqrt(fma(z.x, z.x, z.y * z.y));
    const F r2 = F(q[0]) - rxy;
    const F t = fma(r2, r2, z.z * z.z) - F(q[1]);
    const F th = atan2(z.y, z.x) * F(q[3]);
    const F rounded = piece::sign(th) * floor(abs(th) + F(0.5f));  // C's round
    const F th2 = rounded * F(q[2]);
    const F c1 = cos(th2), s1 = sin(th2);
    const F x1 = fma(c1, z.x, s1 * z.y) - F(q[0]);
    const F y1 = fnma(s1, z.x, c1 * z.y);
    const Vec3<F> outside = Vec3<F>(x1, z.z, y1) * F(q[4]);
    z = select(t > F(0.03f), outside, z * (F(1.0f) / t));
  }
};

}  // namespace rm::mbf
