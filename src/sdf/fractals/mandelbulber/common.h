// Pieces that Mandelbulber 2's formulas share, for the formula steps in this folder: the orbit's
// radius as Mandelbulber's aux.r (the fourth component included, as its CVector4 length), a
// stored 3x3 rotation applied to the orbit, Mandelbulber's box fold of one component, its
// latitude angle asin(z / r), a rotation and the bulbs' keys for encode(), and the Mandelbox's
// sphere fold, rotation and scale as its variants share them.
#pragma once

#include <math.h>

#include "sdf/fractals/mandelbulber/step_api.h"

namespace rm::mbf {

template <bool kW, class F>
RM_HD RM_INLINE F orbitRadius(const Vec3<F>& z, const F& w) {
  return sqrt(kW ? fma(w, w, dot(z, z)) : dot(z, z));
}

// The trigonometric bulbs' radius r (kept from 0, returned) and r^n (into rn), with the derivative
// as Mandelbulber keeps it for them: dr -> r^(n-1) n dr + 1.
template <bool kW, class F>
RM_HD RM_INLINE F powerRadius(float n, const Vec3<F>& z, const F& w, F& dr, F& rn) {
  const F r = max(orbitRadius<kW>(z, w), F(1e-30f));
  const F rp = pow(r, F(n - 1.0f));
  dr = fma(rp * dr, F(n), F(1.0f));
  rn = rp * r;
  return r;
}

// m: 9 floats, row-major (z = M z; the fourth component is left alone, as Mandelbulber's
// RotateVector does).
template <class F>
RM_HD RM_INLINE Vec3<F> turned(const float* m, const Vec3<F>& z) {
  return Vec3<F>(fma(F(m[0]), z.x, fma(F(m[1]), z.y, F(m[2]) * z.z)),
                 fma(F(m[3]), z.x, fma(F(m[4]), z.y, F(m[5]) * z.z)),
                 fma(F(m[6]), z.x, fma(F(m[7]), z.y, F(m[8]) * z.z)));
}

// v -> +-value - v where |v| > limit (Mandelbulber's sign(v) * value - v).
template <class F>
RM_HD RM_INLINE F foldOnto(const F& v, const F& limit, const F& value) {
  return select(v > limit, value - v, select(v < -limit, -value - v, v));
}

// asin(s) for s in [-1, 1].
template <class F>
RM_HD RM_INLINE F asinOf(const F& s) {
  return F(math::kHalfPi) - acos(clamp(s, F(-1.0f), F(1.0f)));
}

// Degrees to radians, as Mandelbulber turns its angle offsets.
inline float radians(float degrees) {
  return static_cast<float>(degrees * (3.14159265358979323846 / 180.0));
}

// The trigonometric bulbs' keys: q[0] power, q[1] alpha and q[2] beta angle offsets (radians).
inline void encodeBulb(StepArgs& a, float* q) {
  q[0] = a.number("power", 9.0f, -64.0f, 64.0f);
  q[1] = radians(a.number("alpha_angle_offset", 0.0f, -1e4f, 1e4f));
  q[2] = radians(a.number("beta_angle_offset", 0.0f, -1e4f, 1e4f));
}

// The steps without keys.
struct NoKeys {
  static constexpr int kFloats = 0;
  static void encode(StepArgs&, float*) {}
};

// Writes a rotation by Euler angles in degrees into q[0..9) (mandelbulberRotation's order);
// returns whether it turns at all (all angles 0: the steps skip it).
inline bool storeRotation(float* q, Vec3f degrees) {
  const auto m = mandelbulberRotation(degrees);
  for (int k = 0; k < 9; ++k) q[k] = m[static_cast<size_t>(k)];
  return degrees.x != 0.0f || degrees.y != 0.0f || degrees.z != 0.0f;
}

// The Mandelbox's second half (Mandelbulber's MandelboxIteration after the box fold, shared by its
// variants): the sphere fold about an offset, the main rotation, the scale, and the derivative
// dr |scale| + 1. Its floats, where the steps keep them: q[0] scale, q[3] min^2, q[4] fixed^2,
// q[5] fixed^2 / min^2, q[6..9) offset, q[9] rotated?, q[10..19) rotation.
inline void encodeSphereScale(StepArgs& a, float* q) {
  q[0] = a.number("scale", 2.0f, -100.0f, 100.0f);
  const float mn = a.number("min_radius", 0.5f, 0.0f, 1e6f);
  const float fx = a.number("fixed_radius", 1.0f, 0.0f, 1e6f);
  // A min_radius of 0 (as some of Mandelbulber's examples have) leaves the inner, constant part
  // of the fold out: Mandelbulber's r^2 < 0 is never true; the factor is then fixed^2 / r^2
  // down to the centre, as there.
  if (mn > 0.0f && fx / mn > 1e3f) a.fail("fixed_radius / min_radius at most 1000");
  q[3] = mn * mn, q[4] = fx * fx, q[5] = mn > 0.0f ? q[4] / q[3] : 0.0f;
  const Vec3f o = a.vec3("offset", Vec3f(0.0f));
  q[6] = o.x, q[7] = o.y, q[8] = o.z;
  q[9] = storeRotation(q + 10, a.vec3("rotation", Vec3f(0.0f))) ? 1.0f : 0.0f;
}

// r2: the squared radius the sphere fold tests (the formulas differ in whether w is in it).
template <bool kW, class F>
RM_HD RM_INLINE void sphereFoldScale(const float* q, Vec3<F>& z, F& w, F& dr, const F& r2) {
  const Vec3<F> o{F(q[6]), F(q[7]), F(q[8])};
  const F f =
      select(r2 < F(q[3]), F(q[5]), select(r2 < F(q[4]), F(q[4]) / max(r2, F(1e-30f)), F(1.0f)));
  z = (z + o) * f - o;
  if (kW) w = w * f;
  dr = dr * f;
  if (q[9] != 0.0f) z = turned(q + 10, z);
  z = z * F(q[0]);
  if (kW) w = w * F(q[0]);
  dr = fma(dr, F(::fabsf(q[0])), F(1.0f));
}

}  // namespace rm::mbf
