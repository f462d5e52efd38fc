// How a Mandelbulber formula becomes iteration-program steps: one mapping per formula number,
// listed in the formula tables (formulas_*.cpp, joined in formula_map.cpp). The importer
// (fract_import.cpp) finds a file's formulas here, reads each [fractal_N] section through
// FormulaKeys, and schedules the steps a mapping writes over the iterations of Mandelbulber's
// hybrid sequence.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/vec.h"

namespace rm::fract {

using Vec3d = Vec3<double>;

// A file uses a formula's setting that the steps cannot reproduce at all.
struct FormulaUnsupported {
  std::string key, why;
};

// One [fractal_N] section, with Mandelbulber's default for every key a file leaves out ("only
// modified parameters"). A key the mapping never reads but the file sets is reported as
// ignored; approximate() reports one that is read but not reproduced exactly.
class FormulaKeys {
 public:
  virtual ~FormulaKeys() = default;
  virtual double number(const std::string& key, double def) = 0;
  virtual int integer(const std::string& key, int def) = 0;
  virtual Vec3d vec3(const std::string& key, Vec3d def) = 0;
  virtual bool flag(const std::string& key, bool def) = 0;
  // A choice Mandelbulber writes as its number or, in newer files, its word ("fold_cube"):
  // words[i] is choice i.
  virtual int choice(const std::string& key, const std::vector<std::string>& words, int def) = 0;
  // A four-component value (Mandelbulber's 4D keys, such as transf_addition_constant_0000). This
  // default knows the default only: a file that sets the key is refused.
  virtual std::array<double, 4> vec4(const std::string& key, std::array<double, 4> def) {
    if (has(key)) throw FormulaUnsupported{key, "four-component values are not read yet"};
    return def;
  }
  // Whether the file sets the key (in this section).
  virtual bool has(const std::string& key) const = 0;
  virtual void approximate(const std::string& key, const std::string& how) = 0;
  // Keys a mapping knows it can leave alone (colouring-only values): not reported.
  virtual void skip(const std::string& key) = 0;
};

// The estimate Mandelbulber uses for a formula (its analytic DE function).
enum class Estimate { Linear, Log, Ifs, PseudoKleinian, JosKleinian, MaxAxis, None };

struct FormulaMapping {
  int id;             // Mandelbulber's formula number (the `formula_N ID;` value)
  const char* name;   // Mandelbulber's internal name, for messages ("mandelbox")
  Estimate estimate;  // its analytic DE function
  bool deltaDE;       // Mandelbulber computes its DE numerically by default (delta DE)
  int cpixel;         // 0: Mandelbulber adds c after it by default; 1: not by default;
                      // 2: the formula adds it itself (never after)
  double bailout;     // its default bailout
  // Writes the formula's steps, each a YAML flow map such as "{mandelbox: {scale: 2}}", without
  // iteration ranges (the importer adds them). A mapping may fail with FormulaUnsupported.
  void (*steps)(FormulaKeys& keys, std::vector<std::string>& out);
  // For the pseudo-Kleinian and Jos-Kleinian estimates, whose constants Mandelbulber takes from
  // a formula's section: writes them as keys of the `fractal`, such as "size: 0.7" (the
  // pseudo-Kleinian estimate's aux.pseudoKleinianDE, set by the formula every iteration) or
  // "estimate_constants: [2, 0.05, 1]" (the Jos-Kleinian one's, from the first formula's
  // section); nullptr where the formula has none.
  void (*estimateKeys)(FormulaKeys& keys, std::vector<std::string>& out) = nullptr;
};

// A number as YAML writes it (shortest round trip), for mappings building step text.
std::string num(double v);
std::string vec(const Vec3d& v);

// Mandelbulber's name for its formula `id` ("mandelbox"); nullptr for a number it does not have.
const char* mandelbulberFormulaName(int id);

// The mapping for Mandelbulber's formula `id`; nullptr if raymarch has none.
const FormulaMapping* findFormulaMapping(int id);

// The formula tables (one per file).
const std::vector<FormulaMapping>& formulasBasic();
const std::vector<FormulaMapping>& formulasMore();

}  // namespace rm::fract
