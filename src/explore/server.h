// `raymarch explore`'s web server: the page's files, and the HTTP API through which the page
// drives the engine (docs/explorer.md). Every request passes the same guards (guard.h): the
// session token, the Host and Origin headers, the body's size and JSON limits, and files only
// inside the root. Each browser tab has its own ViewSession; background renders are Jobs.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

#include "backends/backends.h"

namespace rm::explore {

struct ServerOptions {
  std::string listen = "127.0.0.1";  // the address to bind
  int port = 8737;                   // 0: any free port
  std::filesystem::path root;        // files are read and written only inside it
  std::string scene;                 // the scene to open, relative to the root ("": the default)
  std::string sceneText;             // its text (read by the driver)
  Backend backend = Backend::Cpu;
  int threads = 0;
  std::string program;  // this program's path, for background renders
  std::string token;    // "" : a new random one
};

// Serves until `stop` becomes true (the driver's SIGINT/SIGTERM), then cancels the background
// renders and waits for them. `ready` is called once listening, with the page's URL.
// Throws std::runtime_error when the address cannot be bound.
void serve(const ServerOptions& options, const std::atomic<bool>& stop,
           const std::function<void(const std::string& url)>& ready);

}  // namespace rm::explore
