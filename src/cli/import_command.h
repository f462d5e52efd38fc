// `raymarch import FILE.fract -o scene.yaml`: a Mandelbulber 2 settings file as a raymarch scene
// file, with what the import left out or approximated printed (and kept as comments at the top).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rm {
struct Scene;
}

namespace rm::cli {

class ImportCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  std::string input_, output_ = "-";
  bool strict_ = false;
};

// Prints a scene's import notes to standard error (once per process); with strict, throws a
// SceneError naming the first of them instead.
void reportImportNotes(const rm::Scene& scene, bool strict);

}  // namespace rm::cli
