// Mandelbulber 2's "Mandelbox" (its formula 8): Tom Lowe's Mandelbox with Mandelbulber's
// parameters: a box fold at a folding limit onto a folding value (z -> +-value - z where
// |z| > limit), a sphere fold about an offset, a main rotation, and the scale; the derivative as
// Mandelbulber keeps it, dr |scale| + 1 (the 1 for the point it adds after).
// Its per-axis fold rotations (mandelbox_rotations_enabled) are the step `mandelbox_rotated_fold`,
// which folds each axis in a frame of its own: the importer writes it before this step, with
// `box_fold: false` here.
// Source: Tom Lowe, "Amazing fractal", fractalforums.com, 2010; the parameters and their order as
// in Mandelbulber 2.20's MandelboxIteration (Krzysztof Marczak, src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/common.h"

namespace rm::mbf {

struct Mandelbox {
  static constexpr const char* kName = "mandelbox";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbox: box fold (limit, value), sphere fold (min and fixed radius, "
      "about an offset), rotation, scale";
  static constexpr int kFloats = 20;
  static constexpr bool kUsesW = false;  // it scales w (4D, as Mandelbulber), never starts it

  // q: scale, limit, value, then as encodeSphereScale (common.h) from q[3], then no box fold?
  static void encode(StepArgs& a, float* q) {
    encodeSphereScale(a, q);
    q[1] = a.number("folding_limit", 1.0f, 0.0f, 1e6f);
    q[2] = a.number("folding_value", 2.0f, -1e6f, 1e6f);
    q[19] = a.flag("box_fold", true) ? 0.0f : 1.0f;
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F& w, F& dr, const Vec3<F>&, int) {
    if (q[19] == 0.0f) {
      const F lim(q[1]), val(q[2]);
      z = Vec3<F>(foldOnto(z.x, lim, val), foldOnto(z.y, lim, val), foldOnto(z.z, lim, val));
    }
    sphereFoldScale<kW>(q, z, w, dr, kW ? fma(w, w, dot(z, z)) : dot(z, z));
  }
};

// Mandelbulber's Mandelbox box fold with its fold rotations: for each axis k in turn, the orbit
// seen in a frame turned by the rotation "neg k" is folded where its k-th component is above the
// limit (onto value - it) and turned back; where not, in the frame "pos k", where it is below
// -limit (onto -value - it). (Mandelbulber pairs the keys so: rotation_neg with the fold at
// +limit.)
struct MandelboxRotatedFold {
  static constexpr const char* kName = "mandelbox_rotated_fold";
  static constexpr const char* kDoc =
      "Mandelbulber's Mandelbox box fold with its per-axis fold rotations";
  static constexpr int kFloats = 56;
  static constexpr bool kUsesW = false;

  // q: limit, value, then for each axis k the rotation neg k and the rotation pos k (9 each).
  static void encode(StepArgs& a, float* q) {
    q[0] = a.number("folding_limit", 1.0f, 0.0f, 1e6f);
    q[1] = a.number("folding_value", 2.0f, -1e6f, 1e6f);
    static const char* const kKeys[6] = {"rotation_neg_1", "rotation_pos_1", "rotation_neg_2",
                                         "rotation_pos_2", "rotation_neg_3", "rotation_pos_3"};
    for (int k = 0; k < 6; ++k) storeRotation(q + 2 + 9 * k, a.vec3(kKeys[k], Vec3f(0.0f)));
  }

  // v with M^T applied (M's inverse, as Mandelbulber's rotinv).
  template <class F>
  RM_HD RM_INLINE static Vec3<F> back(const float* m, const Vec3<F>& v) {
    return Vec3<F>(fma(F(m[0]), v.x, fma(F(m[3]), v.y, F(m[6]) * v.z)),
                   fma(F(m[1]), v.x, fma(F(m[4]), v.y, F(m[7]) * v.z)),
                   fma(F(m[2]), v.x, fma(F(m[5]), v.y, F(m[8]) * v.z)));
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F&, const Vec3<F>&, int) {
    const F lim(q[0]), val(q[1]);
    for (int k = 0; k < 3; ++k) {
      const float* neg = q + 2 + 18 * k;
      const float* pos = neg + 9;
      Vec3<F> a = turned(neg, z);
      const F ak = (k == 0 ? a.x : k == 1 ? a.y : a.z);
      const auto high = ak > lim;
      const F fa = val - ak;
      a = Vec3<F>(k == 0 ? fa : a.x, k == 1 ? fa : a.y, k == 2 ? fa : a.z);
      Vec3<F> b = turned(pos, z);
      const F bk = (k == 0 ? b.x : k == 1 ? b.y : b.z);
      const auto low = bk < -lim;
      const F fb = -val - bk;
      b = Vec3<F>(k == 0 ? fb : b.x, k == 1 ? fb : b.y, k == 2 ? fb : b.z);
      z = select(high, back(neg, a), select(low, back(pos, b), z));
    }
  }
};

}  // namespace rm::mbf
