// `raymarch info`: what this machine and build can render with: the CPU and its SIMD width, the
// CUDA runtime, driver and devices, and which backends are available (and why not); with
// --formulas, the named fractal formulas; with a file, the channels and metadata of that EXR.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rm::cli {

class InfoCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  CLI::App* app_ = nullptr;
  bool formulas_ = false;
  std::string file_;  // an EXR to describe instead
};

}  // namespace rm::cli
