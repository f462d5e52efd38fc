#include "explore/server.h"

#include <httplib.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "explore/api.h"
#include "explore/guard.h"
#include "explore/web_assets.h"

namespace rm::explore {

namespace {

void sendJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // Text that is not UTF-8 (a message cut inside a character, a file's name) is replaced, not
  // thrown.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

std::string tokenOf(const httplib::Request& req) {
  if (req.has_header("X-Raymarch-Token")) return req.get_header_value("X-Raymarch-Token");
  if (req.has_param("token")) return req.get_param_value("token");
  return "";
}

// The guards every request passes before any handler sees it: Host (no DNS rebinding), Origin
// (no other site driving the renderer), the token.
httplib::Server::HandlerResponse guard(const HostPolicy& policy, const std::string& token,
                                       const httplib::Request& req, httplib::Response& res) {
  if (!hostAllowed(policy, req.get_header_value("Host"))) {
    sendJson(res, 403, {{"error", "this server answers requests for its own address only"}});
    return httplib::Server::HandlerResponse::Handled;
  }
  if (req.has_header("Origin") && !originAllowed(policy, req.get_header_value("Origin"))) {
    sendJson(res, 403, {{"error", "requests from other sites are refused"}});
    return httplib::Server::HandlerResponse::Handled;
  }
  if (!tokenMatches(token, tokenOf(req))) {
    sendJson(res, 403,
             {{"error",
               "this request lacks the session token: open the address raymarch explore printed, "
               "with its ?token=..."}});
    return httplib::Server::HandlerResponse::Handled;
  }
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  return httplib::Server::HandlerResponse::Unhandled;
}

// The page's files, compiled into the program; the token is put into the page.
void serveAssets(httplib::Server& server, const std::string& token) {
  server.Get(R"(/([A-Za-z0-9_.-]*))", [token](const httplib::Request& req, httplib::Response& res) {
    const std::string name = req.matches[1].str().empty() ? "index.html" : req.matches[1].str();
    const WebAsset* a = findWebAsset(name);
    if (!a) return sendJson(res, 404, {{"error", "no such page: /" + name}});
    std::string body(reinterpret_cast<const char*>(a->data), a->size);
    if (name == "index.html") {
      for (size_t at; (at = body.find("{{TOKEN}}")) != std::string::npos;)
        body.replace(at, 9, token);
      res.set_header("Content-Security-Policy",
                     "default-src 'self'; img-src 'self' blob: data:; style-src 'self' "
                     "'unsafe-inline'; connect-src 'self'");
    }
    res.set_content(body, a->type);
  });
}

std::string urlOf(const std::string& listen, int port, const std::string& token) {
  const bool any = listen == "0.0.0.0" || listen == "::" || listen.empty();
  std::string host = any ? "127.0.0.1" : listen;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(port) + "/?token=" + token;
}

}  // namespace

void serve(const ServerOptions& options, const std::atomic<bool>& stop,
           const std::function<void(const std::string& url)>& ready) {
  const std::string token = options.token.empty() ? newToken() : options.token;
  httplib::Server server;
  // A thread per connection in use: the tabs' frame waits, their requests, and idle keep-alive
  // connections (closed after 5 s).
  server.new_task_queue = [] { return new httplib::ThreadPool(64); };
  server.set_keep_alive_timeout(5);
  // A frame's headers and body go as two writes: without this, Nagle's algorithm holds the body
  // until the browser acknowledges the headers, which it delays by up to 40 ms.
  server.set_tcp_nodelay(true);
  server.set_payload_max_length(kMaxBody);
  server.set_read_timeout(5, 0);
  server.set_keep_alive_max_count(1000);
  const int port = options.port == 0
                       ? server.bind_to_any_port(options.listen)
                       : (server.bind_to_port(options.listen, options.port) ? options.port : -1);
  if (port < 0)
    throw std::runtime_error("cannot listen on " + options.listen + ":" +
                             std::to_string(options.port) +
                             " (is another program using the port? try --port 0 for a free one)");
  const HostPolicy policy = localHostPolicy(port, options.listen);
  server.set_pre_routing_handler(
      [&policy, &token](const httplib::Request& req, httplib::Response& res) {
        return guard(policy, token, req, res);
      });
  // httplib's own answers (no such route, a request it cannot read) as JSON too.
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* what = res.status == 404   ? "no such page or request"
                       : res.status == 413 ? "the request is too large"
                                           : "the request could not be read";
    res.set_content(json{{"error", what}}.dump(), "application/json");
  });
  Api api(options);
  api.route(server);
  serveAssets(server, token);
  std::atomic<bool> ended{false};
  std::thread watcher([&] {
    while (!stop && !ended) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    api.shutdown();  // long polls return, renders stop
    server.stop();
  });
  ready(urlOf(options.listen, port, token));
  server.listen_after_bind();
  ended = true;
  watcher.join();
}

}  // namespace rm::explore
