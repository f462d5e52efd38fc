// Mandelbulber 2's "Benesi - Pine Tree" (its formula 66): Benesi's pine tree map: x -> x^2 - y^2
// - z^2, y -> 2 t y z, z -> t (y^2 - z^2) with t = 2x / sqrt(y^2 + z^2), then the point (times
// a multiplier) added with its y and z swapped, and an optional turn about x; dr 2 r dr + 1 (it
// adds the point itself).
// Source: M. Benesi, "Pine tree", fractalforums.com, 2015; as in Mandelbulber 2.20's
// BenesiPineTreeIteration (src/fractal_formulas.cpp).
#pragma once

#include <cmath>

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct BenesiPineTree {
  static constexpr const char* kName = "benesi_pine_tree";
  static constexpr const char* kDoc =
      "Benesi's pine tree map with the point added (scale per axis, y and z swapped) and a turn "
      "about x (angle, degrees)";
  static constexpr int kFloats = 6;
  static constexpr bool kUsesW = false;

  // q: c scale.xyz, turned?, cos, sin.
  static void encode(StepArgs& a, float* q) {
    piece::put(q, a.vec3("scale", Vec3f(1.0f, 0.0f, 0.0f)));
    const double angle =
        a.number("angle", 0.0f, -3600.0f, 3600.0f) * 3.14159265358979323846 / 180.0;
    q[3] = angle != 0.0 ? 1.0f : 0.0f;
    q[4] = static_cast<float>(std::cos(angle));
    q[5] = static_cast<float>(std::sin(angle));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>& p, int) {
    const Vec3<F> c = p * piece::get<F>(q);
    const Vec3<F> zz = z * z;
    const F r = sqrt(zz.x + zz.y + zz.z);
    dr = fma(r * dr, F(2.0f), F(1.0f));
    const F yz = zz.y + zz.z;
    const F t = select(yz > F(0.0f), F(2.0f) * z.x / sqrt(yz), F(1.0f));
    z = Vec3<F>(zz.x - zz.y - zz.z, F(2.0f) * t * z.y * z.z, t * (zz.y - zz.z));
    z = Vec3<F>(z.x + c.x, z.y + c.z, z.z + c.y);
    if (q[3] != 0.0f) {
      const F cb(q[4]), sb(q[5]);
      z = Vec3<F>(z.x, fma(z.y, cb, z.z * sb), fma(z.y, -sb, z.z * cb));
    }
  }
};

}  // namespace rm::mbf
