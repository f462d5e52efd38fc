// Mandelbulber's most used formulas as iteration-program steps: what each [fractal_N] key of the
// formula becomes. The steps themselves are in src/sdf/fractals/mandelbulber/.
#include "import/formula_map.h"

namespace rm::fract {
namespace {

// Formula 8, "Mandelbox".
void mandelbox(FormulaKeys& k, std::vector<std::string>& out) {
  const double scale = k.number("mandelbox_scale", 2.0);
  const double limit = k.number("mandelbox_folding_limit", 1.0);
  const double value = k.number("mandelbox_folding_value", 2.0);
  const double minR = k.number("mandelbox_folding_min_radius", 0.5);
  const double fixedR = k.number("mandelbox_folding_fixed_radius", 1.0);
  const Vec3d offset = k.vec3("mandelbox_offset", Vec3d(0.0));
  Vec3d rotation(0.0);
  if (k.flag("mandelbox_main_rotation_enabled", false))
    rotation = k.vec3("mandelbox_rotation_main", Vec3d(0.0));
  if (k.flag("mandelbox_rotations_enabled", false))
    k.approximate("mandelbox_rotations_enabled", "the folds' own rotations are left out");
  out.push_back("{mandelbox: {scale: " + num(scale) + ", folding_limit: " + num(limit) +
                ", folding_value: " + num(value) + ", min_radius: " + num(minR) +
                ", fixed_radius: " + num(fixedR) + ", offset: " + vec(offset) +
                ", rotation: " + vec(rotation) + "}}");
}

}  // namespace

const std::vector<FormulaMapping>& formulasBasic() {
  static const std::vector<FormulaMapping> kTable = {
      {8, "mandelbox", Estimate::Linear, false, 0, 100.0, mandelbox},
  };
  return kTable;
}

}  // namespace rm::fract
