// Mandelbulber 2's transform "T>Rotation Vary V1" (its formula 1036): turns about x, then y, then
// z (degrees), the angles moving from `rotation` to `rotation + vary` over the iterations
// [start, stop) and staying there after.
// Source: Mandelbulber 2.20's TransfRotationVaryV1Iteration (Graeme McLaren,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct RotationVary {
  static constexpr const char* kName = "rotation_vary";
  static constexpr const char* kDoc =
      "Mandelbulber's rotation vary transform: rotation (degrees about x, y, z) plus vary times "
      "the progress through [start, stop)";
  static constexpr int kFloats = 8;
  static constexpr bool kUsesW = false;

  // q: rotation.xyz, vary.xyz (degrees), start, stop.
  static void encode(StepArgs& a, float* q) {
    piece::put(q, a.vec3("rotation", Vec3f(0.0f)));
    piece::put(q + 3, a.vec3("vary", Vec3f(0.0f)));
    q[6] = static_cast<float>(a.integer("start", 250, 0, 1 << 20));
    q[7] = static_cast<float>(a.integer("stop", 250, 0, 1 << 20));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int i) {
    float t = 0.0f;
    const float range = q[7] - q[6], it = static_cast<float>(i);
    if (it >= q[6] && range != 0.0f) t = it < q[7] ? (it - q[6]) / range : 1.0f;
    const float deg = 3.14159265358979f / 180.0f;
    const float ax = (q[0] + q[3] * t) * deg, ay = (q[1] + q[4] * t) * deg,
                az = (q[2] + q[5] * t) * deg;
    const float cx = math::cos(ax), sx = math::sin(ax), cy = math::cos(ay), sy = math::sin(ay),
                cz = math::cos(az), sz = math::sin(az);
    z = Vec3<F>(z.x, fnma(z.z, F(sx), z.y * F(cx)), fma(z.y, F(sx), z.z * F(cx)));
    z = Vec3<F>(fma(z.z, F(sy), z.x * F(cy)), z.y, fnma(z.x, F(sy), z.z * F(cy)));
    z = Vec3<F>(fnma(z.y, F(sz), z.x * F(cz)), fma(z.x, F(sz), z.y * F(cz)), z.z);
  }
};

}  // namespace rm::mbf
