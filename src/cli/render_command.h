// `raymarch render`: a scene (file, standard input or the built-in default) with command-line
// changes, rendered by a chosen backend into an image and optional side outputs.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace rm {
struct Scene;
}

namespace rm::cli {

struct RenderArgs;

class RenderCommand {
 public:
  RenderCommand();
  ~RenderCommand();
  // Adds the subcommand and its options to `app`.
  CLI::App* add(CLI::App& app);
  // Runs it; returns the exit status (exit_codes.h).
  int run();

 private:
  int runLocal();
  int runSequence();
  int serveCluster();
  std::unique_ptr<RenderArgs> args_;
};

// `raymarch validate`: reads and compiles scene files (with the same --set changes), one line each.
class ValidateCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::vector<std::string> files_, set_;
  bool strict_ = false;
};

}  // namespace rm::cli
