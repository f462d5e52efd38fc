// The values of one section of a .fract file, read with Mandelbulber's defaults for what the file
// leaves out, each error at the value's line and column. Which keys were read is kept, so that
// the importer can report the ones it left out.
#pragma once

#include <array>
#include <set>
#include <string>
#include <vector>

#include "core/vec.h"
#include "import/formula_map.h"
#include "import/fract_file.h"
#include "import/fract_import.h"

namespace rm::fract {

class SectionValues : public FormulaKeys {
 public:
  SectionValues(const FractFile& file, const FractSection* section, std::vector<ImportNote>& notes)
      : file_(file), section_(section), notes_(notes) {}

  double number(const std::string& key, double def) override;
  int integer(const std::string& key, int def) override;
  Vec3d vec3(const std::string& key, Vec3d def) override;
  bool flag(const std::string& key, bool def) override;
  int choice(const std::string& key, const std::vector<std::string>& words, int def) override;
  bool has(const std::string& key) const override;
  void approximate(const std::string& key, const std::string& how) override;
  void skip(const std::string& key) override { used_.insert(key); }
  // A colour as Mandelbulber writes it: three 16-bit hex numbers ("ffff 8000 0"), as 0..1.
  Vec3d colour(const std::string& key, Vec3d def);
  std::string text(const std::string& key, const std::string& def);
  void ignore(const std::string& key, const std::string& why);
  int line(const std::string& key) const;
  // The keys the file sets in this section that nothing read.
  std::vector<std::string> unread() const;

 private:
  const FractValue* find(const std::string& key);
  [[noreturn]] void fail(const FractValue& v, const std::string& what) const;
  std::vector<double> numbers(const FractValue& v, const std::string& key, size_t count) const;

  const FractFile& file_;
  const FractSection* section_;
  std::vector<ImportNote>& notes_;
  std::set<std::string> used_;
};

// "0,5" and "0.5" alike (files saved under a locale with decimal commas); false if not a number.
bool parseNumber(const std::string& token, double& out);

}  // namespace rm::fract
