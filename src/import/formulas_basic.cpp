// Mandelbulber's most used formulas as iteration-program steps: what each [fractal_N] key of the
// formula becomes. The steps themselves are in src/sdf/fractals/mandelbulber/.
#include <string>

#include "import/formula_map.h"

namespace rm::fract {
namespace {

using Steps = std::vector<std::string>;

std::string flag(bool b) { return b ? "true" : "false"; }

// The Mandelbox's sphere fold, rotation and scale keys, as its variants share them.
std::string sphereScaleKeys(FormulaKeys& k) {
  const double scale = k.number("mandelbox_scale", 2.0);
  const double minR = k.number("mandelbox_folding_min_radius", 0.5);
  const double fixedR = k.number("mandelbox_folding_fixed_radius", 1.0);
  const Vec3d offset = k.vec3("mandelbox_offset", Vec3d(0.0));
  Vec3d rotation(0.0);
  if (k.flag("mandelbox_main_rotation_enabled", false))
    rotation = k.vec3("mandelbox_rotation_main", Vec3d(0.0));
  else
    k.skip("mandelbox_rotation_main");
  return "scale: " + num(scale) + ", min_radius: " + num(minR) + ", fixed_radius: " + num(fixedR) +
         ", offset: " + vec(offset) + ", rotation: " + vec(rotation);
}

// Formula 8, "Mandelbox".
void mandelbox(FormulaKeys& k, Steps& out) {
  const double limit = k.number("mandelbox_folding_limit", 1.0);
  const double value = k.number("mandelbox_folding_value", 2.0);
  const bool rotated = k.flag("mandelbox_rotations_enabled", false);
  if (rotated) {
    std::string keys;
    for (int axis = 1; axis <= 3; ++axis)
      for (const char* side : {"neg", "pos"}) {
        const std::string key = std::string("rotation_") + side + "_" + std::to_string(axis);
        keys += ", " + key + ": " + vec(k.vec3("mandelbox_" + key, Vec3d(0.0)));
      }
    out.push_back("{mandelbox_rotated_fold: {folding_limit: " + num(limit) +
                  ", folding_value: " + num(value) + keys + "}}");
  } else {
    for (int axis = 1; axis <= 3; ++axis)
      for (const char* side : {"neg", "pos"})
        k.skip(std::string("mandelbox_rotation_") + side + "_" + std::to_string(axis));
  }
  out.push_back("{mandelbox: {" + sphereScaleKeys(k) + ", folding_limit: " + num(limit) +
                ", folding_value: " + num(value) + ", box_fold: " + flag(!rotated) + "}}");
}

// Formula 7, "Menger sponge".
void mengerSponge(FormulaKeys& k, Steps& out) {
  out.push_back("{menger_sponge: {scale: " + num(k.number("transf_scale_3", 3.0)) + "}}");
}

// Formula 10, "Kaleidoscopic IFS": abs per axis, then each enabled plane, then the rest.
void kaleidoscopicIfs(FormulaKeys& k, Steps& out) {
  std::string axes;
  for (const char* a : {"x", "y", "z"})
    if (k.flag(std::string("IFS_abs_") + a, false))
      axes += (axes.empty() ? "" : ", ") + std::string(a);
  if (!axes.empty()) out.push_back("{abs_fold: {axes: [" + axes + "]}}");
  for (int i = 0; i < 9; ++i) {
    const std::string n = std::to_string(i);
    const char* const keys[4] = {"IFS_direction_", "IFS_rotations_", "IFS_distance_",
                                 "IFS_intensity_"};
    if (!k.flag("IFS_enabled_" + n, false)) {
      for (const char* key : keys) k.skip(key + n);
      continue;
    }
    out.push_back("{ifs_fold: {direction: " + vec(k.vec3("IFS_direction_" + n, Vec3d(1, 0, 0))) +
                  ", rotation: " + vec(k.vec3("IFS_rotations_" + n, Vec3d(0.0))) +
                  ", distance: " + num(k.number("IFS_distance_" + n, 0.0)) +
                  ", intensity: " + num(k.number("IFS_intensity_" + n, 1.0)) + "}}");
  }
  Vec3d rotation(0.0);
  if (k.flag("IFS_rotation_enabled", false))
    rotation = k.vec3("IFS_rotation", Vec3d(0.0));
  else
    k.skip("IFS_rotation");
  k.skip("IFS_edge_enabled");  // Mandelbulber's iteration folds at every edge above 0 regardless
  out.push_back("{kaleidoscopic_ifs: {scale: " + num(k.number("IFS_scale", 2.0)) +
                ", offset: " + vec(k.vec3("IFS_offset", Vec3d(1, 0, 0))) +
                ", edge: " + vec(k.vec3("IFS_edge", Vec3d(0.0))) + ", rotation: " + vec(rotation) +
                ", menger_sponge_mode: " + flag(k.flag("IFS_menger_sponge_mode", false)) + "}}");
}

// The power and angle offsets of the trigonometric bulbs (formulas 2 and 11).
std::string bulbKeys(FormulaKeys& k) {
  k.skip("gamma_angle_offset");  // read by Mandelbulber's other bulbs only
  return "power: " + num(k.number("power", 9.0)) +
         ", alpha_angle_offset: " + num(k.number("alpha_angle_offset", 0.0)) +
         ", beta_angle_offset: " + num(k.number("beta_angle_offset", 0.0));
}

// Formula 2, "Mandelbulb".
void mandelbulb(FormulaKeys& k, Steps& out) {
  out.push_back("{mandelbulb_latitude: {" + bulbKeys(k) + "}}");
}

// Formula 11, "Xenodreambuie".
void xenodreambuie(FormulaKeys& k, Steps& out) {
  out.push_back("{xenodreambuie: {" + bulbKeys(k) + "}}");
}

// Formulas 3, 4 and 5: no keys of their own.
void mandelbulbPower2(FormulaKeys&, Steps& out) { out.push_back("{mandelbulb_power2: {}}"); }
void hypercomplex(FormulaKeys&, Steps& out) { out.push_back("{hypercomplex: {}}"); }
void quaternion(FormulaKeys&, Steps& out) { out.push_back("{quaternion: {}}"); }

// Formula 16, "Box Fold Bulb Pow 2" (estimated by Mandelbulber's delta DE; its analytic
// derivative only with analyticDE_enabled_false).
void boxFoldBulbPow2(FormulaKeys& k, Steps& out) {
  std::string s = "{box_fold_bulb_pow2: {folding_factor: " +
                  num(k.number("boxfold_bulbpow2_folding_factor", 2.0)) +
                  ", z_factor: " + num(k.number("boxfold_bulbpow2_z_factor", 5.0));
  if (k.flag("analyticDE_enabled_false", false))
    s += ", analytic: true, analytic_scale: " + num(k.number("analyticDE_scale_1", 1.0)) +
         ", analytic_offset1: " + num(k.number("analyticDE_offset_1", 1.0)) +
         ", analytic_offset2: " + num(k.number("analyticDE_offset_2", 1.0));
  else
    for (const char* key : {"analyticDE_scale_1", "analyticDE_offset_1", "analyticDE_offset_2"})
      k.skip(key);
  out.push_back(s + "}}");
}

// Formula 19, "Aexion".
void aexion(FormulaKeys& k, Steps& out) {
  std::string s = "{aexion: {cadd: " + num(k.number("cadd", -1.3));
  if (k.flag("analyticDE_enabled", true))
    s += ", analytic_scale: " + num(k.number("analyticDE_scale_1", 1.0)) +
         ", analytic_offset: " + num(k.number("analyticDE_offset_1", 1.0));
  else
    s += ", analytic: false";
  out.push_back(s + "}}");
}

// Formula 37, "Generalized Fold Box".
void generalizedFoldBox(FormulaKeys& k, Steps& out) {
  const int type = k.choice("mandelbox_generalized_fold_type",
                            {"fold_tet", "fold_cube", "fold_oct", "fold_dodeca", "fold_oct_cube",
                             "fold_icosa", "fold_box6", "fold_box5"},
                            0);
  out.push_back("{generalized_fold_box: {" + sphereScaleKeys(k) + ", type: " +
                std::to_string(type) + ", solid: " + num(k.number("mandelbox_solid", 1.0)) +
                ", melt: " + num(k.number("mandelbox_melt", 0.0)) + "}}");
}

// An iteration range's start and stop keys.
std::string range(FormulaKeys& k, const char* name, const std::string& suffix) {
  return std::string(", ") + name +
         "_start: " + std::to_string(k.integer("transf_start_iterations" + suffix, 0)) + ", " +
         name + "_stop: " + std::to_string(k.integer("transf_stop_iterations" + suffix, 250));
}

// Formula 61, "Menger - Mod 1".
void mengerMod1(FormulaKeys& k, Steps& out) {
  std::string s = "{menger_mod1: {scale: " + num(k.number("transf_scale_3", 3.0)) +
                  ", shift: " + vec(k.vec3("transf_constant_multiplier_111", Vec3d(1.0))) +
                  ", translation: " + vec(k.vec3("transf_addition_constant", Vec3d(0.0)));
  if (k.flag("transf_rotation_enabled", false))
    s += ", rotation: " + vec(k.vec3("transf_rotation", Vec3d(0.0))) + range(k, "rotation", "");
  else
    for (const char* key : {"transf_rotation", "transf_start_iterations", "transf_stop_iterations"})
      k.skip(key);
  if (k.flag("transf_function_enabledx_false", false))
    s += ", box_offset_enabled: true, box_offset: " +
         vec(k.vec3("transf_addition_constantA_000", Vec3d(0.0))) + range(k, "box_offset", "_A");
  else
    for (const char* key :
         {"transf_addition_constantA_000", "transf_start_iterations_A", "transf_stop_iterations_A"})
      k.skip(key);
  if (k.flag("transf_function_enabled_false", false))
    s += ", final_scale: true, final_factor: " + num(k.number("transf_scale_1", 1.0)) +
         ", add_iteration_a: " + std::to_string(k.integer("transf_int_A", 0)) +
         ", add_factor_a: " + num(k.number("transf_offset", 0.0)) +
         ", add_iteration_b: " + std::to_string(k.integer("transf_int_B", 0)) +
         ", add_factor_b: " + num(k.number("transf_offset_0", 0.0));
  else
    for (const char* key :
         {"transf_scale_1", "transf_int_A", "transf_offset", "transf_int_B", "transf_offset_0"})
      k.skip(key);
  out.push_back(s + "}}");
}

}  // namespace

const std::vector<FormulaMapping>& formulasBasic() {
  static const std::vector<FormulaMapping> kTable = {
      {2, "mandelbulb", Estimate::Log, false, 0, 10.0, mandelbulb},
      {3, "mandelbulbPower2", Estimate::Log, false, 0, 10.0, mandelbulbPower2},
      {4, "hypercomplex", Estimate::Log, false, 0, 10.0, hypercomplex},
      {5, "quaternion", Estimate::Log, false, 0, 10.0, quaternion},
      {7, "mengerSponge", Estimate::Ifs, false, 1, 10.0, mengerSponge},
      {8, "mandelbox", Estimate::Linear, false, 0, 100.0, mandelbox},
      {10, "kaleidoscopicIfs", Estimate::Ifs, false, 1, 100.0, kaleidoscopicIfs},
      {11, "xenodreambuie", Estimate::Log, false, 0, 10.0, xenodreambuie},
      {16, "boxFoldBulbPow2", Estimate::Linear, true, 0, 10000.0, boxFoldBulbPow2},
      {19, "aexion", Estimate::Log, false, 2, 10000.0, aexion},
      {37, "generalizedFoldBox", Estimate::Linear, false, 0, 100.0, generalizedFoldBox},
      {61, "mengerMod1", Estimate::Ifs, false, 1, 10.0, mengerMod1},
  };
  return kTable;
}

}  // namespace rm::fract
