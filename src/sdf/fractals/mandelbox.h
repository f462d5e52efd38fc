// Mandelbox (Tom Lowe "Tglad", fractalforums.com, 2010): box fold, sphere fold, scale and
// translate; distance estimate |z| / |dr| with the running derivative dr.
//
// Bound (kFeatureBounds, see bound.h), for |scale| > 1: the set lies in the cube |p_i| <= B (so in
// the sphere R = sqrt(3) B), where with folding limit L
//   scale s > 1:  B = 2L (s + 1) / (s - 1)     (Knighty's size of the Mandelbox, fractalforums
//   2010) scale s < -1: B = 2L,
// when fixed_radius >= min_radius (every sphere-fold factor f is then >= 1); otherwise the fold
// can shrink by f < 1 inside min_radius, and B grows to keep the orbit outside it (below).
// The estimate |z| / |dr| is never negative and small only near orbits that stay bounded.
//
// Proof. Write F(v) for the box fold of one coordinate: F(v) = 2L - v for v > L (and
// F(v) = -2L - v for v < -L). One iteration maps a coordinate u to s f F(u) + a, where a is that
// coordinate of p and f the sphere-fold factor, common to all coordinates. Take the coordinate
// with |p_i| = a > B (by symmetry p_i = a > 0) and follow u_k, that coordinate of z_k (u_0 = a).
//  s < -1 (t = -s > 1): if u_k >= a > 2L, then u_(k+1) = a + t f (u_k - 2L) >= a + t (u_k - 2L),
//    so d_k = u_k - a obeys d_(k+1) >= t (a - 2L) + t d_k: geometric growth, escape.
//  s > 1: from an even step u = a + d (d >= 0), u' = a - s f (u - 2L) <= a - s (u - 2L)
//    = -((s - 1) a - 2sL + s d) < -2L, since a > B means (s - 1) a > 2L (s + 1). Then
//    F(u') = |u'| - 2L >= (s - 1)(a - B) + s d > 0 and u'' = a + s f F(u') >= a + s F(u'), so
//    d'' >= s (s - 1)(a - B) + s^2 d: it grows geometrically (s^2 > 1) every two steps, escape.
//  Both use only f >= 1. With fixed_radius < min_radius, f = 1 exactly when the folded point has
//  norm >= min_radius, which holds if the followed coordinate does: |F(u)| = u - 2L >= a - 2L at
//  the steps above and |F(u')| >= (s - 1)(a - B) at the odd ones (s > 1). So B is raised to
//  max(B + min_radius / (s - 1), 2L + min_radius) (s > 1), or 2L + min_radius (s < -1).
// |scale| <= 1: no bound is derived (the estimate iterates everywhere).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <math.h>

#include "sdf/fractals/bound.h"
#include "sdf/fractals/folds.h"
#include "sdf/shape.h"

namespace rm {

struct Mandelbox {
  static constexpr const char* kName = "mandelbox";
  static constexpr ParamSpec kParams[] = {
      {"scale",
       ParamType::Float,
       {2.0f},
       -10.0f,
       10.0f,
       0,
       "scale factor per iteration (|scale| > 1; -1.5 and 2 are classics)"},
      {"iterations", ParamType::Int, {12.0f}, 1.0f, 1000.0f, 0, "maximum iterations"},
      {"min_radius",
       ParamType::Float,
       {0.5f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "inner radius of the sphere fold"},
      {"fixed_radius",
       ParamType::Float,
       {1.0f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "outer radius of the sphere fold"},
      {"folding_limit",
       ParamType::Float,
       {1.0f},
       0.0f,
       kNoMax,
       kExclusiveMin,
       "box fold half size"},
      {"bailout", ParamType::Float, {100.0f}, 1.0f, kNoMax, 0, "escape radius"},
  };
  static constexpr int kExtraParams = kBoundParams;
  static constexpr int kBound = parsedFloats(kParams);
  static constexpr bool kBoxBound = true;

  // Half width B of a cube containing the set (see above); negative: none derived.
  static float boxHalfWidth(const float* prm) {
    const float s = prm[0], minR = prm[2], fixedR = prm[3], L = prm[4];
    const bool shrinks = fixedR < minR;
    if (s > 1.0f) {
      const float b = 2.0f * L * (s + 1.0f) / (s - 1.0f);
      return shrinks ? ::fmaxf(b + minR / (s - 1.0f), 2.0f * L + minR) : b;
    }
    if (s < -1.0f) return shrinks ? 2.0f * L + minR : 2.0f * L;
    return -1.0f;
  }
  static void prepare(float* prm, uint32_t features) {
    setBound<kBoxBound>(prm + kBound, boxHalfWidth(prm), features);
  }
  static float boundingRadius(const float* prm) { return boundRadius<kBoxBound>(prm + kBound); }
  // One iteration multiplies |z| (at most the bailout, or three folding limits after the fold) by
  // up to (fixed / min radius)^2 |scale|: it must stay far from float's range (|z|^2 is taken).
  static std::string check(const float* prm) {
    const double scale = std::fabs(prm[0]), ratio = double(prm[3]) / prm[2];
    const double reach = std::max<double>(prm[5], 3.0 * prm[4]) * ratio * ratio * scale;
    if (reach <= 1e15) return {};
    return "fixed_radius / min_radius, scale and bailout together let the orbit grow beyond 1e15 "
           "in one iteration (floats would overflow); raise min_radius or lower the others";
  }

  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    return boundedDistance<Mandelbox, kInfo>(p, prm, prm + kBound, info);
  }

  template <bool kInfo, class F>
  RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const float scale = prm[0];
    const int iterations = static_cast<int>(prm[1]);
    const float minR2 = prm[2] * prm[2], fixedR2 = prm[3] * prm[3];
    const F limit(prm[4]);
    const F bailout2(prm[5] * prm[5]);
    Vec3<F> z = p;
    F dr(1.0f);
    fold::Escape<kInfo, F> orbit;
    for (int i = 0; i < iterations; ++i) {
      Vec3<F> zn(fms(clamp(z.x, -limit, limit), F(2.0f), z.x),
                 fms(clamp(z.y, -limit, limit), F(2.0f), z.y),
                 fms(clamp(z.z, -limit, limit), F(2.0f), z.z));
      const F r2 = dot(zn, zn);
      const F f = select(r2 < F(minR2), F(fixedR2 / minR2),
                         select(r2 < F(fixedR2), F(fixedR2) / max(r2, F(1e-30f)), F(1.0f)));
      zn = fma(zn, f * F(scale), p);
      const F drn = fma(dr * f, F(::fabsf(scale)), F(1.0f));
      z = select(orbit.active, zn, z);
      dr = select(orbit.active, drn, dr);
      if (!orbit.next(dot(z, z), bailout2)) break;
    }
    orbit.report(info);
    return length(z) / abs(dr);
  }
};

}  // namespace rm
