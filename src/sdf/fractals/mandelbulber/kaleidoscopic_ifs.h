// Mandelbulber 2's "Kaleidoscopic IFS" (its formula 10), in two steps: `ifs_fold`, one of its
// nine fold planes (the orbit turned by the plane's own rotation, then reflected across the
// plane dot(z, n) = distance where it is below it, the reflection times the plane's intensity),
// and `kaleidoscopic_ifs`, what follows the planes: the main rotation about the offset, the edge
// folds (z -> e - |e - z| per axis with e > 0), the scale about the offset (in Menger sponge mode
// the third axis only where it is above half the shift) and the derivative times |scale|, with
// no 1 added. Mandelbulber's abs per axis before the planes is the `abs_fold` step. Both
// rotations take Mandelbulber's IFS angles (its SetRotation3: the x angle about z first, then y
// about y, then the z angle about x).
// Source: Knighty, "Kaleidoscopic (escape time) IFS", fractalforums.com, 2010; the parameters and
// their order as in Mandelbulber 2.20's KaleidoscopicIfsIteration (Krzysztof Marczak,
// src/fractal_formulas.cpp).
#pragma once

#include <math.h>

#include <cmath>

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

// Mandelbulber's IFS rotation angles in mandelbulberRotation's order.
inline Vec3f ifsAngles(Vec3f a) { return Vec3f(a.z, a.y, a.x); }

struct IfsFold {
  static constexpr const char* kName = "ifs_fold";
  static constexpr const char* kDoc =
      "one fold plane of Mandelbulber's kaleidoscopic IFS: its rotation, then the reflection "
      "across dot(z, n) = distance where below, times the intensity";
  static constexpr int kFloats = 15;
  static constexpr bool kUsesW = false;

  // q: rotated?, 9 rotation, unit normal.xyz, distance, 2 intensity.
  static void encode(StepArgs& a, float* q) {
    q[0] = storeRotation(q + 1, ifsAngles(a.vec3("rotation", Vec3f(0.0f)))) ? 1.0f : 0.0f;
    const Vec3f n = a.vec3("direction", Vec3f(1.0f, 0.0f, 0.0f));
    const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    if (!(len > 0.0)) a.fail("direction must not be 0");
    q[10] = static_cast<float>(n.x / len), q[11] = static_cast<float>(n.y / len);
    q[12] = static_cast<float>(n.z / len);
    q[13] = a.number("distance", 0.0f, -1e6f, 1e6f);
    q[14] = 2.0f * a.number("intensity", 1.0f, -100.0f, 100.0f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int) {
    if (q[0] != 0.0f) z = turned(q + 1, z);
    const Vec3<F> n{F(q[10]), F(q[11]), F(q[12])};
    const F d = dot(z, n) - F(q[13]);
    z = select(d < F(0.0f), z - n * (d * F(q[14])), z);
  }
};

struct KaleidoscopicIfs {
  static constexpr const char* kName = "kaleidoscopic_ifs";
  static constexpr const char* kDoc =
      "Mandelbulber's kaleidoscopic IFS after its fold planes: rotation about the offset, edge "
      "folds, scale about the offset (Menger sponge mode)";
  static constexpr int kFloats = 21;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  // q: scale, offset.xyz, offset (scale - 1).xyz, edge.xyz, menger?, rotated?, 9 rotation.
  static void encode(StepArgs& a, float* q) {
    const float s = a.number("scale", 2.0f, -100.0f, 100.0f);
    const Vec3f o = a.vec3("offset", Vec3f(1.0f, 0.0f, 0.0f));
    q[0] = s;
    q[1] = o.x, q[2] = o.y, q[3] = o.z;
    q[4] = static_cast<float>(double(o.x) * (double(s) - 1.0));
    q[5] = static_cast<float>(double(o.y) * (double(s) - 1.0));
    q[6] = static_cast<float>(double(o.z) * (double(s) - 1.0));
    const Vec3f e = a.vec3("edge", Vec3f(0.0f));
    q[7] = e.x, q[8] = e.y, q[9] = e.z;
    q[10] = a.flag("menger_sponge_mode", false) ? 1.0f : 0.0f;
    q[11] = storeRotation(q + 12, ifsAngles(a.vec3("rotation", Vec3f(0.0f)))) ? 1.0f : 0.0f;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    const Vec3<F> o{F(q[1]), F(q[2]), F(q[3])};
    if (q[11] != 0.0f) z = turned(q + 12, z - o) + o;
    if (q[7] > 0.0f) z.x = F(q[7]) - abs(F(q[7]) - z.x);
    if (q[8] > 0.0f) z.y = F(q[8]) - abs(F(q[8]) - z.y);
    if (q[9] > 0.0f) z.z = F(q[9]) - abs(F(q[9]) - z.z);
    const F s(q[0]);
    z = z * s;
    if (kW) w = w * s;
    const Vec3<F> k{F(q[4]), F(q[5]), F(q[6])};
    if (q[10] != 0.0f)
      z = Vec3<F>(z.x - k.x, z.y - k.y, select(z.z > F(0.5f) * k.z, z.z - k.z, z.z));
    else
      z = z - k;
    dr = dr * F(::fabsf(q[0]));
  }
};

}  // namespace rm::mbf
