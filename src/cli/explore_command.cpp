#include "cli/explore_command.h"

#include "import/fract_import.h"

#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "backends/backends.h"
#include "cli/exit_codes.h"
#include "cli/signals.h"
#include "explore/server.h"
#include "scene/scene.h"

namespace rm {
extern const char* const kDefaultSceneText;  // examples/mandelbulb.yaml, built in
}

namespace rm::cli {

namespace fs = std::filesystem;

CLI::App* ExploreCommand::add(CLI::App& app) {
  app_ = app.add_subcommand("explore", kDescription);
  app_->add_option("scene", scene_,
                   "The scene file (.yaml) to open; without one, the built-in Mandelbulb");
  app_->add_option("--port", port_, "The port to listen on; 0: any free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app_->add_option("--listen", listen_,
                   "The address to listen on; other than 127.0.0.1 (this machine only) lets "
                   "other machines reach the explorer, with the printed token")
      ->capture_default_str();
  app_->add_option("--root", root_,
                   "The folder the explorer may read and write files in (default: the scene's "
                   "folder, or the working directory)");
  std::vector<std::string> names;
  for (const BackendInfo& b : backends()) names.push_back(b.name);
  app_->add_option("--backend", backend_,
                   "The renderer of the previews: auto (the GPU where there is one, else cpu), "
                   "cpu, cuda, ...")
      ->check(CLI::IsMember(names))
      ->capture_default_str();
  app_->add_option("--threads", threads_, "Worker threads; 0 (the default): all cores")
      ->check(CLI::Range(0, 1024));
  app_->add_flag("--open", open_, "Open the page in the default browser");
  return app_;
}

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw SceneError(p.string(), 0, 0, "cannot open the scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The raymarch program beside this one, for the background renders.
std::string renderProgram() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("raymarch") : (self.parent_path() / "raymarch").string();
}

}  // namespace

int ExploreCommand::run() {
  explore::ServerOptions o;
  o.listen = listen_;
  o.port = port_;
  o.threads = threads_;
  o.backend = resolveBackend(*parseBackend(backend_));
  const std::string why = unavailableReason(o.backend);
  if (!why.empty()) throw BackendUnavailable(why);
  std::error_code ec;
  const fs::path scene = scene_.empty() ? fs::path() : fs::absolute(scene_);
  o.root = fs::canonical(!root_.empty()    ? fs::path(root_)
                         : !scene_.empty() ? scene.parent_path()
                                           : fs::current_path(),
                         ec);
  if (ec || !fs::is_directory(o.root))
    throw UsageError("--root '" + (root_.empty() ? o.root.string() : root_) + "' is not a folder");
  if (scene_.empty()) {
    o.sceneText = kDefaultSceneText;
  } else {
    o.sceneText = readText(scene);
    const fs::path rel = fs::canonical(scene, ec).lexically_relative(o.root);
    if (ec || rel.empty() || *rel.begin() == "..")
      throw UsageError("the scene '" + scene_ + "' is outside --root '" + o.root.string() + "'");
    o.scene = rel.generic_string();
  }
  std::string shown = scene_.empty() ? "<built-in default scene>" : scene_;
  try {  // a Mandelbulber file opens as its imported scene, saved beside it as NAME.yaml
    if (!scene_.empty() && fract::toSceneText(o.sceneText, o.scene)) shown = o.scene;
  } catch (const fract::FractError& e) {
    throw SceneError(scene_, e.line(), e.column(), e.message());
  }
  parseScene(o.sceneText, shown);  // say now
  o.program = renderProgram();
  if (listen_ != "127.0.0.1" && listen_ != "localhost" && listen_ != "::1")
    std::fprintf(stderr,
                 "raymarch explore: warning: listening on %s: other machines on the network can "
                 "reach the explorer (the token in the address still guards it; the traffic is "
                 "not encrypted)\n",
                 listen_.c_str());
  installSignalHandlers();
  explore::serve(o, interruptFlag(), [&](const std::string& url) {
    std::fprintf(stderr, "raymarch explore: serving %s (files in %s); Ctrl-C stops\n",
                 scene_.empty() ? "the built-in Mandelbulb" : scene_.c_str(), o.root.c_str());
    std::printf("raymarch explore: open %s\n", url.c_str());
    std::fflush(stdout);
    if (open_) {
      const std::string cmd = "xdg-open '" + url + "' >/dev/null 2>&1 &";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "raymarch explore: could not open a browser; open the address\n");
    }
  });
  std::fprintf(stderr, "raymarch explore: stopped\n");
  return 0;
}

}  // namespace rm::cli
