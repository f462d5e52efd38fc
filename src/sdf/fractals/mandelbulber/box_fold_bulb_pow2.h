// Mandelbulber 2's "Box Fold Bulb Pow 2 V2" and "V3" (its formulas 125 and 126): a Mandelbox's
// folds followed by the power-2 bulb (z doubled, then (x^2 - y^2, 2xy, -2z sqrt(x^2 + y^2))
// times 1 - z^2 / (x^2 + y^2), its z times a factor), as two steps: the folds (V3's optional
// first sphere inversion, the tglad fold, the sphere fold about an offset, the scale with its
// variation over the iterations), and the rest (V3's optional octahedral fold, rotation and
// Menger fold, then the bulb). V3's Benesi transform between them is a benesi_transform step.
// dr as Mandelbulber keeps it (the bulb's: r dr 16 k sqrt(zf^2 + 2 + o2) / sqrt 3 + o1, or V3's
// second form 10 k sqrt(...)).
// Source: DarkBeam and Tglad's box fold bulb (fractalforums.com, 2011); the parts and their order
// as in Mandelbulber 2.20's BoxFoldBulbPow2V2Iteration and BoxFoldBulbPow2V3Iteration (Graeme
// McLaren and the Mandelbulber team, src/fractal_formulas.cpp).
#pragma once

#include <cmath>

#include "sdf/fractals/mandelbulber/pieces.h"

namespace rm::mbf {

struct BoxFoldBulbPow2Folds {
  static constexpr const char* kName = "box_fold_bulb_pow2_folds";
  static constexpr const char* kDoc =
      "the folds of Mandelbulber's Box Fold Bulb Pow 2 V2 and V3: optional inversion, tglad "
      "fold, sphere fold (min_r2, max_r2, offset), scale with its variation";
  static constexpr int kFloats = 30;
  static constexpr bool kUsesW = false;

  // q: inversion window, offset, radius^2, add, scale (10); tglad window, limit (5); sphere
  // window, min^2, max^2, offset (7); scale window, scale (3); scale variation (5).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "inversion", false, 0, 1);
    put(q + 2, a.vec3("inversion_offset", Vec3f(0.0f)));
    q[5] = a.number("inversion_radius2", 1.0f, -1e6f, 1e6f);
    put(q + 6, a.vec3("inversion_add", Vec3f(0.0f)));
    q[9] = a.number("inversion_scale", 1.0f, -1e6f, 1e6f);
    range(a, q + 10, "tglad", 0, 250);
    put(q + 12, a.vec3("tglad_limit", Vec3f(1.0f)));
    range(a, q + 15, "sphere_fold", 0, 250);
    q[17] = a.number("min_r2", 0.25f, -1e6f, 1e6f);
    q[18] = a.number("max_r2", 1.0f, -1e6f, 1e6f);
    put(q + 19, a.vec3("sphere_offset", Vec3f(0.0f)));
    range(a, q + 22, "scale", 0, 250);
    q[24] = a.number("scale", 1.0f, -100.0f, 100.0f);
    encodeScaleVary(a, q + 25);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    if (within(q, i)) {
      const Vec3<F> o = get<F>(q + 2);
      z = z + o;
      const F f = F(q[5]) / dot(z, z);
      z = z * f;
      dr = dr * f;
      z = (z + (get<F>(q + 6) - o)) * F(q[9]);
      dr = dr * F(q[9]);
    }
    if (within(q + 10, i)) z = Vec3<F>(tglad(z.x, q[12]), tglad(z.y, q[13]), tglad(z.z, q[14]));
    if (within(q + 15, i)) sphereFold(z, dr, dot(z, z), F(q[17]), q[18], q + 19);
    if (within(q + 22, i)) {
      const float s = scaleVary(q + 25, q + 22, i) + q[24];
      z = z * F(s);
      dr = dr * F(::fabsf(s));
    }
  }
};

struct BoxFoldBulbPow2 {
  static constexpr const char* kName = "box_fold_bulb_pow2";
  static constexpr const char* kDoc =
      "the rest of Mandelbulber's Box Fold Bulb Pow 2 V2 and V3: optional octahedral fold, "
      "rotation and Menger fold, then the power-2 bulb (z_factor)";
  static constexpr int kFloats = 33;
  static constexpr bool kUsesW = false;

  // q: octahedral window, scale, centre (6); rotation window and matrix (11); Menger window,
  // offset, scale, offsets, z only above 1? (10); bulb window, z factor, dr factor, addend (5);
  // spare (1).
  static void encode(StepArgs& a, float* q) {
    using namespace piece;
    part(a, q, "octahedral", false, 0, 250);
    q[2] = a.number("octahedral_scale", 2.0f, -100.0f, 100.0f);
    put(q + 3, a.vec3("octahedral_center", Vec3f(1.0f, 0.0f, 0.0f)));
    part(a, q + 6, "rotate", false, 0, 250);
    encodeRotation(a, q + 8, "rotation");
    part(a, q + 17, "menger", false, 0, 250);
    put(q + 19, a.vec3("menger_add", Vec3f(0.0f)));
    q[22] = a.number("menger_scale", 3.0f, -100.0f, 100.0f);
    put(q + 23, a.vec3("menger_offset", Vec3f(1.0f)));
    q[26] = a.flag("menger_z_above_1", true) ? 1.0f : 0.0f;
    range(a, q + 27, "bulb", 0, 250);
    q[29] = a.number("z_factor", 5.0f, -1e6f, 1e6f);
    const float k = a.number("de_scale", 1.0f, -1e6f, 1e6f);
    const float o2 = a.number("de_offset2", 1.0f, -1e6f, 1e6f);
    const bool second = a.flag("de_second_form", false);
    const double root = std::sqrt(static_cast<double>(q[29]) * q[29] + 2.0 + o2);
    q[30] = static_cast<float>(second ? 10.0 * k * root : 16.0 * k * root / std::sqrt(3.0));
    q[31] = a.number("de_offset", 1.0f, -1e6f, 1e6f);
  }

  template <bool kW, class F>
  RM_HD RM_INLINE static void apply(const float* q, Vec3<F>& z, F&, F& dr, const Vec3<F>&, int i) {
    using namespace piece;
    if (within(q, i)) {
      z = select(z.x + z.y < F(0.0f), Vec3<F>(-z.y, -z.x, z.z), z);
      z = select(z.x + z.z < F(0.0f), Vec3<F>(-z.z, z.y, -z.x), z);
      z = select(z.x - z.y < F(0.0f), Vec3<F>(z.y, z.x, z.z), z);
      z = select(z.x - z.z < F(0.0f), Vec3<F>(z.z, z.y, z.x), z);
      z.x = abs(z.x);
      z = z * F(q[2]) - get<F>(q + 3) * F(q[2] - 1.0f);
      dr = dr * F(::fabsf(q[2]));
    }
    if (within(q + 6, i)) z = rotate(q + 8, z);
    if (within(q + 17, i)) {
      z = abs(z + get<F>(q + 19));
      mengerFold(z, q[22], q + 23, q[26] != 0.0f);
      dr = dr * F(q[22]);
    }
    if (within(q + 27, i)) {
      dr = fma(length(z) * dr, F(q[30]), F(q[31]));
      z = z * F(2.0f);
      const F x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
      const F t = F(1.0f) - z2 / (x2 + y2);
      const F nz = F(-2.0f) * z.z * sqrt(x2 + y2);
      z = Vec3<F>((x2 - y2) * t, F(2.0f) * z.x * z.y * t, nz * F(q[29]));
    }
  }
};

}  // namespace rm::mbf
