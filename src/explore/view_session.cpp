#include "explore/view_session.h"

#include "import/fract_import.h"

#include <turbojpeg.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "animator/animator.h"
#include "engine/field.h"
#include "io/image_output.h"
#include "render/camera.h"
#include "scene/fields.h"
#include "scene/input_limits.h"
#include "scene/presets.h"

namespace rm::explore {

namespace {

std::string vecText(const Vec3f& v) {
  return "[" + sceneNumber(v.x) + ", " + sceneNumber(v.y) + ", " + sceneNumber(v.z) + "]";
}

json vecJson(const Vec3f& v) { return json::array({v.x, v.y, v.z}); }

// A field's YAML value as JSON: numbers, lists of numbers, true/false, or the text.
json valueJson(const SceneField& f) {
  try {
    if (f.kind == SceneField::Bool) return f.value == "true";
    if (f.kind == SceneField::Float || f.kind == SceneField::Int) return std::stod(f.value);
    if (f.kind == SceneField::Vec3 || f.kind == SceneField::Color) {
      json out = json::array();
      std::string s = f.value;
      for (char& c : s)
        if (c == '[' || c == ']' || c == ',') c = ' ';
      size_t at = 0;
      while (at < s.size()) {
        size_t used = 0;
        const std::string rest = s.substr(at);
        if (rest.find_first_not_of(' ') == std::string::npos) break;
        out.push_back(std::stod(rest, &used));
        at += used;
      }
      return out;
    }
  } catch (const std::exception&) {
  }
  return f.value;
}

json fieldsJson(const std::vector<SceneField>& fields) {
  json out = json::array();
  for (const SceneField& f : fields) {
    json j = {{"key", f.key},
              {"group", f.group},
              {"label", f.label},
              {"kind", fieldKindName(f.kind)},
              {"value", f.given ? valueJson(f) : json(nullptr)},
              {"given", f.given},
              {"doc", f.doc}};
    if (f.hasMin) j["min"] = f.min;
    if (f.hasMax) j["max"] = f.max;
    if (!f.defaultValue.empty()) {
      SceneField d = f;
      d.value = f.defaultValue;
      j["default"] = valueJson(d);
    }
    if (f.kind == SceneField::Choice) j["choices"] = f.choices;
    out.push_back(std::move(j));
  }
  return out;
}

// The key text of a time in the animation section: seconds.
std::string keyTime(double seconds) { return sceneNumber(seconds) + "s"; }

}  // namespace

std::string previewJpeg(const FilmRegion& film, const CompiledScene& scene) {
  io::ImageOptions o;
  o.display = displayOf(scene.settings);
  o.bitDepth = 8;
  const std::vector<uint16_t> samples = io::pngSamples(film, o, 0);  // on all cores
  std::vector<unsigned char> rgb(samples.begin(), samples.end());
  tjhandle tj = tjInitCompress();
  if (!tj) throw std::runtime_error("cannot start the JPEG encoder");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(tj, rgb.data(), film.width(), 0, film.height(), TJPF_RGB, &out, &size,
                             TJSAMP_420, 88, TJFLAG_FASTDCT);
  std::string bytes;
  if (rc == 0) bytes.assign(reinterpret_cast<const char*>(out), size);
  tjFree(out);
  tjDestroy(tj);
  if (rc != 0) throw std::runtime_error("the JPEG encoder failed");
  return bytes;
}

ViewSession::ViewSession(const FileRoot& root, Backend backend, int threads,
                         const std::string& text, const std::string& file)
    : root_(root),
      file_(file),
      lastUsed_(std::chrono::steady_clock::now().time_since_epoch().count()) {
  preview_ = std::make_unique<PreviewSession>(makeRenderer(backend, threads), &previewJpeg);
  adopt(text);
}

std::string ViewSession::sceneName() const {
  return (root_.root() / (file_.empty() ? "untitled.yaml" : file_)).string();
}

// The one file a scene names, its environment map, must lie inside the root: the parser would
// read it from anywhere.
void ViewSession::checkFiles(const std::string& text) const {
  // With the input limits (the parser reports what else is wrong).
  YAML::Node root;
  try {
    root = limits::loadYamlDocument(
        text, "the scene",
        [](const YAML::Mark&, const std::string& what) -> void { throw std::runtime_error(what); });
  } catch (const std::runtime_error&) {
    return;
  }
  if (!root.IsMap() || !root["environment"] || !root["environment"].IsMap()) return;
  YAML::Node map = root["environment"]["map"];
  if (map && map.IsMap()) map = map["file"];
  if (!map || !map.IsScalar()) return;  // the parser says what is wrong
  const std::filesystem::path named(map.Scalar());
  if (named.is_absolute())
    throw SceneError(sceneName(), map.Mark().line + 1, map.Mark().column + 1,
                     "environment.map: the explorer reads files inside " + root_.root().string() +
                         " only; give the map's path relative to the scene");
  if (file_.empty())  // the parser finds a map beside its scene's file
    throw SceneError(sceneName(), map.Mark().line + 1, map.Mark().column + 1,
                     "environment.map: save the scene first (Render & files): a map is found "
                     "beside its scene's file");
  const std::filesystem::path dir = std::filesystem::path(file_).parent_path();
  try {
    root_.forReading((dir / named).lexically_normal().generic_string());
  } catch (const PathRefused& e) {
    throw SceneError(sceneName(), map.Mark().line + 1, map.Mark().column + 1,
                     std::string("environment.map: ") + e.what());
  }
}

void ViewSession::adopt(const std::string& text) {
  const std::string name = sceneName();
  // Errors point into the text as given (the user's, in the scene editor); the text kept is the
  // same tree written out again.
  checkFiles(text);  // before the parser reads the map
  Scene scene = parseScene(text, name);
  std::string normal = normalisedSceneText(text, name);
  auto compiled = std::shared_ptr<const CompiledScene>(compileScene(scene));
  text_ = std::move(normal);
  scene_ = std::move(scene);
  compiled_ = std::move(compiled);
  time_.reset();
  generation_ = preview_->show(compiled_);
}

json ViewSession::cameraJson() const {
  const CameraSpec& c = scene_.camera;
  return {{"position", vecJson(c.position)},
          {"target", vecJson(c.target)},
          {"up", vecJson(c.up)},
          {"fov", c.fovDegrees},
          {"focus_distance", c.focusDistance},
          {"aperture", c.aperture}};
}

json ViewSession::stateLocked() {
  json anim = nullptr;
  if (scene_.animation) {
    json times = json::array();
    for (const auto& k : keys_) times.push_back(k.first);
    anim = {{"frames", scene_.animation->frames},
            {"fps", scene_.animation->fps},
            {"duration", scene_.animation->frames / scene_.animation->fps},
            {"keys", times}};
  }
  const RenderSettings& s = scene_.settings;
  return {{"yaml", text_},
          {"file", file_},
          {"camera", cameraJson()},
          {"width", s.width},
          {"height", s.height},
          {"spp", s.spp},
          {"fields", fieldsJson(sceneFields(text_, sceneName()))},
          {"animation", anim},
          {"time", time_ ? json(*time_) : json(nullptr)},
          {"generation", generation_}};
}

json ViewSession::state() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stateLocked();
}

json ViewSession::setCamera(const json& body) {
  std::lock_guard<std::mutex> lock(mutex_);
  SceneTextEdit e;
  const std::string origin = "the explorer's camera";
  for (const char* k : {"position", "target", "up"})
    if (body.contains(k)) {
      const auto v = vec3Field(body, k);
      e.set.push_back({std::string("camera.") + k,
                       vecText(Vec3f(static_cast<float>(v[0]), static_cast<float>(v[1]),
                                     static_cast<float>(v[2]))),
                       origin + " (" + k + ")"});
      if (std::string(k) == "target") e.remove.push_back("camera.direction");
    }
  for (const char* k : {"fov", "focus_distance", "aperture"})
    if (body.contains(k))
      e.set.push_back(
          {std::string("camera.") + k, sceneNumber(numberField(body, k)), origin + " (" + k + ")"});
  adopt(editSceneText(text_, sceneName(), e));
  return {{"generation", generation_}, {"camera", cameraJson()}, {"yaml", text_}};
}

json ViewSession::edit(const SceneTextEdit& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  adopt(editSceneText(text_, sceneName(), e));
  return stateLocked();
}

json ViewSession::replaceText(const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  adopt(text);
  return stateLocked();
}

json ViewSession::open(const std::string& fileText, const std::string& fileName) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string text = fileText, file = fileName;
  try {
    fract::toSceneText(text, file);  // a Mandelbulber file opens as its imported scene
  } catch (const fract::FractError& e) {
    throw SceneError(fileName, e.line(), e.column(), e.message());
  }
  const std::string before = file_;
  file_ = file;
  try {
    adopt(text);
  } catch (...) {
    file_ = before;
    throw;
  }
  keys_.clear();
  return stateLocked();
}

json ViewSession::showTime(std::optional<double> seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!seconds || !scene_.animation) {
    time_.reset();
    generation_ = preview_->show(compiled_);
    return {{"generation", generation_}};
  }
  const std::string name = sceneName();
  anim::Animator animator(
      scene_, [&](const std::vector<SceneEdit>& edits) { return parseScene(text_, name, edits); });
  const int frame = std::clamp(static_cast<int>(std::lround(*seconds * animator.fps())), 0,
                               animator.frames() - 1);
  time_ = *seconds;
  generation_ = preview_->show(std::shared_ptr<const CompiledScene>(animator.compiledAt(frame)));
  return {{"generation", generation_}, {"frame", frame}};
}

json ViewSession::pick(double fx, double fy) {
  const PreviewFrame f = preview_->latest();
  const std::shared_ptr<const CompiledScene>& shown = f.scene;  // the scene the frame shows
  if (!shown || f.seq == 0 || f.width <= 0 || f.height <= 0) return {{"hit", false}};
  const int x = std::clamp(static_cast<int>(fx * f.width), 0, f.width - 1);
  const int y = std::clamp(static_cast<int>(fy * f.height), 0, f.height - 1);
  const float t = f.depth[static_cast<size_t>(y) * f.width + x];
  if (!std::isfinite(t)) return {{"hit", false}};
  CompiledScene at = *shown;  // the frame's size, for its pixel's ray
  at.settings.width = f.width;
  at.settings.height = f.height;
  const Ray r = cameraRay(at, x + 0.5f, y + 0.5f, 0.0f, 0.0f);
  const Vec3f p = r.origin + r.direction * t;
  return {{"hit", true}, {"point", vecJson(p)}, {"distance", t}};
}

double ViewSession::distanceAtCamera() {
  std::shared_ptr<const CompiledScene> shown = preview_->scene();
  if (!shown) return 0.0;
  const Vec3f p = Vec3f::from(shown->camera.position);
  float d = 0.0f;
  distanceFieldScalar(shown->program, &p.x, &p.y, &p.z, 1, &d);
  return std::isfinite(d) ? d : 0.0;
}

// The animation section from the keys: a track for the camera's position and target, and for
// each value of the scene that differs between keys; the scene's other tracks and its frame rate
// stay (a camera move goes: the keys' camera tracks take its place).
void ViewSession::writeAnimation() {
  std::map<std::string, std::map<double, std::string>> tracks;
  for (const auto& [t, values] : keys_)
    for (const auto& [k, v] : values) tracks[k][t] = v;
  const double fps = scene_.animation ? scene_.animation->fps : 24.0;
  const double last = keys_.empty() ? 0.0 : keys_.rbegin()->first;
  const int frames = std::max({2, static_cast<int>(std::lround(last * fps)) + 1, baseFrames_});
  std::string list;
  std::set<std::string> ours;
  for (const auto& [key, byTime] : tracks) {
    std::set<std::string> distinct;
    for (const auto& tv : byTime) distinct.insert(tv.second);
    const bool camera = key == "camera.position" || key == "camera.target";
    if (!camera && distinct.size() < 2) continue;
    ours.insert(key);
    std::string keys;
    for (const auto& [t, v] : byTime) keys += (keys.empty() ? "" : ", ") + keyTime(t) + ": " + v;
    list += (list.empty() ? "" : ", ") + std::string("{key: ") + key +
            (camera ? ", interpolation: centripetal" : "") + ", keys: {" + keys + "}}";
  }
  // The scene's own tracks of other values, as written.
  const YAML::Node root = YAML::Load(text_);
  if (root.IsMap() && root["animation"] && root["animation"]["tracks"])
    for (const YAML::Node& t : root["animation"]["tracks"])
      if (t.IsMap() && t["key"] && t["key"].IsScalar() && !ours.count(t["key"].Scalar()) &&
          t["key"].Scalar().rfind("camera.", 0) != 0) {
        YAML::Node flow = YAML::Clone(t);
        flow.SetStyle(YAML::EmitterStyle::Flow);  // on one line, as the rest of the list
        YAML::Emitter out;
        out << flow;
        list += (list.empty() ? "" : ", ") + std::string(out.c_str());
      }
  SceneTextEdit e;
  e.remove.push_back("animation");
  e.set.push_back({"animation",
                   "{frames: " + std::to_string(frames) + ", fps: " + sceneNumber(fps) +
                       ", tracks: [" + list + "]}",
                   "the explorer's keyframes"});
  if (scene_.camera.fromDirection) {  // tracks of the target, so no direction
    e.remove.push_back("camera.direction");
    e.set.push_back({"camera.target", vecText(scene_.camera.target), "the explorer's keyframes"});
  }
  adopt(editSceneText(text_, sceneName(), e));
}

json ViewSession::addKey(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 36000.0)
    throw BadRequest(400, "'time': expected seconds from 0 to 36000");
  std::map<std::string, std::string> values;
  for (const SceneField& f : sceneFields(text_, sceneName()))
    if (f.kind == SceneField::Float || f.kind == SceneField::Int || f.kind == SceneField::Vec3 ||
        f.kind == SceneField::Color)
      values[f.key] = f.value;
  for (auto it = values.begin(); it != values.end();)  // the image's size stays one
    it = it->first.rfind("render.", 0) == 0 ? values.erase(it) : std::next(it);
  if (keys_.empty()) baseFrames_ = scene_.animation ? scene_.animation->frames : 0;
  // As the text writes them; the camera's defaults (or its target, given by a direction) else.
  values.emplace("camera.position", vecText(scene_.camera.position));
  values.emplace("camera.target", vecText(scene_.camera.target));
  values.erase("camera.direction");
  keys_[seconds] = std::move(values);
  try {
    writeAnimation();
  } catch (...) {
    keys_.erase(seconds);
    throw;
  }
  return stateLocked();
}

json ViewSession::deleteKey(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = std::min_element(keys_.begin(), keys_.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.first - seconds) < std::abs(b.first - seconds);
  });
  if (it == keys_.end() || std::abs(it->first - seconds) > 1e-6)
    throw BadRequest(404, "there is no key at " + sceneNumber(seconds) + " s");
  keys_.erase(it);
  if (keys_.empty()) {
    SceneTextEdit e;
    e.remove.push_back("animation");
    adopt(editSceneText(text_, sceneName(), e));
  } else {
    writeAnimation();
  }
  return stateLocked();
}

std::string ViewSession::text() {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_;
}

std::string ViewSession::file() {
  std::lock_guard<std::mutex> lock(mutex_);
  return file_;
}

void ViewSession::setFile(const std::string& file) {
  std::lock_guard<std::mutex> lock(mutex_);
  file_ = file;
}

std::chrono::steady_clock::time_point ViewSession::lastUsed() {
  return std::chrono::steady_clock::time_point(std::chrono::steady_clock::duration(lastUsed_));
}

void ViewSession::touch() {
  lastUsed_ = std::chrono::steady_clock::now().time_since_epoch().count();
}

}  // namespace rm::explore
