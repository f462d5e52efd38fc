// `raymarch explore [SCENE]`: the explorer, a page in the browser to fly through a scene, change
// it live, set keyframes and render (docs/explorer.md). This driver reads the options and the
// scene, starts the server (src/explore) and prints the page's address; Ctrl-C stops it. It is a
// program of its own, raymarch-explore (src/cli/explore_main.cpp), which `raymarch explore` runs:
// the web server's libraries (cpp-httplib with OpenSSL, libjpeg-turbo) then cost `raymarch render`
// nothing at start.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rm::cli {

class ExploreCommand {
 public:
  static constexpr const char* kDescription =
      "Explore a scene in the browser: fly through it, change it live, set keyframes, render";
  CLI::App* add(CLI::App& app);
  int run();

 private:
  CLI::App* app_ = nullptr;
  std::string scene_, root_, listen_ = "127.0.0.1", backend_ = "auto";
  int port_ = 8737, threads_ = 0;
  bool open_ = false;
};

}  // namespace rm::cli
