// The raymarch command line: render, validate, bench. A thin layer over the engine library; every
// failure ends in a one-line message and a documented exit status (exit_codes.h).
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "cli/exit_codes.h"
#include "cli/explore_command.h"
#include "cli/help_format.h"
#include "cli/import_command.h"
#include "cli/info_command.h"
#include "cli/mesh_command.h"
#include "cli/render_command.h"
#include "cli/scaling.h"
#include "cluster/mpi_session.h"
#include "core/suggest.h"
#include "io/atomic_file.h"
#include "scene/scene.h"

namespace {

using namespace rm;
using namespace rm::cli;

constexpr const char* kCommands[] = {"render",  "validate", "import", "mesh",
                                     "explore", "bench",    "info"};

// Under mpirun every rank reads the same command line: rank 0 alone reports its mistakes.
bool quietRank() {
  const cluster::MpiSession* s = cluster::currentMpiSession();
  return s && s->rank() != 0;
}

// For an option the command line did not expect: the nearest option of the command it names
// (argv[1], and bench's own command after it), as " (did you mean '--width'?)", or "".
std::string optionHint(CLI::App& app, const std::string& message, int argc, char** argv) {
  const std::string marker = "not expected: ";
  const size_t at = message.find(marker);
  if (at == std::string::npos || argc < 2) return "";
  std::string word = message.substr(at + marker.size());
  word = word.substr(0, word.find(' '));
  if (word.rfind("--", 0) != 0) return "";
  CLI::App* command = nullptr;
  try {
    command = app.get_subcommand(argv[1]);
    if (argc > 2 && !command->get_subcommands({}).empty() && argv[2][0] != '-')
      command = command->get_subcommand(argv[2]);
  } catch (const CLI::OptionNotFound&) {
    return "";
  }
  std::vector<std::string> names;
  for (const CLI::Option* o : command->get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  return didYouMean(word.substr(0, word.find('=')), names);
}

int fail(int status, const std::string& message) {
  if (!quietRank()) std::fprintf(stderr, "raymarch: %s\n", message.c_str());
  return status;
}

// `raymarch explore ...`: the explorer's program beside this one, with the same arguments.
int runExplorer(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string program =
      ((ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) /
       "raymarch-explore")
          .string();
  argv[0] = const_cast<char*>(program.c_str());
  execv(program.c_str(), argv);
  return fail(kExitUsage, "explore: cannot run " + program + " (" + std::strerror(errno) +
                              "); build it: cmake --build build --target raymarch-explore");
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<cluster::MpiSession> mpi;
  try {
    mpi = cluster::MpiSession::startIfLaunched(argc, argv);
  } catch (const cluster::ClusterError& e) {
    return fail(kExitCluster, e.what());
  }
  CLI::App app{"raymarch: a fast ray-marching renderer for distance fields and 3D fractals"};
  app.require_subcommand(1);
  app.formatter(wrappingHelpFormatter());  // every command added below inherits it
  app.set_version_flag("--version", "raymarch " RAYMARCH_VERSION);
  app.footer(std::string("Run 'raymarch COMMAND --help' for a command's options, e.g. "
                         "'raymarch render --help'.\n") +
             kExitCodesHelp);

  RenderCommand render;
  ValidateCommand validate;
  ScalingCommand scaling;
  InfoCommand info;
  CLI::App* renderApp = render.add(app);
  CLI::App* validateApp = validate.add(app);
  ImportCommand import;
  CLI::App* importApp = import.add(app);
  MeshCommand mesh;
  CLI::App* meshApp = mesh.add(app);
  // Listed here; run by its own program (explore_command.h), before anything is parsed.
  app.add_subcommand("explore", ExploreCommand::kDescription);
  if (argc > 1 && std::strcmp(argv[1], "explore") == 0) return runExplorer(argv);
  CLI::App* bench = app.add_subcommand(
      "bench", "Benchmarks: how the render scales with threads and decomposition strategies");
  bench->require_subcommand(1);
  CLI::App* scalingApp = scaling.add(*bench);
  CLI::App* infoApp = info.add(app);

  // No command, or an unknown one: say which there are (CLI11 would say "A subcommand is
  // required").
  if (argc == 1)
    return fail(kExitUsage,
                "no command given; the commands are render, validate, import, mesh, explore, bench "
                "and info (see "
                "raymarch "
                "--help)");
  if (argv[1][0] != '-') {
    bool known = false;
    for (const char* c : kCommands) known = known || std::strcmp(argv[1], c) == 0;
    if (!known)
      return fail(
          kExitUsage,
          std::string("unknown command '") + argv[1] + "'" +
              didYouMean(argv[1],
                         std::vector<std::string>(std::begin(kCommands), std::end(kCommands))) +
              "; the commands are render, validate, import, mesh, explore, bench and info (see "
              "raymarch --help)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    if (quietRank()) return 0;
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string what = e.what();
    return fail(kExitUsage, (what.empty() ? std::string("invalid command line") : what) +
                                optionHint(app, what, argc, argv) +
                                " (see raymarch --help, or raymarch COMMAND --help)");
  }
  try {
    if (*renderApp) return render.run();
    if (*validateApp) return validate.run();
    if (*importApp) return import.run();
    if (*meshApp) return mesh.run();
    if (*scalingApp) return scaling.run();
    if (*infoApp) return info.run();
    return fail(kExitUsage, "no command given (see raymarch --help)");
  } catch (const UsageError& e) {
    return fail(kExitUsage, e.what());
  } catch (const SceneError& e) {
    if (!quietRank()) std::fprintf(stderr, "%s\n", e.what());
    return kExitSceneError;
  } catch (const io::FileError& e) {
    return fail(kExitOutputError, e.what());
  } catch (const BackendUnavailable& e) {
    return fail(kExitBackend, e.what());
  } catch (const UnsupportedJob& e) {  // what the backend says it cannot render
    return fail(kExitBackend, e.what());
  } catch (const cluster::ClusterError& e) {
    return fail(kExitCluster, std::string("the cluster render failed: ") + e.what());
  } catch (const gpu::GpuError& e) {
    return fail(kExitBackend, std::string("the GPU failed: ") + e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitResources, "out of memory (render a smaller image: --scale, --width)");
  } catch (const std::exception& e) {
    return fail(kExitSceneError, e.what());
  }
}
