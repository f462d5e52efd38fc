// More of Mandelbulber's formulas as iteration-program steps (see formulas_basic.cpp): the
// pseudo-Kleinian and Jos-Kleinian families, Amazing Surf Mod 2, Abox Mod 11, Box Fold Bulb
// Pow 2 V2 and V3, Bristorbrot, the Benesi formulas, Riemann sphere, Msltoe donut, quaternion
// 4D, Mandelbulb Kali multi, Menger smooth, and the transforms hybrids use most. The steps
// themselves are in src/sdf/fractals/mandelbulber/; each mapping reads the [fractal_N] keys
// Mandelbulber 2.20's iteration function reads (src/fractal.cpp names them), with its defaults.
//
// The estimates' constants (FormulaMapping::estimateKeys): Mandelbulber's pseudo-Kleinian
// estimate takes aux.pseudoKleinianDE, which formulas 103 and 117 set to their
// analyticDE_scale_1 every iteration (the fractal's `size`); the Jos-Kleinian one (formula 122)
// takes, from the first formula's section, transf_spheres_enabled with transf_folding_value (the
// fold, or 0), analyticDE_tweak_005 and analyticDE_offset_1 (`estimate_constants`).
#include "import/formula_map.h"

namespace rm::fract {
namespace {

// One step's YAML flow map, built key by key.
class StepText {
 public:
  explicit StepText(const char* kind) : kind_(kind) {}
  StepText& number(const char* key, double v) { return add(key, num(v)); }
  StepText& vector(const char* key, const Vec3d& v) { return add(key, vec(v)); }
  StepText& flag(const char* key, bool v) { return add(key, v ? "true" : "false"); }
  StepText& integer(const char* key, int v) { return add(key, std::to_string(v)); }
  std::string str() const { return "{" + kind_ + ": {" + body_ + "}}"; }

 private:
  StepText& add(const char* key, const std::string& v) {
    body_ += (body_.empty() ? "" : ", ") + std::string(key) + ": " + v;
    return *this;
  }
  std::string kind_, body_;
};

// A window of iterations of a formula's optional part (Mandelbulber's `aux.i >= start && aux.i <
// stop`), with its flag key (nullptr: always on): read, and written as the step's NAME,
// NAME_start and NAME_stop where they differ from the step's defaults (Mandelbulber's). Returns
// whether the part is on.
struct Window {
  const char* flagKey;
  bool on;
  const char* startKey;
  int start;
  const char* stopKey;
  int stop;
};
bool part(FormulaKeys& k, StepText& s, const std::string& name, const Window& w) {
  const bool on = w.flagKey == nullptr ? true : k.flag(w.flagKey, w.on);
  const int start = k.integer(w.startKey, w.start), stop = k.integer(w.stopKey, w.stop);
  const std::string pre = name + "_";
  if (w.flagKey != nullptr && on != w.on) s.flag(name.c_str(), on);
  if (on && start != w.start) s.integer((pre + "start").c_str(), start);
  if (on && stop != w.stop) s.integer((pre + "stop").c_str(), stop);
  return on;
}

// A key written as the step's key where it differs from the default.
void number(FormulaKeys& k, StepText& s, const char* step, const char* key, double def) {
  const double v = k.number(key, def);
  if (v != def) s.number(step, v);
}
void vector(FormulaKeys& k, StepText& s, const char* step, const char* key, Vec3d def) {
  const Vec3d v = k.vec3(key, def);
  if (v.x != def.x || v.y != def.y || v.z != def.z) s.vector(step, v);
}
void flag(FormulaKeys& k, StepText& s, const char* step, const char* key, bool def) {
  const bool v = k.flag(key, def);
  if (v != def) s.flag(step, v);
}

// Mandelbulber's analytic-DE tweak of a formula (analyticDE_enabled_false): dr times
// analyticDE_scale_1 plus the offset key, as the step's `de_scale` and `offsetStep`.
void deTweak(FormulaKeys& k, StepText& s, const char* offsetStep, const char* offsetKey,
             double offsetDefault) {
  if (!k.flag("analyticDE_enabled_false", false)) return;
  s.number("de_scale", k.number("analyticDE_scale_1", 1.0));
  s.number(offsetStep, k.number(offsetKey, offsetDefault));
}

// The colouring keys these formulas read (aux.color only).
void skipColour(FormulaKeys& k) {
  for (const char* key : {"mandelbox_color", "mandelbox_color_Sp1", "mandelbox_color_Sp2",
                          "fold_color_aux_color_enabled", "fold_color_aux_color_enabled_false"})
    k.skip(key);
}

// The rotation part many formulas share: transformCommon.rotation, windowed.
bool rotation(FormulaKeys& k, StepText& s, const char* flagKey, bool on) {
  const bool enabled =
      part(k, s, "rotate",
           {flagKey, on, "transf_start_iterations_R", 0, "transf_stop_iterations_R", 250});
  if (enabled)
    vector(k, s, "rotation", "transf_rotation", Vec3d(0.0));
  else
    k.skip("transf_rotation");
  return enabled;
}

// The pseudo-Kleinian fold's keys (transformCommon.additionConstant0777, minR05, tweak005).
void kleinianKeys(FormulaKeys& k, StepText& s) {
  vector(k, s, "size", "transf_addition_constant_0777", Vec3d(0.7));
  number(k, s, "min_r", "transf_minimum_radius_05", 0.5);
  number(k, s, "de_tweak", "analyticDE_tweak_005", 0.05);
}

// The prism fold of formulas 101, 103 and 117.
bool prism(FormulaKeys& k, StepText& s) {
  if (!part(k, s, "prism",
            {"transf_function_enabledP_false", false, "transf_start_iterations_P", 0,
             "transf_stop_iterations_P1", 1}))
    return false;
  vector(k, s, "prism_gap", "transf_constant_multiplier_000", Vec3d(0.0));
  number(k, s, "prism_scale", "transf_scale", 1.0);
  return true;
}

// The first-iteration sphere inversion of formulas 103 and 122.
void firstInversion(FormulaKeys& k, StepText& s, bool deOffset) {
  if (!k.flag("transf_sphere_inversion_enabled_false", false)) return;
  s.flag("inversion", true);
  vector(k, s, "inversion_offset", "transf_offset_000", Vec3d(0.0));
  number(k, s, "inversion_radius2", "transf_maxR2_1", 1.0);
  vector(k, s, "inversion_add", "transf_addition_constantA_000", Vec3d(0.0));
  if (deOffset) number(k, s, "inversion_de_offset", "analyticDE_offset_0", 0.0);
}

// The pseudo-Kleinian estimate's size: aux.pseudoKleinianDE.
void kleinianSize(FormulaKeys& k, std::vector<std::string>& out) {
  out.push_back("size: " + num(k.number("analyticDE_scale_1", 1.0)));
}

// Formula 103, "pseudo kleinian".
void pseudoKleinian(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("pseudo_kleinian");
  firstInversion(k, s, true);
  prism(k, s);
  if (part(k, s, "tglad",
           {"transf_function_enabledBy_false", false, "transf_start_iterations_E", 0,
            "transf_stop_iterations_E", 250})) {
    vector(k, s, "tglad_limit", "transf_addition_constant_111", Vec3d(1.0));
    flag(k, s, "tglad_z", "transf_function_enabledBy", true);
  }
  if (part(k, s, "box_fold",
           {"transf_function_enabledBx_false", false, "transf_start_iterations_A", 0,
            "transf_stop_iterations_A", 250})) {
    number(k, s, "folding_limit", "mandelbox_folding_limit", 1.0);
    number(k, s, "folding_value", "mandelbox_folding_value", 2.0);
    number(k, s, "box_fold_z_scale", "transf_scale_1", 1.0);
  }
  kleinianKeys(k, s);
  rotation(k, s, "transf_function_enabledR_false", false);
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  k.number("analyticDE_scale_1", 1.0);  // the estimate's size
  skipColour(k);
  out.push_back(s.str());
}

// A benesi_transform step's window (its start and stop, written always: the step's defaults are
// not Mandelbulber's), where the transform's flag is on.
bool benesiWindow(FormulaKeys& k, StepText& t, const char* flagKey, const char* startKey,
                  const char* stopKey) {
  const bool on = k.flag(flagKey, false);
  const int start = k.integer(startKey, 0), stop = k.integer(stopKey, 1);
  if (on) t.integer("start", start).integer("stop", stop);
  return on;
}

// The Benesi T1 and T1 mod transforms of formulas 101 and 117 (benesi_transform steps).
void benesiTransforms(FormulaKeys& k, std::vector<std::string>& out, const char* t1Start) {
  StepText t1("benesi_transform");
  if (benesiWindow(k, t1, "transf_benesi_T1_enabled_false", t1Start, "transf_stop_iterationsT_1")) {
    vector(k, t1, "scale", "transf_scale3D_222", Vec3d(2.0));
    t1.vector("offset", k.vec3("transf_offset_200", Vec3d(2.0, 0.0, 0.0)));
    out.push_back(t1.str());
  }
  StepText t2("benesi_transform");
  if (benesiWindow(k, t2, "transf_function_enabledx_false", "transf_start_iterations_D",
                   "transf_stop_iterationsTM_1")) {
    t2.vector("scale", k.vec3("transf_scale3D_333", Vec3d(3.0)));
    t2.flag("fold", true);
    vector(k, t2, "fold_limit", "transf_addition_constant_111", Vec3d(1.0));
    out.push_back(t2.str());
  }
}

// The first parts of formulas 101 and 117 (a pseudo_kleinian_pre step where any is on).
void kleinianPre(FormulaKeys& k, std::vector<std::string>& out, bool sphere) {
  StepText s("pseudo_kleinian_pre");
  bool any = false;
  if (sphere && part(k, s, "sphere_fold",
                     {"transf_function_enabledS_false", false, "transf_start_iterations_S", 0,
                      "transf_stop_iterations_S", 250})) {
    any = true;
    number(k, s, "min_r2", "transf_minR2_p25", 0.25);
    number(k, s, "max_r2", "transf_maxR2_1", 1.0);
    vector(k, s, "sphere_offset", "mandelbox_offset", Vec3d(0.0));
    number(k, s, "sphere_scale", "transf_scale_1", 1.0);
    number(k, s, "sphere_de_offset", "analyticDE_offset_0", 0.0);
    if (k.flag("transf_function_enabledy_false", false))
      k.approximate("transf_function_enabledy_false",
                    "the sphere fold's minimum radius does not vary with the iteration");
  }
  any = prism(k, s) || any;
  any = rotation(k, s, "transf_function_enabledR_false", false) || any;
  if (any) out.push_back(s.str());
}

// Formula 101, "pseudo kleinian std DE".
void pseudoKleinianStd(FormulaKeys& k, std::vector<std::string>& out) {
  kleinianPre(k, out, false);
  benesiTransforms(k, out, "transf_start_iterations");
  StepText s("pseudo_kleinian_std");
  const bool ay = k.flag("transf_function_enabledAy", true);
  if (part(k, s, "abs_add",
           {"transf_function_enabledF_false", false, "transf_start_iterations_F", 0,
            "transf_stop_iterations_F", 250})) {
    flag(k, s, "abs_add_ax", "transf_function_enabledAx", true);
    flag(k, s, "abs_add_bx", "transf_function_enabledx", true);
    if (!ay) s.flag("abs_add_ay", false);
    flag(k, s, "abs_add_by", "transf_function_enabledy", true);
    flag(k, s, "abs_add_az", "transf_function_enabledAz", true);
    flag(k, s, "abs_add_bz", "transf_function_enabledz", true);
    vector(k, s, "abs_add_a", "transf_offsetF_000", Vec3d(0.0));
    vector(k, s, "abs_add_b", "transf_offset_000", Vec3d(0.0));
    vector(k, s, "abs_add_scale", "transf_scale3D_111", Vec3d(1.0));
    vector(k, s, "abs_add_offset", "transf_offsetA_000", Vec3d(0.0));
  }
  if (part(k, s, "menger",
           {"transf_function_enabled", true, "transf_start_iterations_M", 0,
            "transf_stop_iterations_M", 250})) {
    number(k, s, "menger_scale", "transf_scale_3", 3.0);
    vector(k, s, "menger_offset", "transf_constant_multiplierA_111", Vec3d(1.0));
    number(k, s, "menger_de_scale", "transf_scaleA_1", 1.0);
    vector(k, s, "menger_add", "transf_addition_constantA_000", Vec3d(0.0));
  }
  number(k, s, "de_scale", "transf_scaleB_1", 1.0);
  if (!ay) s.flag("kleinian", false);
  part(k, s, "kleinian",
       {nullptr, true, "transf_start_iterations_C", 0, "transf_stop_iterations_C", 250});
  part(k, s, "kleinian_outside",
       {"transf_function_enabledAy_false", false, "transf_start_iterations_B", 0,
        "transf_stop_iterations_B", 250});
  kleinianKeys(k, s);
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  out.push_back(s.str());
}

// Formula 117, "pseudo kleinian mod2".
void pseudoKleinianMod2(FormulaKeys& k, std::vector<std::string>& out) {
  kleinianPre(k, out, true);
  benesiTransforms(k, out, "transf_start_iterations_T");
  StepText s("pseudo_kleinian_mod2");
  if (!k.flag("transf_function_enabledAy", true)) s.flag("kleinian", false);
  part(k, s, "kleinian",
       {nullptr, true, "transf_start_iterations_C", 0, "transf_stop_iterations_C", 250});
  part(k, s, "kleinian_outside",
       {"transf_function_enabledAy_false", false, "transf_start_iterations_B", 0,
        "transf_stop_iterations_B", 250});
  kleinianKeys(k, s);
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  if (part(k, s, "tglad",
           {"transf_function_enabledF_false", false, "transf_start_iterations_F", 0,
            "transf_stop_iterations_F", 250})) {
    vector(k, s, "tglad_limit", "transf_offsetA_000", Vec3d(0.0));
    if (part(k, s, "soften",
             {"transf_function_enabled_false", false, "transf_start_iterations_A", 0,
              "transf_stop_iterations_A", 250}))
      vector(k, s, "soften_scale", "transf_scale3D_000", Vec3d(0.0));
  }
  if (k.flag("transf_addCpixel_enabled_false", false)) {
    s.flag("add_c", true);
    flag(k, s, "add_c_abs_x", "transf_function_enabledx", true);
    flag(k, s, "add_c_abs_y", "transf_function_enabledy", true);
    flag(k, s, "add_c_abs_z", "transf_function_enabledz", true);
    vector(k, s, "add_c_scale", "transf_offsetF_000", Vec3d(0.0));
  }
  k.number("analyticDE_scale_1", 1.0);  // the estimate's size
  skipColour(k);
  out.push_back(s.str());
}

// The "addCpixel" part (an addition of the reordered point) formulas 93, 119 and 132 read; the
// alternating form (aux.c carried between iterations) is not reproduced.
bool addCpixel(FormulaKeys& k, StepText& s, const char* name, const char* flagKey,
               const char* startKey, const char* stopKey, const char* orderKey,
               const char* scaleKey) {
  if (!part(k, s, name, {flagKey, false, startKey, 0, stopKey, 250})) return false;
  const std::string n(name);
  const int order = k.choice(orderKey, {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}, 0);
  if (order != 0) s.integer((n + "_order").c_str(), order);
  vector(k, s, (n + "_scale").c_str(), scaleKey, Vec3d(1.0));
  if (k.flag("transf_alternate_enabled_false", false))
    k.approximate("transf_alternate_enabled_false",
                  "the point's components are reordered afresh each iteration");
  return true;
}

// Mandelbulber's scale variation (aux.actualScaleA) as the scale_vary keys.
void scaleVary(FormulaKeys& k, StepText& s, const char* baseKey, const char* startKey,
               const char* stopKey) {
  const double vary = k.number("transf_scale_vary_0", 0.0);
  const int start = k.integer(startKey, 0), stop = k.integer(stopKey, 250);
  const double base = k.number(baseKey, 1.0);
  const bool negate = k.flag("transf_function_enabledM_false", false);
  if (vary == 0.0) return;
  s.flag("scale_vary", true);
  if (start != 0) s.integer("scale_vary_start", start);
  if (stop != 250) s.integer("scale_vary_stop", stop);
  s.number("scale_vary_amount", vary);
  if (base != 1.0) s.number("scale_vary_base", base);
  if (negate) s.flag("scale_vary_negate", true);
  k.approximate("transf_scale_vary_0", "the scale varies as if the formula ran every iteration");
}

// Formula 132, "amazing surf mod2".
void amazingSurfMod2(FormulaKeys& k, std::vector<std::string>& out) {
  StepText c("add_c_permuted");
  bool pre = false;
  if (addCpixel(k, c, "add", "transf_addCpixel_enabled_false", "transf_start_iterations_H",
                "transf_stop_iterations_H", "mandelbulbMulti_order_of_xyz",
                "transf_constant_multiplier_111")) {
    pre = true;
    if (part(k, c, "rotate",
             {"transf_rotation_enabled", false, "transf_start_iterations_G", 0,
              "transf_stop_iterations_G", 250}))
      vector(k, c, "rotation", "transf_rotation", Vec3d(0.0));
  } else {
    c.flag("add", false);
  }
  if (part(k, c, "invert",
           {"transf_function_enabledCx_false", false, "transf_start_iterations_F", 0,
            "transf_stop_iterations_F", 250})) {
    pre = true;
    vector(k, c, "invert_scale", "transf_scale3D_111", Vec3d(1.0));
    if (k.flag("transf_function_enabledCy_false", false))
      k.approximate("transf_function_enabledCy_false",
                    "the inverted point is not carried from one iteration to the next");
  }
  if (pre) out.push_back(c.str());

  StepText s("amazing_surf_mod2");
  const char* slots[3][5] = {
      {"fold1", "transf_function_enabledAx", "transf_start_iterations_A",
       "transf_stop_iterations_A", "aSurf3Folds_order_of_folds_1"},
      {"fold2", "transf_function_enabledAy_false", "transf_start_iterations_B",
       "transf_stop_iterations_B", "aSurf3Folds_order_of_folds_2"},
      {"fold3", "transf_function_enabledAz_false", "transf_start_iterations_C",
       "transf_stop_iterations_C", "aSurf3Folds_order_of_folds_3"}};
  for (int f = 0; f < 3; ++f) {
    if (!part(k, s, slots[f][0], {slots[f][1], f == 0, slots[f][2], 0, slots[f][3], 250})) continue;
    const int type = k.choice(slots[f][4], {"type1", "type2", "type3"}, 0);
    if (type != 0) s.integer((std::string(slots[f][0]) + "_type").c_str(), type);
  }
  vector(k, s, "tglad_limit", "transf_addition_constant_111", Vec3d(1.0));
  if (part(k, s, "soften",
           {"transf_function_enabledCz_false", false, "transf_start_iterations_T", 0,
            "transf_stop_iterationsT_1", 1}))
    vector(k, s, "soften_scale", "transf_scale3D_000", Vec3d(0.0));
  vector(k, s, "fold_offset", "transf_offset_111", Vec3d(1.0));
  number(k, s, "double_fold_outer", "transf_offset_2", 2.0);
  vector(k, s, "double_fold_offset", "transf_offsetA_111", Vec3d(1.0));
  flag(k, s, "fold_z", "transf_function_enabledAx_false", false);
  flag(k, s, "swap_xy", "transf_function_enabledSw_false", false);
  if (k.flag("transf_function_enabledBz_false", false)) {
    const int mode = k.flag("transf_function_enabledBx_false", false)   ? 1
                     : k.flag("transf_function_enabledBy_false", false) ? 2
                                                                        : 3;
    s.integer("offset_mode", mode);
    part(k, s, "offset_mode",
         {nullptr, true, "transf_start_iterations_X", 0, "transf_stop_iterations_X", 250});
    number(k, s, "offset_soft_scale", "transf_scale_1", 1.0);
  }
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  flag(k, s, "sphere_fold", "transf_function_enabledAy", true);
  if (k.flag("transf_function_enabled_false", false)) {
    s.flag("cylinder", true);
    number(k, s, "cylinder_weight", "transf_scaleB_1", 1.0);
  }
  part(k, s, "sphere_fold",
       {nullptr, true, "transf_start_iterations_M", 0, "transf_stop_iterations_M", 250});
  number(k, s, "min_r2", "transf_minR2_p25", 0.25);
  number(k, s, "max_r2", "transf_maxR2_1", 1.0);
  vector(k, s, "sphere_offset", "mandelbox_offset", Vec3d(0.0));
  part(k, s, "scale",
       {nullptr, true, "transf_start_iterations_S", 0, "transf_stop_iterations_S", 250});
  number(k, s, "scale", "mandelbox_scale", 2.0);
  deTweak(k, s, "de_add", "analyticDE_offset_1", 1.0);
  if (k.flag("transf_function_enabledF_false", false))
    scaleVary(k, s, "transf_scaleC_1", "transf_start_iterations_Y", "transf_stop_iterations_Y");
  if (part(k, s, "rotate",
           {"mandelbox_main_rotation_enabled", false, "transf_start_iterations_R", 0,
            "transf_stop_iterations_R", 250}))
    vector(k, s, "rotation", "mandelbox_rotation_main", Vec3d(0.0));
  skipColour(k);
  out.push_back(s.str());
}

// The sphere fold's minimum radius varying with the iteration (Cpara), not reproduced.
void noCpara(FormulaKeys& k) {
  if (k.flag("transf_function_enabledy_false", false))
    k.approximate("transf_function_enabledy_false",
                  "the sphere fold's minimum radius does not vary with the iteration");
}

// Formula 119, "abox mod11".
void aboxMod11(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("abox_mod11");
  number(k, s, "scale", "mandelbox_scale", 2.0);
  const double vary = k.number("mandelbox_vary_scale_vary", 0.0);
  if (vary != 0.0) {
    s.number("scale_vary", vary);
    k.approximate("mandelbox_vary_scale_vary",
                  "the scale varies as if the formula ran every iteration from the first");
  }
  part(k, s, "tglad",
       {nullptr, true, "transf_start_iterations_B", 0, "transf_stop_iterations_B", 250});
  vector(k, s, "tglad_limit", "transf_addition_constant_111", Vec3d(1.0));
  flag(k, s, "tglad_z", "transf_function_enabled", true);
  if (part(k, s, "soften",
           {"transf_function_enabled_false", false, "transf_start_iterations_D", 0,
            "transf_stop_iterations_D1", 1}))
    vector(k, s, "soften_scale", "transf_scale3D_000", Vec3d(0.0));
  flag(k, s, "swap_xz", "transf_function_enabledSw_false", false);
  part(k, s, "sphere_fold",
       {nullptr, true, "transf_start_iterations_S", 0, "transf_stop_iterations_S", 250});
  noCpara(k);
  number(k, s, "min_r2", "transf_minR2_p25", 0.25);
  number(k, s, "max_r2", "transf_maxR2_1", 1.0);
  vector(k, s, "sphere_offset", "mandelbox_offset", Vec3d(0.0));
  part(k, s, "scale",
       {nullptr, true, "transf_start_iterations_A", 0, "transf_stop_iterations_A", 250});
  deTweak(k, s, "de_add", "analyticDE_offset_1", 1.0);
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  addCpixel(k, s, "add_c", "transf_addCpixel_enabled_false", "transf_start_iterations_E",
            "transf_stop_iterations_E", "mandelbulbMulti_order_of_xyz",
            "transf_constant_multiplier_111");
  rotation(k, s, "transf_rotation_enabled", false);
  part(k, s, "final_scale",
       {nullptr, true, "transf_start_iterations_C", 0, "transf_stop_iterations_C1", 1});
  number(k, s, "final_scale", "transf_scaleG_1", 1.0);
  skipColour(k);
  out.push_back(s.str());
}

// Formula 122, "jos kleinian".
void josKleinian(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("jos_kleinian");
  if (k.flag("transf_sphere_inversion_enabled_false", false)) {
    s.flag("inversion", true);
    vector(k, s, "inversion_offset", "transf_offset_000", Vec3d(0.0));
    number(k, s, "inversion_radius2", "transf_maxR2_1", 1.0);
    vector(k, s, "inversion_add", "transf_addition_constant", Vec3d(0.0));
    number(k, s, "inversion_de_scale", "analyticDE_scale_1", 1.0);
  }
  number(k, s, "fold_value", "transf_folding_value", 2.0);
  number(k, s, "offset", "transf_offset", 0.0);
  vector(k, s, "box_size", "transf_offset_111", Vec3d(1.0));
  // The estimate's constants (josKleinianConstants), read here too so that a file setting
  // them is not told they were left out.
  k.flag("transf_spheres_enabled", true);
  k.number("analyticDE_tweak_005", 0.05);
  k.number("analyticDE_offset_1", 1.0);
  out.push_back(s.str());
}

// The Jos-Kleinian estimate's constants: [fold value where its spheres are on, else 0,
// analyticDE_tweak_005, analyticDE_offset_1].
void josKleinianConstants(FormulaKeys& k, std::vector<std::string>& out) {
  const bool spheres = k.flag("transf_spheres_enabled", true);
  const double fold = k.number("transf_folding_value", 2.0);
  out.push_back("estimate_constants: [" + num(spheres ? fold : 0.0) + ", " +
                num(k.number("analyticDE_tweak_005", 0.05)) + ", " +
                num(k.number("analyticDE_offset_1", 1.0)) + "]");
}

// Formulas 125 and 126, "box fold bulb pow2 V2" and "V3".
void boxFoldBulbPow2(FormulaKeys& k, std::vector<std::string>& out, bool v3) {
  StepText f("box_fold_bulb_pow2_folds");
  if (v3 && part(k, f, "inversion",
                 {"transf_sphere_inversion_enabled_false", false, "transf_start_iterations", 0,
                  "transf_stop_iterations_1", 1})) {
    vector(k, f, "inversion_offset", "transf_offset_000", Vec3d(0.0));
    number(k, f, "inversion_radius2", "transf_scaleG_1", 1.0);
    vector(k, f, "inversion_add", "transf_addition_constant", Vec3d(0.0));
    number(k, f, "inversion_scale", "transf_scaleA_1", 1.0);
  }
  part(k, f, "tglad",
       {nullptr, true, "transf_start_iterations_B", 0, "transf_stop_iterations_B", 250});
  vector(k, f, "tglad_limit", "transf_addition_constant_111", Vec3d(1.0));
  part(k, f, "sphere_fold",
       {nullptr, true, "transf_start_iterations_S", 0, "transf_stop_iterations_S", 250});
  number(k, f, "min_r2", "transf_minR2_p25", 0.25);
  number(k, f, "max_r2", "transf_maxR2_1", 1.0);
  vector(k, f, "sphere_offset", "mandelbox_offset", Vec3d(0.0));
  part(k, f, "scale",
       {nullptr, true, "transf_start_iterations_C", 0, "transf_stop_iterations_C", 250});
  number(k, f, "scale", "transf_scale", 1.0);
  scaleVary(k, f, "transf_scaleB_1", "transf_start_iterations_X", "transf_stop_iterations_X");
  out.push_back(f.str());
  StepText t("benesi_transform");
  if (v3 && benesiWindow(k, t, "transf_function_enabledX_false", "transf_start_iterationsTM",
                         "transf_stop_iterationsTM_1")) {
    t.vector("scale", k.vec3("transf_scale3D_333", Vec3d(3.0))).flag("fold", true);
    vector(k, t, "fold_limit", "transf_addition_constantA_111", Vec3d(1.0));
    t.number("de_add", 0.0);
    out.push_back(t.str());
  }
  StepText s("box_fold_bulb_pow2");
  if (v3) {
    if (part(k, s, "octahedral",
             {"transf_function_enabledD_false", false, "transf_start_iterations_D", 0,
              "transf_stop_iterations_D", 250})) {
      number(k, s, "octahedral_scale", "transf_scaleA_2", 2.0);
      vector(k, s, "octahedral_center", "transf_offset_100", Vec3d(1.0, 0.0, 0.0));
    }
    rotation(k, s, "transf_function_enabledR_false", false);
    if (part(k, s, "menger",
             {"transf_function_enabledF_false", false, "transf_start_iterations_M", 0,
              "transf_stop_iterations_M", 250})) {
      vector(k, s, "menger_add", "transf_addition_constantA_000", Vec3d(0.0));
      number(k, s, "menger_scale", "transf_scale_3", 3.0);
      vector(k, s, "menger_offset", "transf_constant_multiplier_111", Vec3d(1.0));
      flag(k, s, "menger_z_above_1", "transf_function_enabled", true);
    }
    flag(k, s, "de_second_form", "analyticDE_enabled_false", false);
  }
  part(k, s, "bulb",
       {nullptr, true, "transf_start_iterations_A", 0, "transf_stop_iterations_A", 250});
  number(k, s, "z_factor", "boxfold_bulbpow2_z_factor", 5.0);
  number(k, s, "de_scale", "analyticDE_scale_1", 1.0);
  number(k, s, "de_offset2", "analyticDE_offset_2", 1.0);
  number(k, s, "de_offset", "analyticDE_offset_1", 1.0);
  skipColour(k);
  out.push_back(s.str());
}
void boxFoldBulbPow2V2(FormulaKeys& k, std::vector<std::string>& out) {
  boxFoldBulbPow2(k, out, false);
}
void boxFoldBulbPow2V3(FormulaKeys& k, std::vector<std::string>& out) {
  boxFoldBulbPow2(k, out, true);
}

// Formula 21, "bristorbrot"; 20, "benesi".
void bristorbrot(FormulaKeys&, std::vector<std::string>& out) {
  out.push_back("{bristorbrot: {}}");
}
void benesi(FormulaKeys&, std::vector<std::string>& out) { out.push_back("{benesi: {}}"); }

// Formula 66, "benesi pine tree".
void benesiPineTree(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("benesi_pine_tree");
  vector(k, s, "scale", "transf_constant_multiplier_100", Vec3d(1.0, 0.0, 0.0));
  number(k, s, "angle", "transf_angle_0", 0.0);
  out.push_back(s.str());
}

// Formula 71, "riemann sphere msltoe V1".
void riemannSphereMsltoeV1(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("riemann_sphere_msltoe_v1");
  number(k, s, "scale", "transf_scale", 1.0);
  if (k.flag("transf_rotation_enabled", false)) {
    s.flag("rotate", true);
    vector(k, s, "rotation", "transf_rotation", Vec3d(0.0));
  } else {
    k.skip("transf_rotation");
  }
  vector(k, s, "multiplier", "transf_constant_multiplier_441", Vec3d(4.0, 4.0, 1.0));
  vector(k, s, "offset", "transf_addition_constant", Vec3d(0.0));
  flag(k, s, "derivative", "analyticDE_enabled", true);
  number(k, s, "de_scale", "analyticDE_scale_1", 1.0);
  number(k, s, "de_offset", "analyticDE_offset_1", 1.0);
  out.push_back(s.str());
}

// Formula 82, "msltoe donut".
void msltoeDonut(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("msltoe_donut");
  number(k, s, "ring_radius", "donut_ring_radius", 1.0);
  number(k, s, "ring_thickness", "donut_ring_thickness", 0.1);
  const double n = k.number("donut_number", 9.0);
  if (n == 0.0) throw FormulaUnsupported{"donut_number", "0 sectors draw nothing"};
  if (n != 9.0) s.number("number", n);
  number(k, s, "factor", "donut_factor", 3.0);
  k.skip("donut_color");
  out.push_back(s.str());
}

// Formula 79, "quaternion4d".
void quaternion4d(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("quaternion4d");
  const auto m = k.vec4("transf_constant_multiplier_1220", {1.0, 2.0, 2.0, 0.0});
  const auto o = k.vec4("transf_addition_constant_0000", {0.0, 0.0, 0.0, 0.0});
  s.vector("multiplier", Vec3d(m[0], m[1], m[2])).number("multiplier_w", m[3]);
  s.vector("offset", Vec3d(o[0], o[1], o[2])).number("offset_w", o[3]);
  if (part(k, s, "rotate",
           {"transf_function_enabledR_false", false, "transf_start_iterations_R", 0,
            "transf_stop_iterations_R", 250})) {
    vector(k, s, "rotation44a", "transf_rotation44a", Vec3d(0.0));
    vector(k, s, "rotation44b", "transf_rotation44b", Vec3d(0.0));
  }
  out.push_back(s.str());
}

// Formula 93, "mandelbulb kali multi".
void mandelbulbKaliMulti(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("mandelbulb_kali_multi");
  static const std::vector<std::string> kOrder = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"};
  static const std::vector<std::string> kAcos = {"acos", "asin"}, kAtan = {"atan", "atan2"};
  const bool abs = k.flag("transf_function_enabled_false", false);
  const bool ax = k.flag("transf_function_enabledAx_false", false);
  const bool ay = k.flag("transf_function_enabledAy_false", false);
  const bool az = k.flag("transf_function_enabledAz_false", false);
  if (abs && ax) s.flag("abs_x", true);
  if (abs && ay) s.flag("abs_y", true);
  if (abs && az) s.flag("abs_z", true);
  const int order = k.choice("mandelbulbMulti_order_of_xyz", kOrder, 0);
  if (order != 0) s.integer("order", order);
  if (k.choice("mandelbulbMulti_acos_or_asin", kAcos, 0) == 1) s.flag("asin", true);
  if (k.choice("mandelbulbMulti_atan_or_atan2", kAtan, 0) == 1) s.flag("atan2", true);
  const int order2 = k.choice("mandelbulbMulti_order_of_xyz_2", kOrder, 0);
  const int asin2 = k.choice("mandelbulbMulti_acos_or_asin_A", kAcos, 0);
  const int atan2 = k.choice("mandelbulbMulti_atan_or_atan2_A", kAtan, 0);
  if (k.flag("transf_function_enabledx_false", false)) {
    s.integer("order2", order2);
    if (asin2 == 1) s.flag("asin2", true);
    if (atan2 == 1) s.flag("atan2_2", true);
  }
  number(k, s, "beta_offset", "beta_angle_offset", 0.0);
  number(k, s, "alpha_offset", "alpha_angle_offset", 0.0);
  number(k, s, "power", "transf_pwr_8", 8.0);
  number(k, s, "theta_scale", "transf_scaleA_1", 1.0);
  number(k, s, "phi_scale", "transf_scaleB_1", 1.0);
  flag(k, s, "sine_first", "transf_function_enabledBx_false", false);
  flag(k, s, "sine", "transf_function_enabledz_false", false);
  number(k, s, "beta_offset2", "transf_beta_angle_offset", 0.0);
  if (k.flag("analyticDE_enabled_false", false)) {
    number(k, s, "de_power_offset", "analyticDE_offset_1", 1.0);
    number(k, s, "de_scale", "analyticDE_scale_1", 1.0);
    number(k, s, "de_offset", "analyticDE_offset_2", 1.0);
  }
  if (k.flag("transf_addCpixel_enabled_false", false)) {
    s.flag("add_c", true);
    const int orderC = k.choice("mandelbulbMulti_order_of_xyz_C", kOrder, 0);
    if (orderC != 0) s.integer("add_c_order", orderC);
    vector(k, s, "add_c_scale", "transf_constant_multiplierC_111", Vec3d(1.0));
    if (k.flag("transf_alternate_enabled_false", false))
      k.approximate("transf_alternate_enabled_false",
                    "the point's components are reordered afresh each iteration");
  }
  out.push_back(s.str());
}

// Formula 113, "menger smooth".
void mengerSmooth(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("menger_smooth");
  number(k, s, "scale", "transf_scale_3", 3.0);
  number(k, s, "smoothing", "transf_offset_0005", 0.005);
  vector(k, s, "offset", "transf_offset_1105", Vec3d(1.0, 1.0, 0.5));
  rotation(k, s, "transf_rotation_enabled", false);
  if (k.flag("transf_function_enabledz_false", false)) {
    s.flag("mix", true);
    number(k, s, "mix_scale", "transf_scale_1", 1.0);
    s.integer("mix_iteration_a", k.integer("transf_int_A", 0));
    number(k, s, "mix_a", "transf_offsetA_0", 0.0);
    s.integer("mix_iteration_b", k.integer("transf_int_B", 0));
    number(k, s, "mix_b", "transf_offsetB_0", 0.0);
  }
  out.push_back(s.str());
}

// Transform 1055, "transf spherical inv".
void sphericalInv(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("spherical_invert");
  vector(k, s, "offset", "mandelbox_offset", Vec3d(0.0));
  number(k, s, "scale", "transf_scale", 1.0);
  if (k.flag("transf_function_enabledz_false", false)) {
    s.flag("conditional", true);
    number(k, s, "fixed_r2", "mandelbox_folding_fixed_radius", 1.0);
    number(k, s, "min_r2", "transf_minimum_radius_0", 0.0);
    const bool m1 = k.flag("transf_function_enabled_false", false);
    const bool m2 = k.flag("transf_function_enabledx_false", false);
    if (m1 || m2) s.integer("mode", m2 ? 2 : 1);
  }
  vector(k, s, "add", "transf_addition_constant", Vec3d(0.0));
  deTweak(k, s, "de_offset", "analyticDE_offset_0", 0.0);
  out.push_back(s.str());
}

// Transform 1084, "transf sin and cos max".
void sinAndCosMax(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("sin_cos_max");
  flag(k, s, "x", "transf_function_enabledAx", true);
  flag(k, s, "y", "transf_function_enabledAy_false", false);
  flag(k, s, "z", "transf_function_enabledAz_false", false);
  vector(k, s, "sin_period", "transf_constant_multiplierA_111", Vec3d(1.0));
  vector(k, s, "cos_period", "transf_constant_multiplierB_111", Vec3d(1.0));
  number(k, s, "sin_scale", "transf_scaleA_1", 1.0);
  number(k, s, "cos_scale", "transf_scaleB_1", 1.0);
  number(k, s, "product_scale", "transf_scaleC_1", 1.0);
  flag(k, s, "divide", "transf_function_enabled_false", false);
  number(k, s, "scale", "transf_scale", 1.0);
  const int combo = k.choice("combo4", {"type1", "type2", "type3", "type4"}, 0);
  if (k.flag("transf_function_enabledM_false", false)) s.integer("combine", combo + 1);
  deTweak(k, s, "de_offset", "analyticDE_offset_1", 1.0);
  out.push_back(s.str());
}

// Transform 1046, "transf surf fold multi".
void surfFoldMulti(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("surf_fold_multi");
  flag(k, s, "tglad", "transf_function_enabledAx", true);
  flag(k, s, "fold", "transf_function_enabledAy_false", false);
  flag(k, s, "abs", "transf_function_enabledAz_false", false);
  flag(k, s, "box", "transf_function_enabledx_false", false);
  flag(k, s, "double", "transf_function_enabledy_false", false);
  vector(k, s, "limit", "transf_addition_constant_111", Vec3d(1.0));
  number(k, s, "value", "mandelbox_folding_value", 2.0);
  number(k, s, "outer", "transf_offset_2", 2.0);
  number(k, s, "de_scale", "analyticDE_scale_1", 1.0);
  number(k, s, "de_offset", "analyticDE_offset_0", 0.0);
  skipColour(k);
  out.push_back(s.str());
}

// Transform 1036, "transf rotation vary V1".
void rotationVaryV1(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("rotation_vary");
  vector(k, s, "rotation", "transf_rotation", Vec3d(0.0));
  vector(k, s, "vary", "transf_offset_000", Vec3d(0.0));
  const int start = k.integer("transf_start_iterations_250", 250);
  const int stop = k.integer("transf_stop_iterations", 250);
  if (start != 250) s.integer("start", start);
  if (stop != 250) s.integer("stop", stop);
  out.push_back(s.str());
}

// Transform 1020, "transf box fold".
void transfBoxFold(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("box_fold_value");
  number(k, s, "limit", "mandelbox_folding_limit", 1.0);
  number(k, s, "value", "mandelbox_folding_value", 2.0);
  number(k, s, "z_scale", "transf_scale_1", 1.0);
  skipColour(k);
  k.skip("transf_function_enabledCx_false");
  k.skip("transf_function_enabledCy_false");
  out.push_back(s.str());
}

// Transform 1025, "transf abs add tglad fold".
void absAddTgladFold(FormulaKeys& k, std::vector<std::string>& out) {
  StepText s("abs_add_tglad_fold");
  vector(k, s, "limit", "transf_addition_constant", Vec3d(0.0));
  if (part(k, s, "soften",
           {"transf_function_enabled_false", false, "transf_start_iterations_A", 0,
            "transf_stop_iterations_A", 250}))
    vector(k, s, "soften_scale", "transf_offset_000", Vec3d(0.0));
  skipColour(k);
  k.skip("transf_function_enabledCx_false");
  k.skip("transf_function_enabledCy_false");
  out.push_back(s.str());
}

}  // namespace

const std::vector<FormulaMapping>& formulasMore() {
  static const std::vector<FormulaMapping> kTable = {
      {103, "pseudoKleinian", Estimate::PseudoKleinian, false, 1, 100.0, pseudoKleinian,
       kleinianSize},
      {101, "pseudoKleinianStdDE", Estimate::Linear, false, 1, 100.0, pseudoKleinianStd},
      {117, "pseudoKleinianMod2", Estimate::PseudoKleinian, false, 1, 100.0, pseudoKleinianMod2,
       kleinianSize},
      {132, "amazingSurfMod2", Estimate::Linear, false, 0, 100.0, amazingSurfMod2},
      {119, "aboxMod11", Estimate::Linear, false, 0, 100.0, aboxMod11},
      {122, "josKleinian", Estimate::JosKleinian, false, 1, 10.0, josKleinian,
       josKleinianConstants},
      {125, "boxFoldBulbPow2V2", Estimate::Log, false, 0, 100.0, boxFoldBulbPow2V2},
      {126, "boxFoldBulbPow2V3", Estimate::Log, false, 0, 100.0, boxFoldBulbPow2V3},
      {21, "bristorbrot", Estimate::Log, false, 0, 10.0, bristorbrot},
      {66, "benesiPineTree", Estimate::Log, false, 2, 10.0, benesiPineTree},
      {20, "benesi", Estimate::Log, false, 0, 100.0, benesi},
      {71, "riemannSphereMsltoeV1", Estimate::Log, false, 1, 10.0, riemannSphereMsltoeV1},
      {82, "msltoeDonut", Estimate::Linear, true, 1, 4.0, msltoeDonut},
      {79, "quaternion4d", Estimate::Log, false, 0, 10.0, quaternion4d},
      {93, "mandelbulbKaliMulti", Estimate::Log, false, 0, 10.0, mandelbulbKaliMulti},
      {113, "mengerSmooth", Estimate::Ifs, false, 1, 10.0, mengerSmooth},
      {1055, "transfSphericalInv", Estimate::None, false, 1, 100.0, sphericalInv},
      {1084, "transfSinAndCosMax", Estimate::None, false, 1, 100.0, sinAndCosMax},
      {1046, "transfSurfFoldMulti", Estimate::None, false, 1, 100.0, surfFoldMulti},
      {1036, "transfRotationVaryV1", Estimate::None, false, 1, 100.0, rotationVaryV1},
      {1020, "transfBoxFold", Estimate::None, false, 1, 100.0, transfBoxFold},
      {1025, "transfAbsAddTgladFold", Estimate::None, false, 1, 100.0, absAddTgladFold},
  };
  return kTable;
}

}  // namespace rm::fract
