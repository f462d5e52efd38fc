// A Mandelbulber 2 settings file (.fract) as text: its header, its sections ([main_parameters],
// [fractal_1] ... [fractal_9], and the animation's [frames] / [keyframes]) and their
// `key value;` lines, each value with its position for messages. No meaning is given to keys
// here: fract_scene.cpp maps them.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rm::fract {

// A file that cannot be read: file, line and column (1-based) and why.
class FractError : public std::runtime_error {
 public:
  FractError(const std::string& file, int line, int column, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, message_;
  int line_, column_;
};

struct FractValue {
  std::string text;  // as written, without the ';'
  int line = 0, column = 0;
};

struct FractSection {
  std::string name;  // "main_parameters", "fractal_1", ...
  int line = 0;
  std::map<std::string, FractValue> keys;
  std::vector<std::string> order;  // the keys as they come in the file
};

struct FractFile {
  std::string file;
  std::string version;  // "2.20", from "# version 2.20"; empty if the file has none
  int versionLine = 0;
  std::vector<FractSection> sections;
  // Lines that are no `key value;` (a description typed into the file): skipped, as Mandelbulber
  // skips them, with their line numbers.
  std::vector<std::pair<int, std::string>> skipped;
  const FractSection* section(const std::string& name) const;
};

// Whether text looks like a Mandelbulber settings file (its first line), for readers that were
// given a file of another name.
bool looksLikeFract(const std::string& text);

// Throws FractError: not a Mandelbulber 2 file, a setting before the first section, a key given
// twice in a section, a file or line over the limits, bytes that are not text.
FractFile readFractFile(const std::string& text, const std::string& file);

}  // namespace rm::fract
