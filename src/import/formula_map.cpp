#include "import/formula_map.h"

#include <cstdio>
#include <cstdlib>

namespace rm::fract {

std::string num(double v) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string vec(const Vec3d& v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }

const FormulaMapping* findFormulaMapping(int id) {
  for (const auto* table : {&formulasBasic(), &formulasMore()})
    for (const FormulaMapping& m : *table)
      if (m.id == id) return &m;
  return nullptr;
}

}  // namespace rm::fract
