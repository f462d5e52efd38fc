#include "explore/api.h"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/atomic_file.h"
#include "scene/fractal_library.h"

namespace rm::explore {

namespace {

void sendJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // Text that is not UTF-8 (a message cut inside a character, a file's name) is replaced, not
  // thrown.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void ok(httplib::Response& res, const json& body) { sendJson(res, 200, body); }

json bodyOf(const httplib::Request& req) { return parseRequestBody(req.body, kMaxBody); }

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw PathRefused("cannot read '" + p.filename().string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A scene file's name for a render's outputs: its stem.
std::string stemOf(const std::string& file) {
  const std::string stem = std::filesystem::path(file.empty() ? "untitled" : file).stem().string();
  return stem.empty() ? "untitled" : stem;
}

// A render's output as the user named it: a .png or .exr inside the root; a sequence's with one
// frame number (%d, %04d), a still's with none. The pattern is used as a format: nothing else may
// follow a '%'.
void checkOutputName(const std::string& output, bool sequence) {
  const std::string ext = std::filesystem::path(output).extension().string();
  if (ext != ".png" && ext != ".exr")
    throw BadRequest(400, "'output': expected a .png or .exr file name, got '" + output + "'");
  int numbers = 0;
  for (size_t i = output.find('%'); i != std::string::npos; i = output.find('%', i + 1)) {
    size_t j = i + 1;
    while (j < output.size() && j < i + 4 && std::isdigit(static_cast<unsigned char>(output[j])))
      ++j;
    if (j >= output.size() || output[j] != 'd')
      throw BadRequest(400, "'output': a '%' must start a frame number such as %04d");
    ++numbers;
  }
  if (sequence ? numbers != 1 : numbers != 0)
    throw BadRequest(400, sequence ? "'output': a sequence's name needs one frame number (%04d)"
                                   : "'output': a still's name has no frame number");
}

}  // namespace

Api::Api(const ServerOptions& options)
    : options_(options),
      root_(options.root),
      initialText_(options.sceneText),
      jobs_(options.program) {}

void Api::shutdown() {
  stopping_ = true;
  jobs_.cancelAll();
  std::map<std::string, std::shared_ptr<ViewSession>> ended;  // stopped outside the lock
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ended.swap(sessions_);
  }
}

// Every handler's errors as JSON: a scene's with its position, a refused path as 403.
Api::Handler Api::guarded(Handler h) {
  // Files in messages by their names in the root, as the page shows them.
  const std::string prefix = root_.root().string() + "/";
  auto inRoot = [prefix](std::string s) {
    for (size_t at; (at = s.find(prefix)) != std::string::npos;) s.erase(at, prefix.size());
    return s;
  };
  return [h, inRoot](const httplib::Request& req, httplib::Response& res) {
    try {
      h(req, res);
    } catch (const SceneError& e) {
      json j = {{"error", inRoot(e.what())}, {"file", inRoot(e.file())}};
      if (e.line() > 0) j["line"] = e.line(), j["column"] = e.column();
      sendJson(res, 400, j);
    } catch (const BadRequest& e) {
      sendJson(res, e.status, {{"error", e.what()}});
    } catch (const PathRefused& e) {
      sendJson(res, 403, {{"error", e.what()}});
    } catch (const std::exception& e) {
      sendJson(res, 500, {{"error", e.what()}});
    }
  };
}

std::shared_ptr<ViewSession> Api::session(const httplib::Request& req) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = sessions_.find(req.matches[1].str());
  if (it == sessions_.end())
    throw BadRequest(404, "no such session (it ended; reload the page for a new one)");
  it->second->touch();
  return it->second;
}

void Api::route(httplib::Server& server) {
  routeSessions(server);
  routeScene(server);
  routeFiles(server);
}

void Api::routeSessions(httplib::Server& server) {
  server.Post("/api/sessions", guarded([this](const httplib::Request&, httplib::Response& res) {
                openSession(res);
              }));
  server.Post(R"(/api/sessions/([0-9a-f]+)/close)",
              guarded([this](const httplib::Request& req, httplib::Response& res) {
                std::shared_ptr<ViewSession> gone;
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  auto it = sessions_.find(req.matches[1].str());
                  if (it != sessions_.end()) gone = it->second, sessions_.erase(it);
                }
                gone.reset();  // its preview stops here, outside the lock
                ok(res, {{"closed", true}});
              }));
  server.Get(
      R"(/api/sessions/([0-9a-f]+)/frame)",
      guarded([this](const httplib::Request& req, httplib::Response& res) { frame(req, res); }));
}

// A new tab's session, on the scene the explorer was started with. Tabs idle too long, and past
// the limit the one idle longest, end (their previews stop outside the lock).
void Api::openSession(httplib::Response& res) {
  auto s = std::make_shared<ViewSession>(root_, options_.backend, options_.threads, initialText_,
                                         options_.scene);
  const std::string id = newToken().substr(0, 16);
  std::vector<std::shared_ptr<ViewSession>> ended;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      if (now - it->second->lastUsed() > kIdleSession) ended.push_back(it->second);
      it = now - it->second->lastUsed() > kIdleSession ? sessions_.erase(it) : std::next(it);
    }
    if (static_cast<int>(sessions_.size()) >= kMaxSessions) {
      auto oldest = std::min_element(sessions_.begin(), sessions_.end(), [](auto& a, auto& b) {
        return a.second->lastUsed() < b.second->lastUsed();
      });
      ended.push_back(oldest->second);
      sessions_.erase(oldest);
    }
    sessions_[id] = s;
  }
  ended.clear();
  json formulas = json::array();
  for (const FractalFormula& f : fractalFormulas())
    formulas.push_back({{"name", f.name}, {"description", f.description}});
  ok(res, {{"session", id},
           {"state", s->state()},
           {"formulas", formulas},
           {"backend", s->preview().backend()}});
}

void Api::frame(const httplib::Request& req, httplib::Response& res) {
  std::shared_ptr<ViewSession> s = session(req);
  uint64_t after = 0;
  if (req.has_param("after")) {
    const std::string a = req.get_param_value("after");
    if (a.empty() || a.size() > 19 || a.find_first_not_of("0123456789") != std::string::npos)
      throw BadRequest(400, "'after': expected a frame number");
    after = std::stoull(a);
  }
  PreviewFrame f;
  bool got = false;
  for (int i = 0; i < 50 && !got && !stopping_; ++i)  // up to 5 s, in steps that see a stop
    got = s->preview().waitFrame(after, std::chrono::milliseconds(100), f);
  if (!got) {
    const std::string error = s->preview().error();
    if (!error.empty()) return sendJson(res, 500, {{"error", error}});
    res.status = 204;
    return;
  }
  auto num = [](double v) {
    std::ostringstream ss;
    ss << v;
    return ss.str();
  };
  res.set_header("X-Frame", std::to_string(f.seq));
  res.set_header("X-Generation", std::to_string(f.generation));
  res.set_header("X-Width", std::to_string(f.width));
  res.set_header("X-Height", std::to_string(f.height));
  res.set_header("X-Scale", num(f.scale));
  res.set_header("X-Samples", std::to_string(f.samples));
  res.set_header("X-Spp", std::to_string(f.spp));
  res.set_header("X-Frame-Ms", num(f.renderMs));
  res.set_header("X-Input-Ms", num(f.inputMs));
  res.set_header("X-Encode-Ms", num(f.encodeMs));
  res.set_header("X-Backend", s->preview().backend());
  res.set_header("X-Complete", f.complete ? "1" : "0");
  res.set_content(f.image, "image/jpeg");
}

void Api::routeScene(httplib::Server& server) {
  const std::string S = R"(/api/sessions/([0-9a-f]+))";
  server.Post(S + "/camera", guarded([this](const httplib::Request& req, httplib::Response& res) {
                ok(res, session(req)->setCamera(bodyOf(req)));
              }));
  server.Post(
      S + "/set", guarded([this](const httplib::Request& req, httplib::Response& res) {
        const json body = bodyOf(req);
        if (!body.contains("edits") || !body["edits"].is_array() || body["edits"].size() > 256)
          throw BadRequest(400, "'edits': expected a list of {key, value} (at most 256)");
        SceneTextEdit e;
        for (const json& item : body["edits"]) {
          const std::string key = stringField(item, "key");
          e.set.push_back({key, stringField(item, "value"), "the explorer's " + key});
        }
        ok(res, session(req)->edit(e));
      }));
  server.Post(S + "/yaml", guarded([this](const httplib::Request& req, httplib::Response& res) {
                ok(res, session(req)->replaceText(stringField(bodyOf(req), "yaml")));
              }));
  server.Post(S + "/time", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const json body = bodyOf(req);
                std::optional<double> t;
                if (body.contains("time") && !body["time"].is_null()) t = numberField(body, "time");
                ok(res, session(req)->showTime(t));
              }));
  server.Post(S + "/keyframes",
              guarded([this](const httplib::Request& req, httplib::Response& res) {
                ok(res, session(req)->addKey(numberField(bodyOf(req), "time")));
              }));
  server.Post(S + "/keyframes/delete",
              guarded([this](const httplib::Request& req, httplib::Response& res) {
                ok(res, session(req)->deleteKey(numberField(bodyOf(req), "time")));
              }));
  server.Get(S + "/pick", guarded([this](const httplib::Request& req, httplib::Response& res) {
               auto fraction = [&](const char* name) {
                 const std::string v = req.get_param_value(name);
                 char* end = nullptr;
                 const double d = std::strtod(v.c_str(), &end);
                 if (v.empty() || *end || !(d >= 0.0 && d <= 1.0))
                   throw BadRequest(400, std::string("'") + name +
                                             "': expected a fraction of the image from 0 to 1");
                 return d;
               };
               ok(res, session(req)->pick(fraction("x"), fraction("y")));
             }));
  server.Get(S + "/distance", guarded([this](const httplib::Request& req, httplib::Response& res) {
               ok(res, {{"distance", session(req)->distanceAtCamera()}});
             }));
  server.Get("/api/formulas", guarded([](const httplib::Request&, httplib::Response& res) {
               json out = json::array();
               for (const FractalFormula& f : fractalFormulas())
                 out.push_back({{"name", f.name}, {"description", f.description}});
               ok(res, out);
             }));
}

std::string Api::saveScene(ViewSession& s, const std::string& relative) {
  const std::filesystem::path target = root_.forWriting(relative);
  io::writeTextFile(target.string(), s.text(), nullptr);
  const std::string name = root_.relativeName(target);
  s.setFile(name);
  return name;
}

void Api::save(const httplib::Request& req, httplib::Response& res) {
  std::shared_ptr<ViewSession> s = session(req);
  const json body = bodyOf(req);
  std::string path = body.contains("path") ? stringField(body, "path") : s->file();
  if (path.empty()) path = "untitled.yaml";
  if (std::filesystem::path(path).extension() != ".yaml" &&
      std::filesystem::path(path).extension() != ".yml")
    throw BadRequest(400, "'" + path + "': a scene is saved as a .yaml file");
  const std::string name = saveScene(*s, path);
  ok(res, {{"path", name}, {"state", s->state()}});
}

// A final still or sequence of the scene as saved: the tab's text is saved first (to its file,
// or renders/<name>.yaml when it has none), then rendered by the command line.
void Api::render(const httplib::Request& req, httplib::Response& res) {
  std::shared_ptr<ViewSession> s = session(req);
  const json body = bodyOf(req);
  JobSpec spec;
  spec.kind = body.contains("kind") ? stringField(body, "kind") : "still";
  if (spec.kind != "still" && spec.kind != "sequence")
    throw BadRequest(400, "'kind': expected still or sequence");
  const std::string file = s->file();
  const std::string sceneFile = file.empty() ? "renders/untitled.yaml" : file;
  const std::string stem = stemOf(sceneFile);
  std::string output = body.contains("output") ? stringField(body, "output")
                       : spec.kind == "still"  ? "renders/" + stem + ".png"
                                               : "renders/" + stem + "_%04d.png";
  checkOutputName(output, spec.kind == "sequence");  // before anything is written
  root_.forWriting(output);
  saveScene(*s, sceneFile);
  spec.scene = root_.forReading(sceneFile).string();
  spec.output = root_.forWriting(output).string();
  if (spec.kind == "still") {
    spec.outputs = {output};
  } else {
    // The frames' names, as the command line numbers them.
    const json st = s->state();
    const int frames = st["animation"].is_null() ? 0 : st["animation"]["frames"].get<int>();
    if (frames == 0)
      throw BadRequest(400, "the scene has no animation: add keyframes first (Keyframes tab)");
    if (frames > 100000)
      throw BadRequest(400, "the explorer renders sequences of 100000 frames at most");
    for (int f = 0; f < frames; ++f) {
      char name[1100];
      std::snprintf(name, sizeof name, output.c_str(), f);
      root_.forWriting(name);  // each frame: inside the root, not through a link
      spec.outputs.push_back(name);
    }
    // The frames as a video too (the command line's --video, with ffmpeg).
    if (body.contains("video") && body["video"].is_boolean() && body["video"].get<bool>()) {
      const std::string video = "renders/" + stem + ".mp4";
      spec.args = {"--video", root_.forWriting(video).string()};
      spec.outputs.insert(spec.outputs.begin(), video);
    }
  }
  if (jobs_.running() >= kMaxRenders)
    throw BadRequest(429, "renders already running: " + std::to_string(kMaxRenders) +
                              " at most; wait for one, or cancel it");
  ok(res, {{"job", jobs_.start(spec)}, {"scene", sceneFile}});
}

void Api::download(const httplib::Request& req, httplib::Response& res) {
  const std::string path = req.get_param_value("path");
  const std::filesystem::path p = root_.forReading(path);
  const std::string ext = p.extension().string();
  const char* type = ext == ".png"                     ? "image/png"
                     : ext == ".exr"                   ? "image/x-exr"
                     : ext == ".mp4"                   ? "video/mp4"
                     : ext == ".yaml" || ext == ".yml" ? "text/yaml"
                                                       : "application/octet-stream";
  res.set_header("Content-Disposition", "attachment; filename=\"" + p.filename().string() + "\"");
  res.set_content(readFile(p), type);
}

void Api::routeFiles(httplib::Server& server) {
  const std::string S = R"(/api/sessions/([0-9a-f]+))";
  server.Get("/api/files", guarded([this](const httplib::Request&, httplib::Response& res) {
               ok(res, {{"root", root_.root().string()},
                        {"files", root_.list({".yaml", ".yml", ".png", ".exr", ".mp4"}, 3)}});
             }));
  server.Post(S + "/open", guarded([this](const httplib::Request& req, httplib::Response& res) {
                const std::string path = stringField(bodyOf(req), "path");
                const std::string text = readFile(root_.forReading(path));
                ok(res, session(req)->open(text, root_.relativeName(root_.forReading(path))));
              }));
  server.Post(S + "/save", guarded([this](const httplib::Request& req, httplib::Response& res) {
                save(req, res);
              }));
  server.Post(S + "/render", guarded([this](const httplib::Request& req, httplib::Response& res) {
                render(req, res);
              }));
  server.Get("/api/jobs", guarded([this](const httplib::Request&, httplib::Response& res) {
               ok(res, jobs_.list());
             }));
  server.Get(R"(/api/jobs/([0-9]+))",
             guarded([this](const httplib::Request& req, httplib::Response& res) {
               ok(res, jobs_.info(req.matches[1].str()));
             }));
  server.Post(R"(/api/jobs/([0-9]+)/cancel)",
              guarded([this](const httplib::Request& req, httplib::Response& res) {
                ok(res, jobs_.cancel(req.matches[1].str()));
              }));
  server.Get("/api/download", guarded([this](const httplib::Request& req, httplib::Response& res) {
               download(req, res);
             }));
}

}  // namespace rm::explore
