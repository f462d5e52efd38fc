// The explorer's HTTP API (docs/explorer.md): each route parses its request through the guards
// (guard.h), calls a tab's ViewSession, the engine's preview or the background Jobs, and answers
// JSON or a frame. Errors are JSON too: a scene's with its line and column.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "explore/guard.h"
#include "explore/jobs.h"
#include "explore/server.h"
#include "explore/view_session.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace rm::explore {

constexpr size_t kMaxBody = 1 << 20;  // bytes of a request body
constexpr int kMaxSessions = 32;      // tabs at once; the one idle longest goes first
constexpr int kMaxRenders = 4;        // background renders running at once
// A tab that asked nothing for this long (its page closed without saying so) is ended when
// another opens.
constexpr std::chrono::minutes kIdleSession{10};

class Api {
 public:
  explicit Api(const ServerOptions& options);
  void route(httplib::Server& server);
  void shutdown();  // frame waits return, sessions end, background renders are cancelled

 private:
  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  Handler guarded(Handler h);
  std::shared_ptr<ViewSession> session(const httplib::Request& req);
  void routeSessions(httplib::Server& server);
  void routeScene(httplib::Server& server);
  void routeFiles(httplib::Server& server);
  void openSession(httplib::Response& res);
  void frame(const httplib::Request& req, httplib::Response& res);
  void save(const httplib::Request& req, httplib::Response& res);
  void render(const httplib::Request& req, httplib::Response& res);
  void download(const httplib::Request& req, httplib::Response& res);
  std::string saveScene(ViewSession& s, const std::string& relative);

  ServerOptions options_;
  FileRoot root_;
  std::string initialText_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<ViewSession>> sessions_;
  Jobs jobs_;
  std::atomic<bool> stopping_{false};
};

}  // namespace rm::explore
