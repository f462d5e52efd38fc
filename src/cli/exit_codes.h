// The command's exit statuses, documented in `raymarch --help` and the README.
#pragma once

#include <stdexcept>

namespace rm::cli {

// A mistake on the command line found after parsing (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum ExitCode : int {
  kExitOk = 0,
  kExitSceneError = 1,   // a scene file (or --set value) is invalid or cannot be read
  kExitUsage = 2,        // the command line is wrong
  kExitOutputError = 3,  // an output cannot be written (or would overwrite an input or another)
  kExitNonFinite =
      4,  // the render produced non-finite samples (drawn black; see --allow-non-finite)
  kExitResources = 5,  // not enough memory for the requested image
  kExitBackend = 6,    // the backend cannot run here (no GPU or driver) or the GPU failed
  kExitCluster = 7,    // a cluster render failed: a rank died, stopped answering or erred
  // 128 + the signal: 130 for SIGINT (Ctrl-C), 143 for SIGTERM; nothing is written.
};

inline constexpr const char* kExitCodesHelp =
    "Exit status: 0 success; 1 invalid scene or --set value; 2 usage error; 3 output error "
    "(cannot write, or an output would replace an input or another output); 4 non-finite samples "
    "in the render (drawn black; --allow-non-finite accepts them); 5 not enough memory; 6 the "
    "backend cannot run here (no CUDA device or driver) or the GPU failed; 7 a rank of an mpirun "
    "render failed or stopped answering; 130/143 interrupted by "
    "SIGINT/SIGTERM (nothing written).";

}  // namespace rm::cli
