// The --help layout of every command: wrapped at 100 columns.
#include "cli/help_format.h"

#include <CLI/CLI.hpp>
#include <memory>
#include <sstream>
#include <string>

namespace rm::cli {
namespace {

// Each line of `text` wrapped at `width` columns (words kept whole).
std::string wrapText(const std::string& text, size_t width) {
  std::string out;
  std::istringstream lines(text);
  for (std::string paragraph; std::getline(lines, paragraph);) {
    std::string line;
    std::istringstream words(paragraph);
    for (std::string w; words >> w;) {
      if (!line.empty() && line.size() + 1 + w.size() > width) {
        out += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + w;
    }
    out += line + "\n";
  }
  if (!out.empty()) out.pop_back();
  return out;
}

// --help for a terminal: wrapped at 100 columns, each option's later lines indented under its
// first.
class WrappingFormatter : public CLI::Formatter {
 public:
  WrappingFormatter() { column_width(32); }
  std::string make_option_desc(const CLI::Option* opt) const override {
    return wrapText(CLI::Formatter::make_option_desc(opt), 100 - get_column_width());
  }
  std::string make_description(const CLI::App* app) const override {
    return wrapText(CLI::Formatter::make_description(app), 100) + "\n";
  }
  std::string make_subcommand(const CLI::App* sub) const override {
    std::stringstream out;
    CLI::detail::format_help(out, sub->get_display_name(true),
                             wrapText(sub->get_description(), 100 - get_column_width()),
                             get_column_width());
    return out.str();
  }
  std::string make_footer(const CLI::App* app) const override {
    return wrapText(CLI::Formatter::make_footer(app), 100) + "\n";
  }
};

}  // namespace

std::shared_ptr<CLI::FormatterBase> wrappingHelpFormatter() {
  return std::make_shared<WrappingFormatter>();
}

}  // namespace rm::cli
