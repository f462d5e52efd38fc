// Mandelbulber 2's "Quaternion 4D" (its formula 79): the quaternion square as Mandelbulber writes
// it, (x^2 - y^2 - z^2 - w^2, xy, xz, w) times a multiplier per component ((1, 2, 2, 0) by
// default: the square's 2xy and 2xz, and w left at 0) plus an offset, then optional turns in
// the six planes of 4D space (xy, yz, xz, xw, yw, zw, by the angles of rotation44a and
// rotation44b, in degrees); dr 2 r dr, r the 4D |z|. The point is added after it.
// Source: Mandelbulber 2.20's Quaternion4dIteration (Graeme McLaren, src/fractal_formulas.cpp),
// after the quaternion Julia sets of Norton (1982) and Hart, Sandin and Kauffman (1989).
#pragma once

#include <cmath>

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct Quaternion4d {
  static constexpr const char* kName = "quaternion4d";
  static constexpr const char* kDoc =
      "Mandelbulber's Quaternion 4D: (x^2 - y^2 - z^2 - w^2, xy, xz, w) times multiplier plus "
      "offset (each with its _w), optional turns in the six planes (rotation44a, rotation44b)";
  static constexpr int kFloats = 23;
  static constexpr bool kUsesW = true;

  // q: multiplier.xyzw, offset.xyzw, rotation window, per plane cos and sin (12), turned?.
  static void encode(StepArgs& a, float* q) {
    piece::put(q, a.vec3("multiplier", Vec3f(1.0f, 2.0f, 2.0f)));
    q[3] = a.number("multiplier_w", 0.0f, -1e6f, 1e6f);
    piece::put(q + 4, a.vec3("offset", Vec3f(0.0f)));
    q[7] = a.number("offset_w", 0.0f, -1e6f, 1e6f);
    piece::part(a, q + 8, "rotate", false, 0, 250);
    const Vec3f ra = a.vec3("rotation44a", Vec3f(0.0f)), rb = a.vec3("rotation44b", Vec3f(0.0f));
    const float angles[6] = {ra.x, ra.y, ra.z, rb.x, rb.y, rb.z};
    bool any = false;
    for (int k = 0; k < 6; ++k) {
      const double t = angles[k] * 3.14159265358979323846 / 180.0;
      q[10 + 2 * k] = angles[k] != 0.0f ? static_cast<float>(std::cos(t)) : 1.0f;
      q[11 + 2 * k] = angles[k] != 0.0f ? static_cast<float>(std::sin(t)) : 0.0f;
      any = any || angles[k] != 0.0f;
    }
    q[22] = any ? 1.0f : 0.0f;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&,
                                    int i) {
    dr = dr * F(2.0f) * piece::radius<kW>(z, w);
    const F nx = fnma(w, w, fnma(z.z, z.z, fnma(z.y, z.y, z.x * z.x)));
    F v[4] = {fma(nx, F(q[0]), F(q[4])), fma(z.x * z.y, F(q[1]), F(q[5])),
              fma(z.x * z.z, F(q[2]), F(q[6])), fma(w, F(q[3]), F(q[7]))};
    if (q[22] != 0.0f && piece::within(q + 8, i)) {
      // Mandelbulber's order: xy, yz, xz, xw, yw, zw; each a' = a c + b s, b' = -a s + b c.
      const int kPlanes[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
      for (int k = 0; k < 6; ++k) {
        const float c = q[10 + 2 * k], s = q[11 + 2 * k];
        if (s == 0.0f && c == 1.0f) continue;
        const F a = v[kPlanes[k][0]], b = v[kPlanes[k][1]];
        v[kPlanes[k][0]] = fma(a, F(c), b * F(s));
        v[kPlanes[k][1]] = fma(a, F(-s), b * F(c));
      }
    }
    z = Vec3<F>(v[0], v[1], v[2]);
    w = v[3];
  }
};

}  // namespace rm::mbf
