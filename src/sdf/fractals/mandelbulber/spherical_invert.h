// Mandelbulber 2's transform "T>Spherical Invert" (its formula 1055): z moved by an offset and
// scaled (dr |scale| dr + 1), then inverted in the unit sphere (dr / |z|^2), or, in its
// conditional form, inverted only inside the fixed radius (by 1 / min where |z|^2 < min, or by
// 1 / (2 min - |z|^2)), then moved back; optional dr tuning (dr de_scale + de_offset).
// Source: Mandelbulber 2.20's TransfSphericalInvIteration (Graeme McLaren,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct SphericalInvert {
  static constexpr const char* kName = "spherical_invert";
  static constexpr const char* kDoc =
      "Mandelbulber's spherical invert transform: offset, scale, inversion (or conditional: "
      "fixed_r2, min_r2, mode 1 or 2), add, de_scale and de_offset";
  static constexpr int kFloats = 13;
  static constexpr bool kUsesW = false;

  // q: offset.xyz, scale, conditional?, fixed^2, min, mode (0 none, 1, 2), add.xyz, de scale,
  // de offset.
  static void encode(StepArgs& a, float* q) {
    piece::put(q, a.vec3("offset", Vec3f(0.0f)));
    q[3] = a.number("scale", 1.0f, -1e6f, 1e6f);
    q[4] = a.flag("conditional", false) ? 1.0f : 0.0f;
    q[5] = a.number("fixed_r2", 1.0f, -1e6f, 1e6f);
    q[6] = a.number("min_r2", 0.0f, -1e6f, 1e6f);
    q[7] = static_cast<float>(a.integer("mode", 0, 0, 2));
    piece::put(q + 8, a.vec3("add", Vec3f(0.0f)));
    q[11] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[12] = a.number("de_offset", 0.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int) {
    const Vec3<F> o = piece::get<F>(q);
    z = (z + o) * F(q[3]);
    dr = fma(dr, F(::fabsf(q[3])), F(1.0f));
    if (q[4] == 0.0f) {
      const F inv = F(1.0f) / dot(z, z);
      z = z * inv;
      dr = dr * inv;
    } else {
      const F rr = dot(z, z);
      z = z + o;
      const F mn(q[6]);
      F m(0.0f);
      if (q[7] == 1.0f) m = select(rr < mn, mn, m);
      if (q[7] == 2.0f) m = select(rr < mn, F(2.0f * q[6]) - rr, m);
      const F k = F(1.0f) / m;
      const MaskOf<F> inside = rr < F(q[5]);
      z = select(inside, z * k, z);
      dr = select(inside, dr * abs(k), dr);
    }
    z = z - (o + piece::get<F>(q + 8));
    dr = fma(dr, F(q[11]), F(q[12]));
  }
};

}  // namespace rm::mbf
