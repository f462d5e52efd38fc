// Mandelbulber 2's "Amazing Surf Mod 2" (its formula 132): Kali and Tglad's Amazing Surface
// (folds of x and y only, then a Mandelbox sphere fold and scale) with Mandelbulber's three
// ordered fold slots (tglad fold with optional smoothing, fold - ||z| - fold|, DarkBeam's
// double fold), an optional z fold, xy swap, offset (plain or Mandelbulber's two soft forms), a
// cylinder-weighted sphere fold, the scale with its optional variation over the iterations, and
// a main rotation; dr as Mandelbulber keeps it. Its optional addition of the (reordered, rotated)
// point and of the inverted point before the folds are the add_c_permuted step.
// Source: Kali and Tglad, "Amazing Surface", fractalforums.com, 2015; the parts and their order as
// in Mandelbulber 2.20's AmazingSurfMod2Iteration (Graeme McLaren and the Mandelbulber team,
// src/fractal_formulas.cpp).
#pragma once

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct AmazingSurfMod2 {
  static constexpr const char* kName = "amazing_surf_mod2";
  static constexpr const char* kDoc =
      "Mandelbulber's Amazing Surf Mod 2: three fold slots of x and y (tglad, fold, double "
      "fold), z fold, swap, offset, sphere fold (min_r2, max_r2, offset, cylinder), scale with "
      "its variation, rotation";
  static constexpr int kFloats = 60;
  static constexpr bool kUsesW = false;

  // q: the fold slots' windows and types (9); tglad limits (3); smoothing window and scale.xy
  // (4); fold offsets.xy, double fold's offset2 and offset.xy (5); z fold?, swap? (2); offset
  // mode, window, offset, soft scale (7); sphere fold on?, cylinder weight, window, min^2, max^2,
  // offset (9); scale window, scale, dr factor and addend (5); scale variation (5); rotation
  // window and matrix (11).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    static const char* const kSlots[3] = {"fold1", "fold2", "fold3"};
    for (int f = 0; f < 3; ++f) {
      part(a, q + 3 * f, kSlots[f], f == 0, 0, 250);
      q[3 * f + 2] =
          static_cast<float>(a.integer((std::string(kSlots[f]) + "_type").c_str(), 0, 0, 2));
    }
    put(q + 9, a.vec3("tglad_limit", Vec3f(1.0f)));
    part(a, q + 12, "soften", false, 0, 1);
    const Vec3f soft = a.vec3("soften_scale", Vec3f(0.0f));
    q[14] = soft.x, q[15] = soft.y;
    const Vec3f fo = a.vec3("fold_offset", Vec3f(1.0f));
    q[16] = fo.x, q[17] = fo.y;
    q[18] = a.number("double_fold_outer", 2.0f, -1e6f, 1e6f);
    const Vec3f dfo = a.vec3("double_fold_offset", Vec3f(1.0f));
    q[19] = dfo.x, q[20] = dfo.y;
    q[21] = a.flag("fold_z", false) ? 1.0f : 0.0f;
    q[22] = a.flag("swap_xy", false) ? 1.0f : 0.0f;
    q[23] = static_cast<float>(a.integer("offset_mode", 0, 0, 3));
    range(a, q + 24, "offset_mode", 0, 250);
    put(q + 26, a.vec3("offset", Vec3f(0.0f)));
    q[29] = a.number("offset_soft_scale", 1.0f, -1e6f, 1e6f);
    q[30] = a.flag("sphere_fold", true) ? 1.0f : 0.0f;
    const bool cylinder = a.flag("cylinder", false);
    const float weight = a.number("cylinder_weight", 1.0f, -1e6f, 1e6f);
    q[31] = cylinder ? weight : 0.0f;
    range(a, q + 32, "sphere_fold", 0, 250);
    q[34] = a.number("min_r2", 0.25f, -1e6f, 1e6f);
    q[35] = a.number("max_r2", 1.0f, -1e6f, 1e6f);
    put(q + 36, a.vec3("sphere_offset", Vec3f(0.0f)));
    range(a, q + 39, "scale", 0, 250);
    q[41] = a.number("scale", 2.0f, -100.0f, 100.0f);
    q[42] = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    q[43] = a.number("de_add", 1.0f, -1e6f, 1e6f);
    encodeScaleVary(a, q + 44);
    part(a, q + 49, "rotate", false, 0, 250);
    encodeRotation(a, q + 51, "rotation");
  }

  template <class F>
  RM_HD RM_INLINE static void folds(const float* q, Vec3<F>& z, int i) {
    using namespace piece;
    for (int f = 0; f < 3; ++f) {
      if (!within(q + 3 * f, i)) continue;
      const int type = static_cast<int>(q[3 * f + 2]);
      if (type == 0) {
        z.x = tglad(z.x, q[9]);
        z.y = tglad(z.y, q[10]);
        if (within(q + 12, i)) {
          z.x = soften(z.x, q[9], q[14]);
          z.y = soften(z.y, q[10], q[15]);
        }
      } else if (type == 1) {
        z.x = F(q[16]) - abs(abs(z.x) - F(q[16]));
        z.y = F(q[17]) - abs(abs(z.y) - F(q[17]));
      } else {
        z.x = F(q[18]) - abs(abs(z.x + F(q[19])) - F(q[18])) - F(q[19]);
        z.y = F(q[18]) - abs(abs(z.y + F(q[20])) - F(q[18])) - F(q[20]);
      }
    }
    if (q[21] != 0.0f) z.z = tglad(z.z, q[11]);
    if (q[22] != 0.0f) z = Vec3<F>(z.y, z.x, z.z);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    folds(q, z, i);
    const int mode = static_cast<int>(q[23]);
    if (mode != 0 && within(q + 24, i)) {
      if (mode != 3) {
        const auto soft = [&](const F& v, float t) {
          const float t2 = t * t;
          return v - (F(mode == 1 ? t * t2 : t2) / fma(v, v, F(t2)) - F(2.0f * t)) * F(q[29]);
        };
        z = Vec3<F>(soft(z.x, q[26]), soft(z.y, q[27]), soft(z.z, q[28]));
      }
    } else {
      z = z + get<F>(q + 26);
    }
    if (q[30] == 0.0f) return rotation(q, z, i);
    F rr = dot(z, z);
    rr = fnma(z.z * z.z, F(q[31]), rr);
    if (within(q + 32, i)) sphereFold(z, dr, rr, F(q[34]), q[35], q + 36);
    if (within(q + 39, i)) {
      const float s = scaleVary(q + 44, q + 39, i) + q[41];
      z = z * F(s);
      dr = fma(dr, F(::fabsf(s) * q[42]), F(q[43]));
    }
    rotation(q, z, i);
  }
  template <class F>
  RM_HD RM_INLINE static void rotation(const float* q, Vec3<F>& z, int i) {
    if (piece::within(q + 49, i)) z = piece::rotate(q + 51, z);
  }
};

}  // namespace rm::mbf
