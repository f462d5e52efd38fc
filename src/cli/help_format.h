// The --help layout of every command: option descriptions wrapped at 100 columns, each option's
// later lines indented under its first, the description and footer wrapped too.
#pragma once

#include <memory>

namespace CLI {
class FormatterBase;
}

namespace rm::cli {

std::shared_ptr<CLI::FormatterBase> wrappingHelpFormatter();

}  // namespace rm::cli
