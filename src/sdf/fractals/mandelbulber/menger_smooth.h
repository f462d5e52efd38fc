// Mandelbulber 2's "Menger - Smooth" (its formula 113): the Menger sponge with its folds
// smoothed (abs as sqrt(v^2 + s), each sort swap as a soft min/max with sqrt(t^2 + s)), the
// z offset smoothed too, then the scale about the offsets; dr scale dr. An optional rotation and
// Mandelbulber's final mix (z scale1 plus z times offsetA at iteration intA and offsetB at intB).
// Source: Knighty and DarkBeam, "Smooth Menger", fractalforums.com, 2012; as in Mandelbulber
// 2.20's MengerSmoothIteration (src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct MengerSmooth {
  static constexpr const char* kName = "menger_smooth";
  static constexpr const char* kDoc =
      "Knighty and DarkBeam's smooth Menger fold: scale, offset (x, y, z), smoothing; optional "
      "rotation and final mix";
  static constexpr int kFloats = 26;
  static constexpr bool kUsesW = false;

  // q: scale, smoothing, offset.xyz, rotation window and matrix (11), mix?, scale1, intA, a,
  // intB, b, (s - 1), (s - 1) / s, spare.
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    q[0] = a.number("scale", 3.0f, -100.0f, 100.0f);
    q[1] = a.number("smoothing", 0.005f, 0.0f, 1e6f);
    put(q + 2, a.vec3("offset", Vec3f(1.0f, 1.0f, 0.5f)));
    part(a, q + 5, "rotate", false, 0, 250);
    encodeRotation(a, q + 7, "rotation");
    q[16] = a.flag("mix", false) ? 1.0f : 0.0f;
    q[17] = a.number("mix_scale", 1.0f, -1e6f, 1e6f);
    q[18] = static_cast<float>(a.integer("mix_iteration_a", 0, 0, 1 << 20));
    q[19] = a.number("mix_a", 0.0f, -1e6f, 1e6f);
    q[20] = static_cast<float>(a.integer("mix_iteration_b", 0, 0, 1 << 20));
    q[21] = a.number("mix_b", 0.0f, -1e6f, 1e6f);
    q[22] = q[0] - 1.0f;
    q[23] = static_cast<float>((static_cast<double>(q[0]) - 1.0) / q[0]);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    const F s(q[1]);
    z = Vec3<F>(sqrt(fma(z.x, z.x, s)), sqrt(fma(z.y, z.y, s)), sqrt(fma(z.z, z.z, s)));
    const auto soft = [&](F& a, F& b) {
      F t = a - b;
      t = F(0.5f) * (t - sqrt(fma(t, t, s)));
      a = a - t;
      b = b + t;
    };
    soft(z.x, z.y);
    soft(z.x, z.z);
    soft(z.y, z.z);
    const F cz(q[4] * q[23]);
    z.z = z.z - cz;
    z.z = -sqrt(fma(z.z, z.z, s));
    z.z = z.z + cz;
    z = Vec3<F>(fms(F(q[0]), z.x, F(q[2] * q[22])), fms(F(q[0]), z.y, F(q[3] * q[22])),
                F(q[0]) * z.z);
    dr = dr * F(q[0]);
    if (piece::within(q + 5, i)) z = piece::rotate(q + 7, z);
    if (q[16] != 0.0f) {
      const float k = q[17] + (static_cast<float>(i) == q[18] ? q[19] : 0.0f) +
                      (static_cast<float>(i) == q[20] ? q[21] : 0.0f);
      z = z * F(k);
      dr = dr * F(q[17]);
    }
  }
};

}  // namespace rm::mbf
