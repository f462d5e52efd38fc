// Pieces several of Mandelbulber 2's formulas share, for the formula steps beside this file: the
// iteration windows of their optional parts, the "tglad" fold and its smoothing, the box and
// spherical folds with Mandelbulber's parameters, the pseudo-Kleinian and prism folds, and a
// rotation by a stored matrix. Each is written as Mandelbulber 2.20 computes it
// (src/fractal_formulas.cpp, Krzysztof Marczak and the Mandelbulber team; the folds' authors are
// named at the formulas that use them).
#pragma once

#include <string>

#include "sdf/fractals/mandelbulber/step_api.h"

namespace rm::mbf::piece {

// An optional part of a formula runs where Mandelbulber's `aux.i >= start && aux.i < stop`: a
// window of two floats, empty for a part that is off. The keys: NAME (on or off, if the part can
// be turned off), NAME_start and NAME_stop (start and stop for a step's own window).
constexpr int kWindow = 2;
inline void range(StepArgs& a, float* q, const std::string& name, int start, int stop,
                  bool on = true) {
  const std::string pre = name.empty() ? name : name + "_";
  const int s = a.integer((pre + "start").c_str(), start, 0, 1 << 20);
  const int e = a.integer((pre + "stop").c_str(), stop, 0, 1 << 20);
  q[0] = on ? static_cast<float>(s) : 0.0f;
  q[1] = on ? static_cast<float>(e) : 0.0f;
}
inline bool part(StepArgs& a, float* q, const std::string& name, bool on, int start, int stop) {
  const bool enabled = a.flag(name.c_str(), on);
  range(a, q, name, start, stop, enabled);
  return enabled;
}
RM_HD inline bool within(const float* q, int i) {
  const float f = static_cast<float>(i);
  return f >= q[0] && f < q[1];
}

inline void put(float* q, Vec3f v) { q[0] = v.x, q[1] = v.y, q[2] = v.z; }
template <class F>
RM_HD RM_INLINE Vec3<F> get(const float* q) {
  return Vec3<F>(F(q[0]), F(q[1]), F(q[2]));
}

// Mandelbulber's sign: -1, 0 or 1.
template <class F>
RM_HD RM_INLINE F sign(const F& v) {
  return select(v > F(0.0f), F(1.0f), select(v < F(0.0f), F(-1.0f), F(0.0f)));
}
template <class F>
RM_HD RM_INLINE void swapIf(const MaskOf<F>& m, F& a, F& b) {
  const F t = a;
  a = select(m, b, a);
  b = select(m, t, b);
}

// The "tglad" fold: |v + l| - |v - l| - v (reflects v beyond +-l back inside).
template <class F>
RM_HD RM_INLINE F tglad(const F& v, float l) {
  return abs(v + F(l)) - abs(v - F(l)) - v;
}

// The smoothing some formulas add after a tglad fold at l: v - sign(v) s a, with a = v^2 / 2l
// inside the limit and (2l - |v|)^2 / 2l between it and 2l.
template <class F>
RM_HD RM_INLINE F soften(const F& v, float l, float s) {
  const F av = abs(v), inv(0.5f / l), len(2.0f * l);
  const F d = len - av;
  const F add =
      select(av < F(l), v * v * inv, select((av > F(l)) & (av < len), d * d * inv, F(0.0f)));
  return v - sign(v) * (add * F(s));
}

// Mandelbulber's box fold of one axis: sign(v) value - v where |v| > limit.
template <class F>
RM_HD RM_INLINE F boxFold(const F& v, float limit, float value) {
  return select(abs(v) > F(limit), sign(v) * F(value) - v, v);
}

// Mandelbulber's spherical fold about an offset, for the radius^2 rr (taken before the offset is
// added): inside min^2 the factor max^2 / min^2, between them max^2 / rr (dr scaled alike).
template <class F>
RM_HD RM_INLINE void sphereFold(Vec3<F>& z, F& dr, const F& rr, const F& minR2, float maxR2,
                                const float* offset) {
  const Vec3<F> o = get<F>(offset);
  const F f = select(rr < minR2, F(maxR2) / minR2, select(rr < F(maxR2), F(maxR2) / rr, F(1.0f)));
  z = (z + o) * f - o;
  dr = dr * f;
}

// Mandelbulber's orderOfXYZ choices (xyz, xzy, yxz, yzx, zxy, zyx): v's components reordered.
template <class F>
RM_HD RM_INLINE Vec3<F> reorder(const Vec3<F>& v, int order) {
  switch (order) {
    case 1:
      return Vec3<F>(v.x, v.z, v.y);
    case 2:
      return Vec3<F>(v.y, v.x, v.z);
    case 3:
      return Vec3<F>(v.y, v.z, v.x);
    case 4:
      return Vec3<F>(v.z, v.x, v.y);
    case 5:
      return Vec3<F>(v.z, v.y, v.x);
    default:
      return v;
  }
}

// Mandelbulber's aux.actualScaleA (the "scale vary" some formulas add to their scale, 0 at the
// start) at iteration i, for a formula that ran at every iteration before and updated it on
// those of its window and of the scale's window `outer` (q: window, vary, base, negate):
// a - v (|a| - base), or -v (|a| - base).
constexpr int kScaleVary = 5;
inline void encodeScaleVary(StepArgs& a, float* q) {
  part(a, q, "scale_vary", false, 0, 250);
  q[2] = a.number("scale_vary_amount", 0.0f, -100.0f, 100.0f);
  q[3] = a.number("scale_vary_base", 1.0f, -100.0f, 100.0f);
  q[4] = a.flag("scale_vary_negate", false) ? 1.0f : 0.0f;
}
RM_HD inline float scaleVary(const float* q, const float* outer, int i) {
  float a = 0.0f;
  if (q[2] == 0.0f) return a;
  for (int j = 0; j < i; ++j) {
    if (!within(q, j) || !within(outer, j)) continue;
    const float v = q[2] * (::fabsf(a) - q[3]);
    a = q[4] != 0.0f ? -v : a - v;
  }
  return a;
}

// The pseudo-Kleinian fold (Knighty's, Fractal Forums 2011): z reflected in the box of half size
// `size` (each axis to 2 clamp(z) - z, the clamp in Mandelbulber's order), then inverted into the
// sphere of radius^2 minR where |z|^2 < minR; dr times the factor plus `tweak`. `pre` scales z
// before the reflection (after the clamp is taken).
template <class F>
RM_HD RM_INLINE F clampMb(const F& v, float c) {
  return select(v < F(-c), F(-c), select(v > F(c), F(c), v));
}
template <class F>
RM_HD RM_INLINE void kleinianFold(Vec3<F>& z, F& dr, const float* size, float minR, float tweak,
                                  float pre = 1.0f) {
  const Vec3<F> t(clampMb(z.x, size[0]), clampMb(z.y, size[1]), clampMb(z.z, size[2]));
  z = t * F(2.0f) - z * F(pre);
  const F k = max(F(minR) / dot(z, z), F(1.0f));
  z = z * k;
  dr = dr * (k + F(tweak));
}
// Its variant with the reflection only beyond the box (each axis to +-2 size - v there).
template <class F>
RM_HD RM_INLINE void kleinianFoldOutside(Vec3<F>& z, F& dr, const float* size, float minR,
                                         float tweak) {
  const auto fold = [](F v, float c) {
    v = select(v > F(c), F(2.0f * c) - v, v);
    return select(v < F(-c), F(-2.0f * c) - v, v);
  };
  z = Vec3<F>(fold(z.x, size[0]), fold(z.y, size[1]), fold(z.z, size[2]));
  const F k = max(F(minR) / dot(z, z), F(1.0f));
  z = z * k;
  dr = dr * (k + F(tweak));
}

// The prism fold of the pseudo-Kleinian formulas, with its gap and scale (q: gap.xyz, scale).
constexpr int kPrism = 4;
inline void encodePrism(StepArgs& a, float* q) {
  put(q, a.vec3("prism_gap", Vec3f(0.0f)));
  q[3] = a.number("prism_scale", 1.0f, -100.0f, 100.0f);
}
template <class F>
RM_HD RM_INLINE void prism(Vec3<F>& z, const float* q) {
  const float kS34 = 0.866025403784438647f, kS3 = 1.73205080756887729f;
  z.y = abs(z.y);
  z.z = abs(z.z);
  const F t = max(F(0.0f), fma(z.x, F(-kS34), z.y * F(0.5f)) * F(q[3]));
  z.x = z.x + t * F(kS3);
  z.y = abs(z.y - t);
  swapIf<F>(z.y > z.z, z.y, z.z);
  z = z - Vec3<F>(F(q[0] * kS34), F(q[1] * 1.5f), F(q[2] * 1.5f));
  swapIf<F>(z.z > z.x, z.z, z.x);
  const MaskOf<F> pos = z.x > F(0.0f);
  z.y = select(pos, max(F(0.0f), z.y), z.y);
  z.z = select(pos, max(F(0.0f), z.z), z.z);
}

// The Menger fold inside some of Mandelbulber's formulas, on an already folded |z|: sorted
// descending, times scale, x and y moved back by 2 offset, z too where it is above 1 (or always).
template <class F>
RM_HD RM_INLINE void mengerFold(Vec3<F>& z, float scale, const float* offset, bool zAbove1) {
  swapIf<F>(z.x < z.y, z.x, z.y);
  swapIf<F>(z.x < z.z, z.x, z.z);
  swapIf<F>(z.y < z.z, z.y, z.z);
  z = z * F(scale);
  z.x = z.x - F(2.0f * offset[0]);
  z.y = z.y - F(2.0f * offset[1]);
  const F moved = z.z - F(2.0f * offset[2]);
  z.z = zAbove1 ? select(z.z > F(1.0f), moved, z.z) : moved;
}

// z times a row-major 3x3 matrix.
template <class F>
RM_HD RM_INLINE Vec3<F> rotate(const float* m, const Vec3<F>& z) {
  return Vec3<F>(fma(F(m[0]), z.x, fma(F(m[1]), z.y, F(m[2]) * z.z)),
                 fma(F(m[3]), z.x, fma(F(m[4]), z.y, F(m[5]) * z.z)),
                 fma(F(m[6]), z.x, fma(F(m[7]), z.y, F(m[8]) * z.z)));
}
// A rotation key (Euler angles in degrees, as Mandelbulber's) into q[0..9).
constexpr int kRotation = 9;
inline void encodeRotation(StepArgs& a, float* q, const char* key) {
  const auto m = mandelbulberRotation(a.vec3(key, Vec3f(0.0f)));
  for (int k = 0; k < 9; ++k) q[k] = m[static_cast<size_t>(k)];
}

// The sphere inversion some formulas offer at their first iteration (q: window, offset, radius^2,
// add, de_offset): z + offset inverted in the sphere of radius^2 r2, then moved by add - offset.
// Returns whether it ran, with its factor in f (the formulas scale dr by it differently).
constexpr int kFirstInversion = 10;
inline void encodeFirstInversion(StepArgs& a, float* q) {
  q[0] = 0.0f, q[1] = a.flag("inversion", false) ? 1.0f : 0.0f;
  put(q + 2, a.vec3("inversion_offset", Vec3f(0.0f)));
  q[5] = a.number("inversion_radius2", 1.0f, -1e6f, 1e6f);
  put(q + 6, a.vec3("inversion_add", Vec3f(0.0f)));
  q[9] = a.number("inversion_de_offset", 0.0f, -1e6f, 1e6f);
}
template <class F>
RM_HD RM_INLINE bool firstInversion(const float* q, Vec3<F>& z, F& f, int i) {
  if (!within(q, i)) return false;
  const Vec3<F> o = get<F>(q + 2);
  z = z + o;
  f = F(q[5]) / dot(z, z);
  z = z * f + (get<F>(q + 6) - o);
  return true;
}

// |z| with the fourth component where the orbit has one (Mandelbulber's aux.r at a formula's
// start: the length of its 4D z).
template <bool kW, class F>
RM_HD RM_INLINE F radius(const Vec3<F>& z, const F& w) {
  return sqrt(kW ? fma(w, w, dot(z, z)) : dot(z, z));
}
// atan and asin from the lane functions (math.h has atan2 and acos).
template <class F>
RM_HD RM_INLINE F atan1(const F& t) {
  return atan2(t, F(1.0f));
}
template <class F>
RM_HD RM_INLINE F asin1(const F& x) {
  return F(math::kHalfPi) - acos(x);
}

}  // namespace rm::mbf::piece
