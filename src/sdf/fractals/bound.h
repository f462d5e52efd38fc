// Bounding regions of the fractals (kFeatureBounds), shared by the four of them.
//
// Each fractal proves (in its own file) a region about the origin that contains its whole set and
// the region where its estimate is <= 0 (or, for the never-negative Mandelbox estimate, small):
//   a sphere |p| <= R (Mandelbulb, quaternion Julia set), or
//   a cube |p_i| <= B, inside the sphere R = sqrt(3) B (Menger sponge, Mandelbox).
// The distance from p to that region (|p| - R, or the exact distance to the cube) is then a lower
// bound of the distance to any point of either, and far from the set a good estimate at a tiny
// fraction of the cost. A cube's distance is never below |p| - sqrt(3) B and much larger along
// the axes, which matters in repeated grids of sponges. A fractal keeps two extra floats for it,
// filled by setBound() in its prepare():
//   bound[0] = R or B   (negative: no bound, iterate everywhere)
//   bound[1] = (R + m)^2 for a sphere, B + m for a cube, with the margin m = R / 4 + 1e-3 (B / 4
//              + 1e-3)
// and its distance() returns boundedDistance<Self, kInfo>(p, params, bound, info), which
//   - every lane is beyond the margin (|p| > R + m, or some |p_i| > B + m): returns the distance
//     to the region without iterating;
//   - no lane is: returns the iterated estimate Self::estimate<kInfo>(p, params, info);
//   - mixed (SIMD packets): iterates and takes the region's distance in the far lanes, so that a
//     lane's result never depends on its neighbours.
// The margin keeps the switch away from the region, where its distance is a poor (if valid)
// estimate next to the iterated one. It is also the least estimate the far zone returns, so a
// marcher only stops there when its hit threshold exceeds m: then it would find the region's
// surface, fattened, instead of the fractal's (a preview whose pixel footprint at the fractal is
// a quarter of its size). m = R / 16 showed that at the reference tests' 64 x 48 pixels. Beyond the
// margin the estimate is at least the distance to the sphere of radius R + m (for a cube: sqrt(3)
// (B + m), which contains the cube grown by m): boundRadius() reports that sphere for the scene
// bound (src/scene/compiler.cpp).
#pragma once

#include <math.h>

#include "sdf/shape.h"

namespace rm {

constexpr int kBoundParams = 2;

// extent: the fractal's proven radius R (kBoxBound = false) or cube half width B (true); negative
// or not finite: none.
// With kFeatureBounds off the estimate is iterated everywhere (bound[0] = -1), but the scene
// bound still needs the sphere: bound[1] then holds its radius, the same as with the feature on,
// so that rays start at the same place either way (clipping a ray to a sphere that holds every
// surface is exact; only the estimate's far zone approximates).
template <bool kBoxBound>
inline void setBound(float* bound, float extent, uint32_t features) {
  if (!(extent >= 0.0f) || !(extent < 1e30f)) {
    bound[0] = -1.0f;
    bound[1] = 0.0f;
    return;
  }
  // Rounded up by a few ulps so that float rounding of the proof's constants cannot shrink it.
  const float e = extent * (1.0f + 4e-7f) + 1e-30f;
  const float t = e + e * 0.25f + 1e-3f;
  if (!(features & kFeatureBounds)) {
    bound[0] = -1.0f;
    bound[1] = kBoxBound ? 1.7320508f * (1.0f + 1e-6f) * t : t;
    return;
  }
  bound[0] = e;
  bound[1] = kBoxBound ? t : t * t;
}

// Radius of the sphere outside which the estimate is at least the distance to it, which holds the
// whole set (negative: none).
template <bool kBoxBound>
inline float boundRadius(const float* bound) {
  if (bound[0] < 0.0f) return bound[1] > 0.0f ? bound[1] : -1.0f;
  return kBoxBound ? 1.7320508f * (1.0f + 1e-6f) * bound[1] : ::sqrtf(bound[1]);
}

template <class Shape, bool kInfo, class F>
RM_HD inline F boundedDistance(const Vec3<F>& p, const float* prm, const float* bound,
                               SurfaceInfo<F>& info) {
  if (bound[0] < 0.0f) return Shape::template estimate<kInfo>(p, prm, info);
  MaskOf<F> far;
  F outside;  // the distance to the region, where `far`
  if constexpr (Shape::kBoxBound) {
    const Vec3<F> q = abs(p) - Vec3<F>(bound[0]);
    far = maxComponent(q) > F(bound[1] - bound[0]);
    outside = length(max(q, F(0.0f)));
  } else {
    const F r2 = dot(p, p);
    far = r2 > F(bound[1]);
    outside = sqrt(r2) - F(bound[0]);
  }
  if (all(far)) {
    info = SurfaceInfo<F>();
    return outside;
  }
  const F d = Shape::template estimate<kInfo>(p, prm, info);
  if (none(far)) return d;
  if (kInfo) {
    const SurfaceInfo<F> empty;
    info.trap = select(far, empty.trap, info.trap);
    info.iterations = select(far, empty.iterations, info.iterations);
  }
  return select(far, outside, d);
}

}  // namespace rm
