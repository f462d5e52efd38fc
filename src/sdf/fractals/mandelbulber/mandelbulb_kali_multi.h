// Mandelbulber 2's "Mandelbulb - Kali Multi" (its formula 93): Kali's Mandelbulb variant with
// Mandelbulber's "multi" choices: optional abs of axes, the angles taken from the reordered
// components (acos or asin of v.x / r, atan or atan2 of v.y, v.z), a first turn at radius r, the
// angles taken again (optionally in another order), then the power map with angle scales and
// sine or cosine forms; dr r^(n-1) n dr + 1 (or Mandelbulber's tuned form), and an optional
// addition of the reordered point.
// Source: Kali, "Mandelbulb variations", fractalforums.com, 2011; as in Mandelbulber 2.20's
// MandelbulbKaliMultiIteration (Graeme McLaren and the Mandelbulber team,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct MandelbulbKaliMulti {
  static constexpr const char* kName = "mandelbulb_kali_multi";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbulb Kali multi: power, orders and acos/asin, atan/atan2 choices, "
      "sine or cosine forms, angle offsets and scales, optional abs and add of the point";
  static constexpr int kFloats = 24;
  static constexpr bool kUsesW = false;

  // q: abs bits, order, order2 (-1: the first), asin?, atan2?, asin2?, atan2_2?, beta offset,
  // alpha offset, power, theta scale, phi scale, sine first?, sine second?, beta offset 2, de
  // power offset, de scale, de offset, add?, add order, add scale.xyz.
  static void encode(StepArgs& a, float* q) {
    int bits = 0;
    bits |= a.flag("abs_x", false) ? 1 : 0;
    bits |= a.flag("abs_y", false) ? 2 : 0;
    bits |= a.flag("abs_z", false) ? 4 : 0;
    q[0] = static_cast<float>(bits);
    q[1] = static_cast<float>(a.integer("order", 0, 0, 5));
    q[2] = static_cast<float>(a.integer("order2", -1, -1, 5));
    q[3] = a.flag("asin", false) ? 1.0f : 0.0f;
    q[4] = a.flag("atan2", false) ? 1.0f : 0.0f;
    q[5] = a.flag("asin2", false) ? 1.0f : 0.0f;
    q[6] = a.flag("atan2_2", false) ? 1.0f : 0.0f;
    const float deg = 3.14159265358979f / 180.0f;
    q[7] = a.number("beta_offset", 0.0f, -3600.0f, 3600.0f) * deg;
    q[8] = a.number("alpha_offset", 0.0f, -3600.0f, 3600.0f) * deg;
    q[9] = a.number("power", 8.0f, -100.0f, 100.0f);
    q[10] = a.number("theta_scale", 1.0f, -100.0f, 100.0f);
    q[11] = a.number("phi_scale", 1.0f, -100.0f, 100.0f);
    q[12] = a.flag("sine_first", false) ? 1.0f : 0.0f;
    q[13] = a.flag("sine", false) ? 1.0f : 0.0f;
    q[14] = a.number("beta_offset2", 0.0f, -3600.0f, 3600.0f) * deg;
    q[15] = a.number("de_power_offset", 1.0f, -100.0f, 100.0f);
    q[16] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[17] = a.number("de_offset", 1.0f, -1e6f, 1e6f);
    q[18] = a.flag("add_c", false) ? 1.0f : 0.0f;
    q[19] = static_cast<float>(a.integer("add_c_order", 0, 0, 5));
    piece::put(q + 20, a.vec3("add_c_scale", Vec3f(1.0f)));
  }

  // The spherical form r (sin th cos ph, sin ph sin th, cos th), or with sine the other one.
  template <class F>
  RM_HD RM_INLINE static Vec3<F> spherical(const F& r, const F& th, const F& ph, bool sine) {
    if (sine) {
      const F ct = cos(th);
      return Vec3<F>(ct * sin(ph), cos(ph) * ct, sin(th)) * r;
    }
    const F st = sin(th);
    return Vec3<F>(st * cos(ph), sin(ph) * st, cos(th)) * r;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>& c,
                                    int) {
    using namespace piece;
    const int bits = static_cast<int>(q[0]);
    if (bits & 1) z.x = abs(z.x);
    if (bits & 2) z.y = abs(z.y);
    if (bits & 4) z.z = abs(z.z);
    const F r = radius<kW>(z, w);
    const int order = static_cast<int>(q[1]);
    Vec3<F> v = reorder(z, order);
    const auto polar = [&](const F& x, bool useAsin) {
      return useAsin ? asin1(x / r) : acos(x / r);
    };
    const auto azimuth = [&](const Vec3<F>& u, bool useAtan2) {
      return useAtan2 ? atan2(u.y, u.z) : atan1(u.y / u.z);
    };
    F th = F(q[7]) + polar(v.x, q[3] != 0.0f);
    F ph = F(q[8]) + azimuth(v, q[4] != 0.0f);
    th = th * F(q[9] * q[10]);
    z = spherical(r, th, ph, q[12] != 0.0f);
    const bool second = q[2] >= 0.0f;
    v = reorder(z, second ? static_cast<int>(q[2]) : order);
    const bool asin2 = second ? q[5] != 0.0f : q[3] != 0.0f;
    const bool atan22 = second ? q[6] != 0.0f : q[4] != 0.0f;
    // Mandelbulber: acos replaces the angle, asin adds to it.
    th = asin2 ? th + polar(v.x, true) + F(q[14]) : polar(v.x, false) + F(q[14]);
    ph = ph + azimuth(v, atan22);
    ph = ph * F(q[9] * q[11] * 0.5f);
    const F rn1 = pow(r, F(q[9] - q[15]));
    z = spherical(pow(r, F(q[9])), th, ph, q[13] != 0.0f);
    dr = fma(rn1 * dr, F(q[9] * q[16]), F(q[17]));
    if (q[18] != 0.0f) z = z + reorder(c, static_cast<int>(q[19])) * get<F>(q + 20);
  }
};

}  // namespace rm::mbf
