// `raymarch explore [SCENE]`: the explorer, a page in the browser to fly through a scene, change
// it live, set keyframes and render (docs/explorer.md). This driver reads the options and the
// scene, starts the server (src/explore) and prints the page's address; Ctrl-C stops it.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rm::cli {

class ExploreCommand {
 public:
  CLI::App* add(CLI::App& app);
  int run();

 private:
  CLI::App* app_ = nullptr;
  std::string scene_, root_, listen_ = "127.0.0.1", backend_ = "auto";
  int port_ = 8737, threads_ = 0;
  bool open_ = false;
};

}  // namespace rm::cli
