// Menger sponge (Menger, 1926) filling the cube [-1, 1]^3, by the seed document's folding
// estimator (appendix A; after Knighty/Syntopia's KIFS sponge): fold into the sorted positive
// octant, scale by 3 about the corner (1, 1, 1), shift the smallest axis back for the edge cubes.
// Two corrections to the seed listing: its three swaps lacked braces (the intended sort is done
// here), and its final shape, a box of half size 1.5 grown by 1, reports points in removed cubes as
// inside at low iteration counts; the exact distance to the unit cube is used instead, so the
// sign matches a point-membership test at every iteration count.
//
// Bound (kFeatureBounds, see bound.h): the cube [-1, 1]^3 (B = 1, in the sphere R = sqrt(3)). Every
// level of the sponge, and the region where the estimate (a scaled distance to unit cubes inside
// [-1, 1]^3) is <= 0, lies in it; beyond the margin the estimate is the exact distance to it.
#pragma once

#include "sdf/fractals/bound.h"
#include "sdf/fractals/folds.h"
#include "sdf/shape.h"

namespace rm {

struct Menger {
  static constexpr const char* kName = "menger";
  static constexpr ParamSpec kParams[] = {
      {"iterations", ParamType::Int, {8.0f}, 0.0f, 20.0f, 0, "recursion depth"},
  };
  // Extras, after the parsed parameters: the bound (bound.h), then the final scale
  // 3^-iterations.
  static constexpr int kExtraParams = kBoundParams + 1;
  static constexpr int kBound = parsedFloats(kParams);
  static constexpr int kFinalScale = kBound + kBoundParams;
  static_assert(kFinalScale < kBound + kExtraParams);
  static constexpr bool kBoxBound = true;
  static void prepare(float* prm, uint32_t features) {
    setBound<kBoxBound>(prm + kBound, 1.0f, features);
    prm[kFinalScale] = static_cast<float>(::pow(3.0, -static_cast<double>(prm[0])));
  }
  static float boundingRadius(const float* prm) { return boundRadius<kBoxBound>(prm + kBound); }

  template <bool kInfo, class F>
  RM_HD static F distance(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    return boundedDistance<Menger, kInfo>(p, prm, prm + kBound, info);
  }

  template <bool kInfo, class F>
  RM_HD static F estimate(const Vec3<F>& p, const float* prm, SurfaceInfo<F>& info) {
    const int iterations = static_cast<int>(prm[0]);
    F x = p.x, y = p.y, z = p.z;
    F trap(1e30f);
    for (int n = 0; n < iterations; ++n) {
      x = abs(x);
      y = abs(y);
      z = abs(z);
      fold::sortDescending(x, y, z);
      x = fma(x, F(3.0f), F(-2.0f));
      y = fma(y, F(3.0f), F(-2.0f));
      z = fma(z, F(3.0f), F(-2.0f));
      z = select(z < F(-1.0f), z + F(2.0f), z);
      if (kInfo) trap = min(trap, x * x + y * y + z * z);
    }
    if (kInfo) {
      info.trap = sqrt(trap);
      info.iterations = F(static_cast<float>(iterations));
    }
    const Vec3<F> q = Vec3<F>(abs(x), abs(y), abs(z)) - Vec3<F>(1.0f);
    return (length(max(q, F(0.0f))) + min(maxComponent(q), F(0.0f))) * F(prm[kFinalScale]);
  }
};

}  // namespace rm
