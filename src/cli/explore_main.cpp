// raymarch-explore: the explorer's program, which `raymarch explore ...` runs with the same
// arguments (src/cli/main.cpp), so that only it loads the web server's libraries. Its messages and
// exit statuses are the command line's (exit_codes.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "backends/backends.h"
#include "cli/exit_codes.h"
#include "cli/explore_command.h"
#include "cli/help_format.h"
#include "scene/scene.h"

namespace {

int fail(int status, const std::string& message) {
  std::fprintf(stderr, "raymarch: %s\n", message.c_str());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rm;
  using namespace rm::cli;
  CLI::App app{"raymarch: a fast ray-marching renderer for distance fields and 3D fractals"};
  app.name("raymarch");
  app.require_subcommand(1);
  app.formatter(wrappingHelpFormatter());
  ExploreCommand explore;
  explore.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string what = e.what();
    return fail(kExitUsage, (what.empty() ? std::string("invalid command line") : what) +
                                " (see raymarch explore --help)");
  }
  try {
    return explore.run();
  } catch (const UsageError& e) {
    return fail(kExitUsage, e.what());
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitSceneError;
  } catch (const BackendUnavailable& e) {
    return fail(kExitBackend, e.what());
  } catch (const std::exception& e) {
    return fail(kExitUsage, std::string("explore: ") + e.what());
  }
}
