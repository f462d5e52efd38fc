// More of Mandelbulber's formulas as iteration-program steps (see formulas_basic.cpp).
#include "import/formula_map.h"

namespace rm::fract {

const std::vector<FormulaMapping>& formulasMore() {
  static const std::vector<FormulaMapping> kTable = {};
  return kTable;
}

}  // namespace rm::fract
