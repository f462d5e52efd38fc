// Small 3-vector and 3x3 matrix templated on the lane type; used by every kernel. Always
// inlined: a call for a packet's vector passes it through memory, and GCC's inliner leaves these
// as calls once a file's budget for growth is spent.
#pragma once

#include "core/lanes.h"

namespace rm {

template <class F>
struct Vec3 {
  F x, y, z;
  Vec3() = default;  // trivial, so plain-data structs holding a Vec3 stay trivial
  RM_HD Vec3(F a, F b, F c) : x(a), y(b), z(c) {}
  RM_HD explicit Vec3(F s) : x(s), y(s), z(s) {}
  // Broadcast a scalar vector into any lane type.
  template <class G>
  RM_HD static Vec3 from(const Vec3<G>& v) {
    return Vec3(F(v.x), F(v.y), F(v.z));
  }
  RM_HD RM_INLINE static Vec3 load(const float* p) { return Vec3(F(p[0]), F(p[1]), F(p[2])); }

  RM_HD RM_INLINE Vec3 operator+(const Vec3& o) const { return Vec3(x + o.x, y + o.y, z + o.z); }
  RM_HD RM_INLINE Vec3 operator-(const Vec3& o) const { return Vec3(x - o.x, y - o.y, z - o.z); }
  RM_HD RM_INLINE Vec3 operator*(const Vec3& o) const { return Vec3(x * o.x, y * o.y, z * o.z); }
  RM_HD RM_INLINE Vec3 operator*(F s) const { return Vec3(x * s, y * s, z * s); }
  RM_HD RM_INLINE Vec3 operator/(F s) const { return *this * (F(1.0f) / s); }
  RM_HD RM_INLINE Vec3 operator-() const { return Vec3(-x, -y, -z); }
  RM_HD RM_INLINE Vec3& operator+=(const Vec3& o) { return *this = *this + o; }
  RM_HD RM_INLINE Vec3& operator-=(const Vec3& o) { return *this = *this - o; }
  RM_HD RM_INLINE Vec3& operator*=(F s) { return *this = *this * s; }
};

using Vec3f = Vec3<float>;

template <class F>
RM_HD RM_INLINE Vec3<F> operator*(F s, const Vec3<F>& v) {
  return v * s;
}
template <class F>
RM_HD RM_INLINE F dot(const Vec3<F>& a, const Vec3<F>& b) {
  return fma(a.x, b.x, fma(a.y, b.y, a.z * b.z));  // shorter dependency chain, fewer roundings
}
template <class F>
RM_HD RM_INLINE Vec3<F> cross(const Vec3<F>& a, const Vec3<F>& b) {
  return Vec3<F>(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
template <class F>
RM_HD RM_INLINE F length(const Vec3<F>& v) {
  return sqrt(dot(v, v));
}
template <class F>
RM_HD RM_INLINE Vec3<F> normalize(const Vec3<F>& v) {
  return v * (F(1.0f) / sqrt(max(dot(v, v), F(1e-30f))));
}
template <class F>
RM_HD RM_INLINE Vec3<F> abs(const Vec3<F>& v) {
  return Vec3<F>(abs(v.x), abs(v.y), abs(v.z));
}
template <class F>
RM_HD RM_INLINE Vec3<F> max(const Vec3<F>& v, F s) {
  return Vec3<F>(max(v.x, s), max(v.y, s), max(v.z, s));
}
template <class F>
RM_HD RM_INLINE Vec3<F> min(const Vec3<F>& v, F s) {
  return Vec3<F>(min(v.x, s), min(v.y, s), min(v.z, s));
}
template <class F>
RM_HD RM_INLINE F maxComponent(const Vec3<F>& v) {
  return max(v.x, max(v.y, v.z));
}
template <class F, class M>
RM_HD RM_INLINE Vec3<F> select(const M& m, const Vec3<F>& a, const Vec3<F>& b) {
  return Vec3<F>(select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z));
}
// a * s + b, fused per component.
template <class F>
RM_HD RM_INLINE Vec3<F> fma(const Vec3<F>& a, F s, const Vec3<F>& b) {
  return Vec3<F>(fma(a.x, s, b.x), fma(a.y, s, b.y), fma(a.z, s, b.z));
}
template <class F>
RM_HD RM_INLINE Vec3<F> mix(const Vec3<F>& a, const Vec3<F>& b, F t) {
  return a + (b - a) * t;
}

// Apply a row-major matrix stored in a parameter block.
template <class F>
RM_HD RM_INLINE Vec3<F> applyMat3(const float* m, const Vec3<F>& v) {
  return Vec3<F>(F(m[0]) * v.x + F(m[1]) * v.y + F(m[2]) * v.z,
                 F(m[3]) * v.x + F(m[4]) * v.y + F(m[5]) * v.z,
                 F(m[6]) * v.x + F(m[7]) * v.y + F(m[8]) * v.z);
}

}  // namespace rm
