// Mandelbulber 2's "Mandelbox" (its formula 8): Tom Lowe's Mandelbox with Mandelbulber's
// parameters: a box fold at a folding limit onto a folding value (z -> +-value - z where
// |z| > limit), a sphere fold about an offset, a main rotation, and the scale; the derivative as
// Mandelbulber keeps it, dr |scale| + 1 (the 1 for the point it adds after).
// Source: Tom Lowe, "Amazing fractal", fractalforums.com, 2010; the parameters and their order as
// in Mandelbulber 2.20's MandelboxIteration (Krzysztof Marczak, src/fractal_formulas.cpp).
// Its per-axis fold rotations (mandelbox_rotations_enabled) are not reproduced: the importer says
// so when a file turns them on.
#pragma once

#include "sdf/fractals/mandelbulber/step_api.h"

namespace rm::mbf {

struct Mandelbox {
  static constexpr const char* kName = "mandelbox";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbox: box fold (limit, value), sphere fold (min and fixed radius, "
      "about an offset), rotation, scale";
  static constexpr int kFloats = 20;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  // q: scale, limit, value, min^2, fixed^2, fixed^2 / min^2, offset.xyz, rotated?, 9 rotation.
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("scale", 2.0f, -100.0f, 100.0f);
    q[1] = a.number("folding_limit", 1.0f, 0.0f, 1e6f);
    q[2] = a.number("folding_value", 2.0f, -1e6f, 1e6f);
    const float mn = a.number("min_radius", 0.5f, 0.0f, 1e6f);
    const float fx = a.number("fixed_radius", 1.0f, 0.0f, 1e6f);
    if (mn <= 0.0f || fx <= 0.0f) a.fail("min_radius and fixed_radius must be above 0");
    if (fx / mn > 1e3f) a.fail("fixed_radius / min_radius at most 1000");
    q[3] = mn * mn, q[4] = fx * fx, q[5] = q[4] / q[3];
    const Vec3f o = a.vec3("offset", Vec3f(0.0f));
    q[6] = o.x, q[7] = o.y, q[8] = o.z;
    const Vec3f r = a.vec3("rotation", Vec3f(0.0f));
    q[9] = (r.x != 0.0f || r.y != 0.0f || r.z != 0.0f) ? 1.0f : 0.0f;
    const auto m = mandelbulberRotation(r);
    for (int k = 0; k < 9; ++k) q[10 + k] = m[static_cast<size_t>(k)];
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const F lim(q[1]), val(q[2]);
    const auto fold = [&](const F& v) {
      return select(v > lim, val - v, select(v < -lim, -val - v, v));
    };
    z = Vec3<F>(fold(z.x), fold(z.y), fold(z.z));
    const F r2 = kW ? fma(w, w, dot(z, z)) : dot(z, z);
    const Vec3<F> o{F(q[6]), F(q[7]), F(q[8])};
    const F f =
        select(r2 < F(q[3]), F(q[5]), select(r2 < F(q[4]), F(q[4]) / max(r2, F(1e-30f)), F(1.0f)));
    z = (z + o) * f - o;
    if (kW) w = w * f;
    dr = dr * f;
    if (q[9] != 0.0f)
      z = Vec3<F>(fma(F(q[10]), z.x, fma(F(q[11]), z.y, F(q[12]) * z.z)),
                  fma(F(q[13]), z.x, fma(F(q[14]), z.y, F(q[15]) * z.z)),
                  fma(F(q[16]), z.x, fma(F(q[17]), z.y, F(q[18]) * z.z)));
    z = z * F(q[0]);
    if (kW) w = w * F(q[0]);
    dr = fma(dr, F(::fabsf(q[0])), F(1.0f));
  }
};

}  // namespace rm::mbf
