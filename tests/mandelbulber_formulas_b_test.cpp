// Mandelbulber formula steps, batch B (src/sdf/fractals/mandelbulber/): the pseudo-Kleinian and
// Jos-Kleinian families, Amazing Surf Mod 2, Abox Mod 11 and Box Fold Bulb Pow 2, each step's
// apply() against a double transcription of Mandelbulber 2.20's iteration function
// (mandelbulber_step_check.h); and every batch-B step's keys through the scene parser. The
// other formulas and transforms: mandelbulber_formulas_b_more_test.cpp.
#include <string>

#include "import/formula_map.h"
#include "import/fract_import.h"
#include "mandelbulber_step_check.h"
#include "scene/scene.h"

namespace {

using namespace rm::mbcheck;

// The first-iteration inversion of formulas 103 and 122 (keys `inversion...`): its factor, 0
// where it does not run.
double firstInversionD(const Args& a, V& z, int i) {
  if (a.n("inversion", 0) == 0 || i >= 1) return 0.0;
  const V o = a.v("inversion_offset", {});
  z = z + o;
  const double f = a.n("inversion_radius2", 1) / z.dot(z);
  z = z * f;
  z = z + (a.v("inversion_add", {}) - o);
  return f;
}

void pseudoKleinianRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (const double f = firstInversionD(a, z, i); f != 0.0)
    dr = dr * f + a.n("inversion_de_offset", 0);
  if (in(a, "prism", false, i, 0, 1)) prismD(z, a.v("prism_gap", {}), a.n("prism_scale", 1));
  if (in(a, "tglad", false, i, 0, 250)) {
    const V l = a.v("tglad_limit", {1, 1, 1});
    z.x = tgladD(z.x, l.x);
    z.y = tgladD(z.y, l.y);
    if (a.n("tglad_z", 1) != 0) z.z = tgladD(z.z, l.z);
  }
  if (in(a, "box_fold", false, i, 0, 250)) {
    const double lim = a.n("folding_limit", 1), val = a.n("folding_value", 2);
    const double s = a.n("box_fold_z_scale", 1);
    z.x = boxFoldD(z.x, lim, val);
    z.y = boxFoldD(z.y, lim, val);
    z.z = boxFoldD(z.z, lim * s, val * s);
  }
  kleinianD(z, dr, a.v("size", {0.7, 0.7, 0.7}), a.n("min_r", 0.5), a.n("de_tweak", 0.05));
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
  z = z + a.v("offset", {});
}

TEST(MandelbulberStepsB, PseudoKleinian) {
  expectMatches<rm::mbf::PseudoKleinian>(Args{}, pseudoKleinianRef, 2.0);
  Args a;
  a.num = {{"inversion", 1},
           {"inversion_radius2", 1.3},
           {"inversion_de_offset", 0.2},
           {"prism", 1},
           {"prism_stop", 2},
           {"prism_scale", 1.2},
           {"tglad", 1},
           {"tglad_z", 0},
           {"box_fold", 1},
           {"box_fold_start", 1},
           {"folding_limit", 0.9},
           {"folding_value", 1.7},
           {"box_fold_z_scale", 1.1},
           {"min_r", 0.6},
           {"de_tweak", 0.03},
           {"rotate", 1}};
  a.vec = {{"inversion_offset", {0.1, -0.2, 0.3}},
           {"inversion_add", {0.05, 0, -0.1}},
           {"prism_gap", {0.1, 0.2, 0.05}},
           {"tglad_limit", {0.8, 1.1, 1}},
           {"size", {0.8, 0.6, 0.9}},
           {"rotation", {10, -20, 35}},
           {"offset", {0.1, 0.05, -0.2}}};
  expectMatches<rm::mbf::PseudoKleinian>(a, pseudoKleinianRef, 2.0);
}

void benesiRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (!(i >= a.n("start", 0) && i < a.n("stop", 1 << 20))) return;
  const double s12 = std::sqrt(0.5), s13 = std::sqrt(1.0 / 3), s23 = std::sqrt(2.0 / 3);
  double t = z.x * s23 - z.z * s13;
  z = V{(t - z.y) * s12, (t + z.y) * s12, z.x * s13 + z.z * s23};
  const double before = z.len();
  z = vabs(z) * a.v("scale", {2, 2, 2});
  dr = dr * (z.len() / before) + a.n("de_add", 1);
  if (a.n("fold", 0) != 0) {
    const V l = a.v("fold_limit", {1, 1, 1});
    z = V{tgladD(z.x, l.x), tgladD(z.y, l.y), tgladD(z.z, l.z)};
  }
  t = (z.y + z.x) * s12;
  z = V{z.z * s13 + t * s23, (z.y - z.x) * s12, z.z * s23 - t * s13};
  z = z - a.v("offset", {});
}

TEST(MandelbulberStepsB, BenesiTransform) {
  expectMatches<rm::mbf::BenesiTransform>(Args{}, benesiRef, 2.0);
  Args a;
  a.num = {{"start", 1}, {"stop", 3}, {"fold", 1}, {"de_add", 0}};
  a.vec = {{"scale", {3, 2.5, 3.2}}, {"offset", {2, 0.1, 0}}, {"fold_limit", {0.9, 1.2, 1}}};
  expectMatches<rm::mbf::BenesiTransform>(a, benesiRef, 2.0);
}

// Mandelbulber's spherical fold about an offset (radius before the offset).

void kleinianPreRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (in(a, "sphere_fold", false, i, 0, 250)) {
    sphereFoldD(z, dr, a.n("min_r2", 0.25), a.n("max_r2", 1), a.v("sphere_offset", {}));
    const double s = a.n("sphere_scale", 1);
    z = z * s;
    dr = dr * std::fabs(s) + a.n("sphere_de_offset", 0);
  }
  if (in(a, "prism", false, i, 0, 1)) prismD(z, a.v("prism_gap", {}), a.n("prism_scale", 1));
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
}

TEST(MandelbulberStepsB, PseudoKleinianPre) {
  expectMatches<rm::mbf::PseudoKleinianPre>(Args{}, kleinianPreRef, 2.0);
  Args a;
  a.num = {{"sphere_fold", 1},     {"min_r2", 0.3},           {"max_r2", 1.2},
           {"sphere_scale", -1.3}, {"sphere_de_offset", 0.5}, {"prism", 1},
           {"prism_start", 1},     {"prism_stop", 4},         {"rotate", 1},
           {"rotate_stop", 2}};
  a.vec = {{"sphere_offset", {0.1, 0.2, -0.1}},
           {"prism_gap", {0.2, 0.1, 0}},
           {"rotation", {30, 0, -15}}};
  expectMatches<rm::mbf::PseudoKleinianPre>(a, kleinianPreRef, 2.0);
}

void kleinianStdRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (in(a, "abs_add", false, i, 0, 250)) {
    const V fa = a.v("abs_add_a", {}), fb = a.v("abs_add_b", {}),
            s = a.v("abs_add_scale", {1, 1, 1});
    V ta, tb;
    if (a.n("abs_add_ax", 1) != 0) ta.x = std::fabs(z.x + fa.x);
    if (a.n("abs_add_bx", 1) != 0) tb.x = std::fabs(z.x - fb.x);
    z.x = ta.x - tb.x - z.x * s.x;
    if (a.n("abs_add_ay", 1) != 0) ta.y = std::fabs(z.y + fa.y);
    if (a.n("abs_add_by", 1) != 0) tb.y = std::fabs(z.y - fb.y);
    z.y = ta.y - tb.y - z.y * s.y;
    if (a.n("abs_add_az", 1) != 0) ta.z = std::fabs(z.z + fa.z);
    if (a.n("abs_add_bz", 1) != 0) tb.z = std::fabs(z.z - fb.z);
    z.z = ta.z - tb.z - z.z * s.z;
    z = z + a.v("abs_add_offset", {});
  }
  if (in(a, "menger", true, i, 0, 250)) {
    z = vabs(z);
    const double s = a.n("menger_scale", 3);
    mengerD(z, s, a.v("menger_offset", {1, 1, 1}), true);
    dr *= s * a.n("menger_de_scale", 1);
    z = z + a.v("menger_add", {});
  }
  const double b1 = a.n("de_scale", 1);
  dr *= b1;
  const V size = a.v("size", {0.7, 0.7, 0.7});
  const double minR = a.n("min_r", 0.5), tweak = a.n("de_tweak", 0.05);
  if (in(a, "kleinian", true, i, 0, 250)) kleinianD(z, dr, size, minR, tweak, b1);
  if (in(a, "kleinian_outside", false, i, 0, 250)) kleinianOutsideD(z, dr, size, minR, tweak);
  z = z + a.v("offset", {});
}

TEST(MandelbulberStepsB, PseudoKleinianStd) {
  expectMatches<rm::mbf::PseudoKleinianStd>(Args{}, kleinianStdRef, 2.0);
  Args a;
  a.num = {{"abs_add", 1},     {"abs_add_bx", 0},     {"abs_add_ay", 0},
           {"menger_stop", 2}, {"menger_scale", 2.5}, {"menger_de_scale", 1.1},
           {"de_scale", 0.9},  {"kleinian_start", 1}, {"kleinian_outside", 1},
           {"min_r", 0.4},     {"de_tweak", 0.02}};
  a.vec = {{"abs_add_a", {0.2, 0.1, 0}},     {"abs_add_b", {0.1, 0.3, 0.2}},
           {"abs_add_scale", {1, 0.8, 1.2}}, {"abs_add_offset", {0.1, 0, 0.2}},
           {"menger_offset", {1, 0.9, 1.1}}, {"menger_add", {0, 0.1, 0}},
           {"size", {0.9, 0.6, 0.8}},        {"offset", {0, 0.2, 0.1}}};
  expectMatches<rm::mbf::PseudoKleinianStd>(a, kleinianStdRef, 2.0);
}

void kleinianMod2Ref(const Args& a, V& z, double& dr, const V& c, int i) {
  const V size = a.v("size", {0.7, 0.7, 0.7});
  const double minR = a.n("min_r", 0.5), tweak = a.n("de_tweak", 0.05);
  if (in(a, "kleinian", true, i, 0, 250)) kleinianD(z, dr, size, minR, tweak);
  if (in(a, "kleinian_outside", false, i, 0, 250)) kleinianOutsideD(z, dr, size, minR, tweak);
  z = z + a.v("offset", {});
  if (in(a, "tglad", false, i, 0, 250)) {
    const V l = a.v("tglad_limit", {});
    z = V{tgladD(z.x, l.x), tgladD(z.y, l.y), tgladD(z.z, l.z)};
    if (in(a, "soften", false, i, 0, 250)) {
      const double lim[3] = {l.x, l.y, l.z};
      double* zv[3] = {&z.x, &z.y, &z.z};
      const V sc = a.v("soften_scale", {});
      const double s[3] = {sc.x, sc.y, sc.z};
      for (int k = 0; k < 3; ++k) {
        const double len = 2 * lim[k], ts = 1 / len, v = *zv[k];
        double add = 0;
        if (std::fabs(v) < lim[k]) add = v * v * ts;
        if (std::fabs(v) > lim[k] && std::fabs(v) < len)
          add = (len - std::fabs(v)) * (len - std::fabs(v)) * ts;
        *zv[k] = v - sgn(v) * add * s[k];
      }
    }
  }
  if (a.n("add_c", 0) != 0) {
    V t = c;
    if (a.n("add_c_abs_x", 1) != 0) t.x = std::fabs(t.x);
    if (a.n("add_c_abs_y", 1) != 0) t.y = std::fabs(t.y);
    if (a.n("add_c_abs_z", 1) != 0) t.z = std::fabs(t.z);
    t = t * a.v("add_c_scale", {});
    z = z + V{sgn(z.x) * t.x, sgn(z.y) * t.y, sgn(z.z) * t.z};
  }
}

TEST(MandelbulberStepsB, PseudoKleinianMod2) {
  expectMatches<rm::mbf::PseudoKleinianMod2>(Args{}, kleinianMod2Ref, 2.0);
  Args a;
  a.num = {{"kleinian_stop", 3}, {"kleinian_outside", 1}, {"tglad", 1},
           {"soften", 1},        {"soften_start", 1},     {"add_c", 1},
           {"add_c_abs_y", 0}};
  a.vec = {{"size", {0.9, 0.6, 0.8}},
           {"offset", {0, 0.2, 0.1}},
           {"tglad_limit", {0.5, 0.7, 0.6}},
           {"soften_scale", {0.3, 0.5, 0.2}},
           {"add_c_scale", {0.2, 0.1, 0.3}}};
  expectMatches<rm::mbf::PseudoKleinianMod2>(a, kleinianMod2Ref, 2.0);
}

void addCPermutedRef(const Args& a, V& z, double&, const V& c, int i) {
  if (in(a, "add", true, i, 0, 250)) {
    V t = reorderD(c, static_cast<int>(a.n("add_order", 0)));
    if (in(a, "rotate", false, i, 0, 250)) t = rotate(a.v("rotation", {}), t);
    z = z + t * a.v("add_scale", {1, 1, 1});
  }
  if (in(a, "invert", false, i, 0, 250)) {
    const V t = c * a.v("invert_scale", {1, 1, 1});
    z = z + t * (1.0 / t.dot(t));
  }
}

TEST(MandelbulberStepsB, AddCPermuted) {
  expectMatches<rm::mbf::AddCPermuted>(Args{}, addCPermutedRef, 2.0);
  Args a;
  a.num = {{"add_order", 3}, {"rotate", 1}, {"rotate_start", 1}, {"invert", 1}, {"invert_stop", 2}};
  a.vec = {{"add_scale", {0.5, 1, -1}}, {"rotation", {20, 30, 40}}, {"invert_scale", {1, 2, 0.5}}};
  expectMatches<rm::mbf::AddCPermuted>(a, addCPermutedRef, 2.0);
}

void amazingSurfRef(const Args& a, V& z, double& dr, const V&, int i) {
  const V l = a.v("tglad_limit", {1, 1, 1});
  const char* slots[3] = {"fold1", "fold2", "fold3"};
  for (int f = 0; f < 3; ++f) {
    if (!in(a, slots[f], f == 0, i, 0, 250)) continue;
    const int type = static_cast<int>(a.n(std::string(slots[f]) + "_type", 0));
    if (type == 0) {
      z.x = tgladD(z.x, l.x);
      z.y = tgladD(z.y, l.y);
      if (in(a, "soften", false, i, 0, 1)) {
        const V sc = a.v("soften_scale", {});
        z.x = softenD(z.x, l.x, sc.x);
        z.y = softenD(z.y, l.y, sc.y);
      }
    } else if (type == 1) {
      const V o = a.v("fold_offset", {1, 1, 1});
      z.x = o.x - std::fabs(std::fabs(z.x) - o.x);
      z.y = o.y - std::fabs(std::fabs(z.y) - o.y);
    } else {
      const double o2 = a.n("double_fold_outer", 2);
      const V o = a.v("double_fold_offset", {1, 1, 1});
      z.x = o2 - std::fabs(std::fabs(z.x + o.x) - o2) - o.x;
      z.y = o2 - std::fabs(std::fabs(z.y + o.y) - o2) - o.y;
    }
  }
  if (a.n("fold_z", 0) != 0) z.z = tgladD(z.z, l.z);
  if (a.n("swap_xy", 0) != 0) std::swap(z.x, z.y);
  const int mode = static_cast<int>(a.n("offset_mode", 0));
  const V t = a.v("offset", {});
  if (mode != 0 && i >= a.n("offset_mode_start", 0) && i < a.n("offset_mode_stop", 250)) {
    const double sc = a.n("offset_soft_scale", 1);
    const double tv[3] = {t.x, t.y, t.z};
    double* zv[3] = {&z.x, &z.y, &z.z};
    for (int k = 0; k < 3 && mode != 3; ++k) {
      const double t2 = tv[k] * tv[k], num = mode == 1 ? tv[k] * t2 : t2;
      *zv[k] -= (num / (*zv[k] * *zv[k] + t2) - 2.0 * tv[k]) * sc;
    }
  } else {
    z = z + t;
  }
  if (a.n("sphere_fold", 1) != 0) {
    double rr = z.dot(z);
    if (a.n("cylinder", 0) != 0) rr -= z.z * z.z * a.n("cylinder_weight", 1);
    if (i >= a.n("sphere_fold_start", 0) && i < a.n("sphere_fold_stop", 250)) {
      const V o = a.v("sphere_offset", {});
      const double mn = a.n("min_r2", 0.25), mx = a.n("max_r2", 1);
      z = z + o;
      if (rr < mn) {
        z = z * (mx / mn);
        dr *= mx / mn;
      } else if (rr < mx) {
        z = z * (mx / rr);
        dr *= mx / rr;
      }
      z = z - o;
    }
    if (i >= a.n("scale_start", 0) && i < a.n("scale_stop", 250)) {
      const double s = scaleVaryD(a, i, 0, 250) + a.n("scale", 2);
      z = z * s;
      dr = dr * std::fabs(s) * a.n("de_scale", 1) + a.n("de_add", 1);
    }
  }
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
}

TEST(MandelbulberStepsB, AmazingSurfMod2) {
  expectMatches<rm::mbf::AmazingSurfMod2>(Args{}, amazingSurfRef, 2.0);
  Args a;
  a.num = {{"fold2", 1},
           {"fold2_type", 2},
           {"fold3", 1},
           {"fold3_type", 1},
           {"soften", 1},
           {"soften_stop", 2},
           {"fold_z", 1},
           {"swap_xy", 1},
           {"offset_mode", 1},
           {"offset_mode_start", 1},
           {"offset_soft_scale", 0.7},
           {"cylinder", 1},
           {"cylinder_weight", 0.5},
           {"min_r2", 0.3},
           {"max_r2", 1.1},
           {"scale", -1.7},
           {"de_scale", 0.9},
           {"de_add", 0.8},
           {"scale_vary", 1},
           {"scale_vary_amount", 0.3},
           {"scale_vary_base", 1.2},
           {"rotate", 1}};
  a.vec = {{"tglad_limit", {1.1, 0.9, 1}}, {"soften_scale", {0.3, 0.2, 0}},
           {"fold_offset", {0.8, 1.2, 1}}, {"double_fold_offset", {0.9, 1.1, 1}},
           {"offset", {0.2, -0.3, 0.1}},   {"sphere_offset", {0.1, 0, 0.05}},
           {"rotation", {15, -25, 5}}};
  expectMatches<rm::mbf::AmazingSurfMod2>(a, amazingSurfRef, 2.0, {0, 1, 4});
  a.num["offset_mode"] = 2;
  a.num["scale_vary_negate"] = 1;
  expectMatches<rm::mbf::AmazingSurfMod2>(a, amazingSurfRef, 2.0, {0, 2, 5});
}

void aboxMod11Ref(const Args& a, V& z, double& dr, const V& c, int i) {
  double s = a.n("scale", 2);
  for (int j = 0; j <= i && a.n("scale_vary", 0) != 0; ++j)
    s = a.n("scale", 2) + a.n("scale_vary", 0) * (std::fabs(s) - 1.0);
  const V l = a.v("tglad_limit", {1, 1, 1});
  if (i >= a.n("tglad_start", 0) && i < a.n("tglad_stop", 250)) {
    z.x = tgladD(z.x, l.x);
    z.y = tgladD(z.y, l.y);
    if (a.n("tglad_z", 1) != 0) z.z = tgladD(z.z, l.z);
  }
  if (in(a, "soften", false, i, 0, 1)) {
    const V sc = a.v("soften_scale", {});
    z = V{softenD(z.x, l.x, sc.x), softenD(z.y, l.y, sc.y), softenD(z.z, l.z, sc.z)};
  }
  if (a.n("swap_xz", 0) != 0) std::swap(z.x, z.z);
  if (i >= a.n("sphere_fold_start", 0) && i < a.n("sphere_fold_stop", 250))
    sphereFoldD(z, dr, a.n("min_r2", 0.25), a.n("max_r2", 1), a.v("sphere_offset", {}));
  if (i >= a.n("scale_start", 0) && i < a.n("scale_stop", 250)) {
    z = z * s;
    dr = dr * std::fabs(s) * a.n("de_scale", 1) + a.n("de_add", 1);
  }
  z = z + a.v("offset", {});
  if (in(a, "add_c", false, i, 0, 250))
    z = z + reorderD(c, static_cast<int>(a.n("add_c_order", 0))) * a.v("add_c_scale", {1, 1, 1});
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
  if (i >= a.n("final_scale_start", 0) && i < a.n("final_scale_stop", 1)) {
    const double g = a.n("final_scale", 1);
    z = z * g;
    dr *= std::fabs(g);
  }
}

TEST(MandelbulberStepsB, AboxMod11) {
  expectMatches<rm::mbf::AboxMod11>(Args{}, aboxMod11Ref, 3.0);
  Args a;
  a.num = {{"scale", -1.8},    {"scale_vary", 0.2},  {"tglad_z", 0},         {"soften", 1},
           {"soften_stop", 3}, {"swap_xz", 1},       {"min_r2", 0.2},        {"max_r2", 1.3},
           {"de_scale", 1.1},  {"de_add", 0.5},      {"add_c", 1},           {"add_c_order", 4},
           {"rotate", 1},      {"final_scale", 1.2}, {"final_scale_stop", 2}};
  a.vec = {{"tglad_limit", {0.9, 1.1, 1}},   {"soften_scale", {0.2, 0.4, 0.3}},
           {"sphere_offset", {0.1, 0.2, 0}}, {"offset", {0.1, 0, -0.1}},
           {"add_c_scale", {1, 0.5, 1}},     {"rotation", {0, 45, 10}}};
  expectMatches<rm::mbf::AboxMod11>(a, aboxMod11Ref, 3.0, {0, 1, 4});
}

void josKleinianRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (const double f = firstInversionD(a, z, i); f != 0.0) dr *= f * a.n("inversion_de_scale", 1);
  const double fa = a.n("fold_value", 2), b = a.n("offset", 0), f = sgn(b);
  const V bs = a.v("box_size", {1, 1, 1});
  const V box1{2 * bs.x, fa * bs.y, 2 * bs.z}, box2{-bs.x, -bs.y + 1, -bs.z};
  V x = z - box2;
  z = V{x.x - box1.x * std::floor(x.x / box1.x) + box2.x,
        x.y - box1.y * std::floor(x.y / box1.y) + box2.y,
        x.z - box1.z * std::floor(x.z / box1.z) + box2.z};
  if (z.y >= fa * (0.5 + 0.2 * std::sin(f * kPi * (z.x + b * 0.5) / bs.x))) z = V{-b, fa, 0} - z;
  const double iR = 1.0 / z.dot(z);
  z = z * -iR;
  z.x = -b - z.x;
  z.y = fa + z.y;
  dr *= std::fabs(iR);
}

TEST(MandelbulberStepsB, JosKleinian) {
  expectMatches<rm::mbf::JosKleinian>(Args{}, josKleinianRef, 1.5);
  Args a;
  a.num = {{"inversion", 1},
           {"inversion_radius2", 1.2},
           {"inversion_de_scale", 0.8},
           {"fold_value", 1.8},
           {"offset", -0.3}};
  a.vec = {{"inversion_offset", {0.1, 0.2, 0}},
           {"inversion_add", {0, 0.1, 0}},
           {"box_size", {1.1, 0.9, 1.2}}};
  expectMatches<rm::mbf::JosKleinian>(a, josKleinianRef, 1.5);
}

void bfbp2FoldsRef(const Args& a, V& z, double& dr, const V&, int i) {
  if (in(a, "inversion", false, i, 0, 1)) {
    const V o = a.v("inversion_offset", {});
    z = z + o;
    const double rr = z.dot(z), g = a.n("inversion_radius2", 1);
    z = z * (g / rr);
    dr *= g / rr;
    z = z + (a.v("inversion_add", {}) - o);
    z = z * a.n("inversion_scale", 1);
    dr *= a.n("inversion_scale", 1);
  }
  if (i >= a.n("tglad_start", 0) && i < a.n("tglad_stop", 250)) {
    const V l = a.v("tglad_limit", {1, 1, 1});
    z = V{tgladD(z.x, l.x), tgladD(z.y, l.y), tgladD(z.z, l.z)};
  }
  if (i >= a.n("sphere_fold_start", 0) && i < a.n("sphere_fold_stop", 250))
    sphereFoldD(z, dr, a.n("min_r2", 0.25), a.n("max_r2", 1), a.v("sphere_offset", {}));
  if (i >= a.n("scale_start", 0) && i < a.n("scale_stop", 250)) {
    const double s = scaleVaryD(a, i, 0, 250) + a.n("scale", 1);
    z = z * s;
    dr *= std::fabs(s);
  }
}

TEST(MandelbulberStepsB, BoxFoldBulbPow2Folds) {
  expectMatches<rm::mbf::BoxFoldBulbPow2Folds>(Args{}, bfbp2FoldsRef, 2.0);
  Args a;
  a.num = {{"inversion", 1},         {"inversion_radius2", 1.5},
           {"inversion_scale", 0.9}, {"tglad_stop", 3},
           {"min_r2", 0.3},          {"scale", 2.2},
           {"scale_vary", 1},        {"scale_vary_amount", 0.1},
           {"scale_vary_start", 1}};
  a.vec = {{"inversion_offset", {0.1, 0, 0.2}},
           {"inversion_add", {0, 0.2, 0}},
           {"tglad_limit", {1, 0.8, 1.2}},
           {"sphere_offset", {0.2, 0.1, 0}}};
  expectMatches<rm::mbf::BoxFoldBulbPow2Folds>(a, bfbp2FoldsRef, 2.0, {0, 2, 5});
}

void bfbp2Ref(const Args& a, V& z, double& dr, const V&, int i) {
  if (in(a, "octahedral", false, i, 0, 250)) {
    if (z.x + z.y < 0.0) z = V{-z.y, -z.x, z.z};
    if (z.x + z.z < 0.0) z = V{-z.z, z.y, -z.x};
    if (z.x - z.y < 0.0) z = V{z.y, z.x, z.z};
    if (z.x - z.z < 0.0) z = V{z.z, z.y, z.x};
    z.x = std::fabs(z.x);
    const double s = a.n("octahedral_scale", 2);
    z = z * s - a.v("octahedral_center", {1, 0, 0}) * (s - 1.0);
    dr *= std::fabs(s);
  }
  if (in(a, "rotate", false, i, 0, 250)) z = rotate(a.v("rotation", {}), z);
  if (in(a, "menger", false, i, 0, 250)) {
    z = vabs(z + a.v("menger_add", {}));
    const double s = a.n("menger_scale", 3);
    mengerD(z, s, a.v("menger_offset", {1, 1, 1}), a.n("menger_z_above_1", 1) != 0);
    dr *= s;
  }
  if (i >= a.n("bulb_start", 0) && i < a.n("bulb_stop", 250)) {
    const double zf = a.n("z_factor", 5), k = a.n("de_scale", 1), o2 = a.n("de_offset2", 1);
    const double r = z.len();
    if (a.n("de_second_form", 0) != 0)
      dr = r * dr * 10.0 * k * std::sqrt(zf * zf + 2.0 + o2) + a.n("de_offset", 1);
    else
      dr = r * dr * 16.0 * k * std::sqrt(zf * zf + 2.0 + o2) / std::sqrt(3.0) + a.n("de_offset", 1);
    z = z * 2.0;
    const double x2 = z.x * z.x, y2 = z.y * z.y, z2 = z.z * z.z;
    const double t = 1.0 - z2 / (x2 + y2);
    z = V{(x2 - y2) * t, 2.0 * z.x * z.y * t, -2.0 * z.z * std::sqrt(x2 + y2) * zf};
  }
}

TEST(MandelbulberStepsB, BoxFoldBulbPow2) {
  expectMatches<rm::mbf::BoxFoldBulbPow2>(Args{}, bfbp2Ref, 1.0);
  Args a;
  a.num = {{"octahedral", 1},       {"octahedral_scale", 1.5}, {"rotate", 1},
           {"menger", 1},           {"menger_stop", 2},        {"menger_scale", 2.5},
           {"menger_z_above_1", 0}, {"z_factor", 3},           {"de_scale", 0.8},
           {"de_offset2", 0.5},     {"de_offset", 0.5},        {"de_second_form", 1}};
  a.vec = {{"octahedral_center", {1, 0.2, 0}},
           {"rotation", {10, 20, 30}},
           {"menger_add", {0.1, 0, 0}},
           {"menger_offset", {1, 0.8, 1}}};
  expectMatches<rm::mbf::BoxFoldBulbPow2>(a, bfbp2Ref, 0.7);
}

// --- The keys through the scene parser -------------------------------------------------------

std::string scene(const std::string& steps) {
  return "camera: {position: [0, -4, 0], target: [0, 0, 0]}\n"
         "objects:\n  - fractal: {estimate: kleinian, size: 0.7, steps: [" +
         steps + "]}\n";
}

std::string parseFailure(const std::string& text) {
  try {
    rm::compileScene(rm::parseScene(text, "<test>"));
  } catch (const rm::SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MandelbulberStepsB, StepsParseAndBadKeysFailAtTheirPath) {
  const char* kinds[] = {"pseudo_kleinian",
                         "pseudo_kleinian_pre",
                         "benesi_transform",
                         "pseudo_kleinian_std",
                         "pseudo_kleinian_mod2",
                         "add_c_permuted",
                         "amazing_surf_mod2",
                         "abox_mod11",
                         "jos_kleinian",
                         "box_fold_bulb_pow2_folds",
                         "box_fold_bulb_pow2",
                         "bristorbrot",
                         "benesi_pine_tree",
                         "benesi",
                         "riemann_sphere_msltoe_v1",
                         "msltoe_donut",
                         "quaternion4d",
                         "mandelbulb_kali_multi",
                         "menger_smooth",
                         "spherical_invert",
                         "sin_cos_max",
                         "surf_fold_multi",
                         "rotation_vary",
                         "box_fold_value",
                         "abs_add_tglad_fold"};
  for (const char* k : kinds) {
    EXPECT_NO_THROW(
        rm::compileScene(rm::parseScene(scene(std::string("{") + k + ": {}}"), "<test>")))
        << k;
    const std::string e = parseFailure(scene(std::string("{") + k + ": {no_such_key: 1}}"));
    EXPECT_NE(e.find(std::string("steps[0].") + k), std::string::npos) << e;
    EXPECT_NE(e.find("no_such_key"), std::string::npos) << e;
  }
  const std::string range = parseFailure(scene("{pseudo_kleinian: {prism: true, prism_stop: -1}}"));
  EXPECT_NE(range.find("steps[0].pseudo_kleinian.prism_stop"), std::string::npos) << range;
  const std::string type = parseFailure(scene("{benesi_transform: {scale: 2}}"));
  EXPECT_NE(type.find("steps[0].benesi_transform.scale"), std::string::npos) << type;
}

// --- The mappings through the importer --------------------------------------------------------

std::string fractFile(int id, const std::string& keys) {
  return "# Mandelbulber settings file\n# version 2.20\n# only modified parameters\n"
         "[main_parameters]\nformula_1 " +
         std::to_string(id) + ";\nN 20;\n[fractal_1]\n" + keys;
}

TEST(MandelbulberStepsB, EveryMappingImportsAndCompiles) {
  for (const rm::fract::FormulaMapping& m : rm::fract::formulasMore()) {
    SCOPED_TRACE(m.name);
    const std::string text = fractFile(m.id, "");
    EXPECT_NO_THROW(rm::compileScene(rm::parseScene(text, "t.fract")));
  }
}

// Keys a file sets that change the shape are read (no "left out" note) and reach the steps.
TEST(MandelbulberStepsB, MappingsReadTheKeysTheyReproduce) {
  struct Case {
    int id;
    const char* keys;
    const char* expect;  // in the scene text
  };
  const Case cases[] = {
      {103,
       "transf_function_enabledP_false true;\ntransf_constant_multiplier_000 0,1 0,2 0,3;\n"
       "transf_addition_constant_0777 0,8 0,6 0,9;\ntransf_function_enabledR_false true;\n"
       "transf_rotation 10 20 30;\n",
       "prism_gap: [0.1, 0.2, 0.3]"},
      {101, "transf_benesi_T1_enabled_false true;\ntransf_scale3D_222 2 3 2;\n",
       "benesi_transform: {start: 0, stop: 1, scale: [2, 3, 2], offset: [2, 0, 0]}"},
      {117, "transf_function_enabledF_false true;\ntransf_offsetA_000 0,5 0,5 0,5;\n",
       "tglad_limit: [0.5, 0.5, 0.5]"},
      {132, "mandelbox_scale -1,5;\ntransf_function_enabledAy_false true;\n", "fold2: true"},
      {119, "transf_rotation_enabled true;\ntransf_rotation 0 0 45;\n", "rotation: [0, 0, 45]"},
      {122, "transf_folding_value 1,8;\ntransf_offset 0,2;\n", "fold_value: 1.8"},
      {126, "transf_function_enabledD_false true;\ntransf_scaleA_2 1,5;\n",
       "octahedral_scale: 1.5"},
      {93, "transf_pwr_8 3;\nmandelbulbMulti_order_of_xyz 2;\n", "order: 2"},
      {1084, "transf_function_enabledM_false true;\ncombo4 2;\n", "combine: 3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.id);
    const auto im = rm::fract::importFract(fractFile(c.id, c.keys), "t.fract");
    EXPECT_NE(im.yaml.find(c.expect), std::string::npos) << im.yaml;
    for (const auto& n : im.notes) EXPECT_FALSE(n.ignored) << n.key << ": " << n.what;
    EXPECT_NO_THROW(rm::compileScene(rm::parseScene(im.yaml, "t.yaml"))) << im.yaml;
  }
}

}  // namespace
