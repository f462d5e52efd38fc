#include "import/fract_file.h"

#include <cctype>

namespace rm::fract {

namespace {

constexpr size_t kMaxFileBytes = 16u << 20;  // the largest example is about 60 KB
constexpr size_t kMaxLineBytes = 64u << 10;
constexpr size_t kMaxKeys = 100000;

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

bool keyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}

}  // namespace

FractError::FractError(const std::string& file, int line, int column, const std::string& what)
    : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         what),
      file_(file),
      message_(what),
      line_(line),
      column_(column) {}

const FractSection* FractFile::section(const std::string& name) const {
  for (const FractSection& s : sections)
    if (s.name == name) return &s;
  return nullptr;
}

bool looksLikeFract(const std::string& text) {
  return text.rfind("# Mandelbulber settings file", 0) == 0 ||
         text.rfind("\xEF\xBB\xBF# Mandelbulber settings file", 0) == 0;
}

FractFile readFractFile(const std::string& text, const std::string& file) {
  FractFile out;
  out.file = file;
  if (text.size() > kMaxFileBytes)
    throw FractError(file, 1, 1,
                     "the file is " + std::to_string(text.size()) + " bytes, more than the " +
                         std::to_string(kMaxFileBytes) + " a settings file may have");
  size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  int lineNo = 0;
  size_t keys = 0;
  bool header = false;
  FractSection* current = nullptr;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++lineNo;
    if (end - start > kMaxLineBytes)
      throw FractError(file, lineNo, 1,
                       "a line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    const std::string raw = text.substr(start, end - start);
    start = end + 1;
    for (size_t i = 0; i < raw.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(raw[i]);
      if (c == 0 || (c < 32 && c != '\t' && c != '\r'))
        throw FractError(
            file, lineNo, static_cast<int>(i) + 1,
            "a control character (byte " + std::to_string(c) + "): this is not a text file");
    }
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.rfind("# Mandelbulber settings file", 0) == 0) header = true;
      if (line.rfind("# version ", 0) == 0) {
        out.version = trim(line.substr(10));
        out.versionLine = lineNo;
      }
      continue;
    }
    if (!header)
      throw FractError(file, lineNo, 1,
                       out.version.empty() && lineNo == 1 && line.rfind("Mandelbulber", 0) == 0
                           ? "a Mandelbulber 1 settings file: open it in Mandelbulber 2 and save "
                             "it, then import that"
                           : "expected a Mandelbulber settings file, which starts with the line "
                             "'# Mandelbulber settings file'");
    const int indent = static_cast<int>(raw.find(line[0])) + 1;
    if (line[0] == '[') {
      if (line.back() != ']' || line.size() < 3)
        throw FractError(file, lineNo, indent, "expected a section name such as [fractal_1]");
      const std::string name = line.substr(1, line.size() - 2);
      for (const FractSection& s : out.sections)
        if (s.name == name)
          throw FractError(
              file, lineNo, indent,
              "section [" + name + "] given twice (first at line " + std::to_string(s.line) + ")");
      out.sections.push_back(FractSection{name, lineNo, {}, {}});
      current = &out.sections.back();
      continue;
    }
    if (current == nullptr)
      throw FractError(file, lineNo, indent, "a setting before the first section");
    // The animation's tables ([frames], [keyframes]) are lines of ';'-separated columns.
    if (current->name == "frames" || current->name == "keyframes") continue;
    size_t k = 0;
    while (k < line.size() && keyChar(line[k])) ++k;
    const std::string key = line.substr(0, k);
    std::string value = k < line.size() ? trim(line.substr(k)) : std::string();
    if (k == 0 || k == line.size() || (line[k] != ' ' && line[k] != '\t') || value.empty() ||
        value.back() != ';') {
      out.skipped.emplace_back(lineNo, line.substr(0, 60));
      continue;
    }
    value = trim(value.substr(0, value.size() - 1));
    auto found = current->keys.find(key);
    if (found != current->keys.end())
      throw FractError(file, lineNo, indent,
                       "'" + key + "' given twice in [" + current->name + "] (first at line " +
                           std::to_string(found->second.line) + ")");
    if (++keys > kMaxKeys)
      throw FractError(file, lineNo, indent,
                       "more than " + std::to_string(kMaxKeys) + " settings in the file");
    const int column = indent + static_cast<int>(line.find_first_not_of(" \t", k));
    current->keys[key] = FractValue{value, lineNo, column};
    current->order.push_back(key);
  }
  if (!header)
    throw FractError(file, 1, 1,
                     "expected a Mandelbulber settings file, which starts with the line "
                     "'# Mandelbulber settings file'");
  return out;
}

}  // namespace rm::fract
