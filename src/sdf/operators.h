// The shaping operators' point transforms, written once for every lane type: elongation, twist,
// bend and the circular array (Inigo Quilez, "Distance functions", section "Deformations and
// distortions": opElongate, opTwist, opCheapBend; the array is a polar repetition). A twist or
// bend stretches space, so the program also divides the distance below it by the stretch's
// largest factor over the object (compiler.cpp), which keeps it a lower bound.
#pragma once

#include "core/lanes.h"
#include "core/vec.h"

namespace rm::ops {

// p - clamp(p, -h, h): the object pulled apart by 2h along each axis, its middle filled.
template <class F>
RM_HD inline Vec3<F> elongate(const Vec3<F>& p, const float* h) {
  return Vec3<F>(p.x - clamp(p.x, F(-h[0]), F(h[0])), p.y - clamp(p.y, F(-h[1]), F(h[1])),
                 p.z - clamp(p.z, F(-h[2]), F(h[2])));
}

// The object turned about z by k z radians at height z.
template <class F>
RM_HD inline Vec3<F> twist(const Vec3<F>& p, float k) {
  const F a = p.z * F(k), c = cos(a), s = sin(a);
  return Vec3<F>(c * p.x + s * p.y, c * p.y - s * p.x, p.z);
}

// The object bent in the xz plane: the part at x turned by k x radians about y.
template <class F>
RM_HD inline Vec3<F> bend(const Vec3<F>& p, float k) {
  const F a = p.x * F(k), c = cos(a), s = sin(a);
  return Vec3<F>(c * p.x + s * p.z, p.y, c * p.z - s * p.x);
}

// The point folded into the sector of angle `sector` about +x: the object repeated around z.
template <class F>
RM_HD inline Vec3<F> circularArray(const Vec3<F>& p, float sector) {
  const F a = atan2(p.y, p.x);
  const F b = a - F(sector) * round(a * F(1.0f / sector));
  const F r = sqrt(p.x * p.x + p.y * p.y);
  return Vec3<F>(r * cos(b), r * sin(b), p.z);
}

}  // namespace rm::ops
