// YAML scene files (yaml-cpp). Strict: every key is known, every value has the expected type and
// range, and each error names the file, line and column.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "anim/interpolate.h"
#include "scene/fractal_library.h"
#include "scene/scene.h"
#include "sdf/shape_table.h"

namespace rm {

extern const char* const kDefaultSceneText;  // generated from examples/mandelbulb.yaml

SceneError::SceneError(const std::string& file, int line, int column, const std::string& what)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": error: " + what
                                  : file + ": error: " + what),
      file_(file),
      line_(line),
      column_(column) {}

RenderSettings defaultRenderSettings() {
  RenderSettings s{};
  s.width = 640;
  s.height = 480;
  s.spp = 1;
  s.maxSteps = 256;
  s.maxDistance = 100.0f;
  s.epsilonMode = EpsilonMode::Pixel;
  s.epsilon = 1.0f;
  s.stepFactor = 1.0f;
  s.normalEpsilon = 1e-5f;
  s.exposure = 1.0f;
  s.gamma = 0.0f;  // sRGB
  s.seed = 0;
  s.features = kFeatureAll;
  s.sampler = Sampler::Sobol;
  s.filter = PixelFilter::Gaussian;
  s.filterRadius = 1.5f;
  s.toneMap = ToneMap::Aces;
  s.whiteBalance[0] = s.whiteBalance[1] = s.whiteBalance[2] = 1.0f;
  s.bounces = 1;
  s.passes = 0;
  s.integrator = Integrator::Direct;
  s.clampIndirect = 2.0f;
  return s;
}

Environment defaultEnvironment() {
  Environment e{};
  e.zenith = Vec3f(0.22f, 0.38f, 0.72f);
  e.horizon = Vec3f(0.72f, 0.78f, 0.86f);
  e.ground = Vec3f(0.30f, 0.28f, 0.26f);
  e.ambient = Vec3f(0.18f, 0.20f, 0.24f);
  e.aoStrength = 0.0f;
  e.aoDistance = 0.2f;
  e.aoSamples = 5;
  e.fogDensity = 0.0f;
  e.fogColor = Vec3f(0.72f, 0.78f, 0.86f);
  e.fogFalloff = 0.0f;
  e.fogHeight = 0.0f;
  e.fogSunDirection = Vec3f(0.0f, 0.0f, 1.0f);
  e.fogSunColor = Vec3f(0.0f);
  e.glowIntensity = 0.0f;
  e.glowColor = Vec3f(0.35f, 0.55f, 1.0f);
  e.glowCore = Vec3f(1.0f, 0.85f, 0.6f);
  e.glowSteps = 64.0f;
  e.glowRadius = 0.01f;
  e.mapAsset = 0;
  e.mapTexels = nullptr;
  e.mapIntensity = 1.0f;
  e.mapRotationCos = 1.0f;
  e.mapRotationSin = 0.0f;
  return e;
}

Material defaultMaterial() {
  Material m{};
  m.color[0] = m.color[1] = m.color[2] = 0.8f;
  m.color2[0] = 0.9f, m.color2[1] = 0.45f, m.color2[2] = 0.1f;
  m.specular = 0.3f;
  m.shininess = 32.0f;
  m.coloring = Coloring::Solid;
  m.colorScale = 1.0f;
  m.colorOffset = 0.0f;
  m.model = ShadingModel::Phong;
  m.metallic = 0.0f;
  m.roughness = 0.5f;
  m.reflection = 0.0f;
  return m;
}

namespace {

// Bounds on what a scene may expand to. YAML aliases share nodes, so a small file can describe a
// cycle (`a: &a {union: [*a]}`) or a tree of exponential size ("billion laughs"); the reader walks
// such a graph as a tree, so it counts what it visits and stops at these, with the position.
// Far above any scene the program can hold (512 instructions, 32-deep stacks).
constexpr int kMaxSceneNodes = 10000;
// The largest colour component and light intensity (see Reader::color).
constexpr float kMaxColor = 1e6f;    // scene nodes (shapes and combinations)
constexpr int kMaxSceneDepth = 100;  // scene nodes nested in one another

class Reader;

// A YAML map whose keys are checked: every key must be asked for, or finish() reports it.
class MapReader {
 public:
  MapReader(Reader& r, const YAML::Node& node, std::string what);
  std::optional<YAML::Node> get(const std::string& key);
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  const YAML::Node& node() const { return node_; }
  const std::string& what() const { return what_; }
  void finish();

 private:
  Reader& r_;
  YAML::Node node_;
  std::string what_;
  std::map<std::string, std::pair<YAML::Node, YAML::Mark>> entries_;
  std::vector<std::string> asked_;
  std::set<std::string> used_;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& what) const {
    throw SceneError(file_, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, what);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    for (const auto& [value, origin] : edited_)
      if (value.is(n)) throw SceneError(origin, 0, 0, what);
    if (n.IsNull())
      for (const auto& [value, keyMark] : nullValues_)
        if (value.is(n)) fail(keyMark, what);
    fail(n.Mark(), what);
  }
  // About a key: at its value when an edit put it there, else at the key.
  [[noreturn]] void failAtKey(const YAML::Mark& keyMark, const YAML::Node& value,
                              const std::string& what) const {
    for (const auto& [v, origin] : edited_)
      if (v.is(value)) throw SceneError(origin, 0, 0, what);
    fail(keyMark, what);
  }

  // The nodes of an edit's value, so that errors about them name the edit.
  void noteEdited(const YAML::Node& value, const std::string& origin) {
    edited_.emplace_back(value, origin);
    if (value.IsSequence() || value.IsMap())
      for (auto it = value.begin(); it != value.end(); ++it) {
        if (value.IsMap()) {
          noteEdited(it->second, origin);
        } else {
          noteEdited(*it, origin);
        }
      }
  }

  // An empty value (`key:` and nothing) carries the mark of the next token, often on a later line;
  // errors about it point at its key instead.
  void noteValue(const YAML::Node& value, const YAML::Mark& keyMark) {
    if (value.IsNull()) nullValues_.emplace_back(value, keyMark);
  }

  // What a node is, for messages; long scalars are cut.
  static std::string show(const YAML::Node& n) {
    if (n.IsScalar()) {
      const std::string& v = n.Scalar();
      return "'" + (v.size() > 40 ? v.substr(0, 40) + "..." : v) + "'";
    }
    if (n.IsSequence())
      return n.size() == 0 ? "an empty list" : "a list of " + std::to_string(n.size());
    if (n.IsMap()) return "a map";
    return "nothing";
  }

  // Scene values are plain YAML: no quotes, no tags (docs/scene-format.md, "Values").
  void plain(const YAML::Node& n, const std::string& what) const {
    const std::string& tag = n.Tag();
    if (tag.empty() || tag == "?") return;
    if (tag == "!")
      fail(n, what + ": expected a plain value, got the quoted string " + show(n) +
                  " (scene values are written without quotes)");
    fail(n, what + ": YAML tags are not supported (got '" + tag + "')");
  }

  // A map key: a plain name.
  std::string key(const YAML::Node& k, const std::string& what) const {
    if (!k.IsScalar())
      fail(k,
           what + ": keys are names, got " + (k.IsNull() ? std::string("an empty key") : show(k)));
    plain(k, what);
    return k.Scalar();
  }

  float number(const YAML::Node& n, const std::string& what, float lo = kNoMin, float hi = kNoMax,
               bool exclusiveLo = false) const {
    plain(n, what);
    double v = 0.0;
    if (!n.IsScalar() || !decimal(n.Scalar(), v))
      fail(n, what + ": expected a number, got " + show(n));
    checkRange(n, what, v, lo, hi, exclusiveLo);
    if (v != 0.0 && std::fabs(v) < static_cast<double>(std::numeric_limits<float>::min()))
      fail(n, what + ": " + n.Scalar() +
                  " is too small to represent (the smallest non-zero magnitude is 1.2e-38)");
    return static_cast<float>(v);
  }

  int integer(const YAML::Node& n, const std::string& what, int lo, int hi) const {
    plain(n, what);
    // Decimal only: yaml-cpp's own conversion reads 010 as octal 8 and 0x10 as 16.
    long long v = 0;
    bool ok = n.IsScalar();
    if (ok) {
      const std::string& s = n.Scalar();
      const char *b = s.data(), *e = s.data() + s.size();
      if (e - b > 1 && b[0] == '+' && b[1] >= '0' && b[1] <= '9') ++b;
      const auto [end, ec] = std::from_chars(b, e, v, 10);
      ok = end == e && (ec == std::errc() || ec == std::errc::result_out_of_range);
      if (ec == std::errc::result_out_of_range) v = s[0] == '-' ? lo - 1LL : hi + 1LL;
    }
    if (!ok) fail(n, what + ": expected an integer, got " + show(n));
    if (v < lo || v > hi)
      fail(n, what + ": expected an integer from " + std::to_string(lo) + " to " +
                  std::to_string(hi) + ", got " + n.Scalar());
    for (const auto& [value, origin] : edited_)
      if (value.is(n)) integerOrigins_.insert(origin);
    return static_cast<int>(v);
  }

  std::string word(const YAML::Node& n, const std::string& what,
                   const std::vector<std::string>& allowed) const {
    plain(n, what);
    if (n.IsScalar()) {
      for (const auto& a : allowed)
        if (n.Scalar() == a) return a;
    }
    std::string list;
    for (size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
    fail(n, what + ": expected one of " + list + ", got " + show(n));
  }

  std::vector<float> vector(const YAML::Node& n, const std::string& what, int count,
                            float lo = kNoMin, float hi = kNoMax, bool exclusiveLo = false) const {
    plain(n, what);
    if (!n.IsSequence() || static_cast<int>(n.size()) != count)
      fail(n, what + ": expected a list of " + std::to_string(count) + " numbers, got " + show(n));
    std::vector<float> v;
    for (size_t i = 0; i < n.size(); ++i)
      v.push_back(number(n[i], what + "[" + std::to_string(i) + "]", lo, hi, exclusiveLo));
    return v;
  }

  Vec3f vec3(const YAML::Node& n, const std::string& what, float lo = kNoMin,
             float hi = kNoMax) const {
    const auto v = vector(n, what, 3, lo, hi);
    return Vec3f(v[0], v[1], v[2]);
  }

  // Any non-zero length; normalised in double, so a tiny vector keeps its direction.
  Vec3f direction(const YAML::Node& n, const std::string& what) const {
    const Vec3f v = vec3(n, what);
    const double x = v.x, y = v.y, z = v.z, len = std::sqrt(x * x + y * y + z * z);
    if (!(len > 0.0)) fail(n, what + ": expected a non-zero vector, got [0, 0, 0]");
    return Vec3f(static_cast<float>(x / len), static_cast<float>(y / len),
                 static_cast<float>(z / len));
  }

  // Colours and light intensities: at most kMaxColor, so that no product the shading forms
  // (colour x intensity x albedo x exposure, summed over the lights) can overflow a float.
  Vec3f color(const YAML::Node& n, const std::string& what) const {
    return vec3(n, what, 0.0f, kMaxColor);
  }

  const std::string& file() const { return file_; }
  // The origins of edits whose values were read as integers.
  const std::set<std::string>& integerOrigins() const { return integerOrigins_; }

 private:
  // "1e9", "0.5", "179": numbers in messages as a person would write them.
  static std::string format(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%g", v);
    std::string out(buf);
    const size_t e = out.find("e+");
    if (e != std::string::npos) out.erase(e + 1, out[e + 2] == '0' ? 2 : 1);  // 1e+09 -> 1e9
    const size_t m = out.find("e-0");
    if (m != std::string::npos) out.erase(m + 2, 1);  // 1e-05 -> 1e-5
    return out;
  }

  void checkRange(const YAML::Node& n, const std::string& what, double v, float lo, float hi,
                  bool exclusiveLo) const {
    const bool low = exclusiveLo ? !(v > lo) : v < lo;
    if (!low && v <= hi) return;
    fail(n, what + ": expected a number " + (exclusiveLo ? "greater than " : "from ") + format(lo) +
                (exclusiveLo ? " and at most " : " to ") + format(hi) + ", got " + n.Scalar());
  }

  // A plain decimal number: [+-] digits [. digits] [e [+-] digits], at least one digit before the
  // exponent (so no inf, nan, hex or octal). Out of double's range: +-inf or 0, which the range
  // and representability checks then refuse.
  static bool decimal(const std::string& s, double& v) {
    size_t i = 0, digits = 0;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    if (i < s.size() && s[i] == '.') {
      ++i;
      while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
    }
    if (digits == 0) return false;
    bool negativeExponent = false;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      ++i;
      if (i < s.size() && (s[i] == '+' || s[i] == '-')) negativeExponent = s[i++] == '-';
      size_t exponentDigits = 0;
      while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exponentDigits;
      if (exponentDigits == 0) return false;
    }
    if (i != s.size()) return false;
    const char* b = s.data() + (s[0] == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(b, s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range) {
      const double sign = s[0] == '-' ? -1.0 : 1.0;
      // Underflow: the smallest non-zero magnitude, which the representability check refuses.
      v = negativeExponent ? sign * std::numeric_limits<double>::denorm_min()
                           : sign * std::numeric_limits<double>::infinity();
      return true;
    }
    return ec == std::errc() && end == s.data() + s.size();
  }

  std::string file_;
  std::vector<std::pair<YAML::Node, YAML::Mark>> nullValues_;
  std::vector<std::pair<YAML::Node, std::string>> edited_;
  mutable std::set<std::string> integerOrigins_;
};

MapReader::MapReader(Reader& r, const YAML::Node& node, std::string what)
    : r_(r), node_(node), what_(std::move(what)) {
  if (node.IsNull()) return;
  r.plain(node, what_);
  if (!node.IsMap()) r.fail(node, what_ + ": expected a map of keys, got " + Reader::show(node));
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = r.key(it->first, what_);
    if (entries_.count(key)) r.fail(it->first, what_ + ": key '" + key + "' is given twice");
    entries_[key] = {it->second, it->first.Mark()};
    r.noteValue(it->second, it->first.Mark());
  }
}

std::optional<YAML::Node> MapReader::get(const std::string& key) {
  asked_.push_back(key);
  auto it = entries_.find(key);
  if (it == entries_.end()) return std::nullopt;
  used_.insert(key);
  return it->second.first;
}

void MapReader::finish() {
  for (const auto& [key, entry] : entries_) {
    if (used_.count(key)) continue;
    std::string list;
    for (size_t i = 0; i < asked_.size(); ++i) list += (i ? ", " : "") + asked_[i];
    r_.failAtKey(entry.second, entry.first,
                 "unknown key '" + key + "' in " + what_ +
                     (list.empty() ? "" : "; expected one of: " + list));
  }
}

// A node's path for a message, its middle elided when deep nesting makes it long.
std::string shortPath(const std::string& what) {
  if (what.size() <= 80) return what;
  return what.substr(0, 30) + "..." + what.substr(what.size() - 40);
}

class SceneParser {
 public:
  explicit SceneParser(Reader& r) : r_(r) {}

  Scene parse(const YAML::Node& root) {
    Scene s;
    scene_ = &s;
    s.file = r_.file();
    s.settings = defaultRenderSettings();
    s.env = defaultEnvironment();
    s.materials.push_back(defaultMaterial());
    if (!root.IsMap())
      r_.fail(root,
              "the scene: expected a map of sections (render, camera, lights, "
              "environment, materials, object), got " +
                  Reader::show(root));
    MapReader top(r_, root, "the scene");
    if (auto n = top.get("render")) render(*n, s.settings);
    if (auto n = top.get("camera")) camera(*n, s.camera);
    if (auto n = top.get("environment")) environment(*n, s);
    if (auto n = top.get("materials")) materials(*n, s);
    if (auto n = top.get("lights")) {
      lights(*n, s.lights);
    } else {
      Light l{};
      l.type = LightType::Directional;
      l.shadows = ShadowMode::Hard;
      l.vector = normalize(Vec3f(0.5f, -0.8f, 1.0f));
      l.radiance = Vec3f(1.0f);
      l.softness = 16.0f;
      s.lights.push_back(l);
    }
    auto object = top.get("object");
    auto objects = top.get("objects");
    if (object && objects)
      r_.fail(*objects, "the scene: give either 'object' or 'objects', not both");
    if (!object && !objects)
      r_.fail(root, "the scene: expected an 'object' (one node) or 'objects' (a list of nodes)");
    if (object) {
      s.root = node(*object, "object");
    } else {
      s.root = combinationOf(*objects, "objects", Op::Union);
    }
    if (auto n = top.get("animation")) s.animation = animation(*n);
    top.finish();
    s.integerOrigins.assign(r_.integerOrigins().begin(), r_.integerOrigins().end());
    return s;
  }

 private:
  void render(const YAML::Node& n, RenderSettings& s) {
    MapReader m(r_, n, "render");
    if (auto v = m.get("width")) s.width = r_.integer(*v, "render.width", 1, 32768);
    if (auto v = m.get("height")) s.height = r_.integer(*v, "render.height", 1, 32768);
    if (auto v = m.get("spp")) s.spp = r_.integer(*v, "render.spp", 1, 65536);
    if (auto v = m.get("max_steps")) s.maxSteps = r_.integer(*v, "render.max_steps", 1, 100000);
    if (auto v = m.get("max_distance"))
      s.maxDistance = r_.number(*v, "render.max_distance", 0.0f, kNoMax, true);
    if (auto v = m.get("epsilon_mode"))
      s.epsilonMode = r_.word(*v, "render.epsilon_mode", {"pixel", "absolute"}) == "pixel"
                          ? EpsilonMode::Pixel
                          : EpsilonMode::Absolute;
    if (auto v = m.get("epsilon")) {
      s.epsilon = r_.number(*v, "render.epsilon", 0.0f, kNoMax, true);
    } else if (s.epsilonMode == EpsilonMode::Absolute) {
      s.epsilon = 1e-4f;
    }
    if (auto v = m.get("step_factor"))
      s.stepFactor = r_.number(*v, "render.step_factor", 0.0f, 1.0f, true);
    if (auto v = m.get("normal_epsilon"))
      s.normalEpsilon = r_.number(*v, "render.normal_epsilon", 0.0f, kNoMax, true);
    if (auto v = m.get("exposure"))
      s.exposure = r_.number(*v, "render.exposure", 0.0f, kMaxColor, true);
    if (auto v = m.get("gamma")) s.gamma = r_.number(*v, "render.gamma", 0.0f, 10.0f, true);
    if (auto v = m.get("seed"))
      s.seed = static_cast<uint32_t>(r_.integer(*v, "render.seed", 0, 2147483647));
    if (auto v = m.get("sampler"))
      s.sampler = r_.word(*v, "render.sampler", {"sobol", "random"}) == "sobol" ? Sampler::Sobol
                                                                                : Sampler::Random;
    if (auto v = m.get("filter")) {
      const std::string f = r_.word(*v, "render.filter", {"gaussian", "blackman_harris", "box"});
      s.filter = f == "gaussian"          ? PixelFilter::Gaussian
                 : f == "blackman_harris" ? PixelFilter::BlackmanHarris
                                          : PixelFilter::Box;
      s.filterRadius = s.filter == PixelFilter::Box ? 0.5f : 1.5f;
    }
    if (auto v = m.get("integrator")) {
      s.integrator = r_.word(*v, "render.integrator", {"direct", "path"}) == "path"
                         ? Integrator::Path
                         : Integrator::Direct;
      // Paths need more bounces than reflections, and their indirect light is brighter.
      if (s.integrator == Integrator::Path) s.bounces = 4, s.clampIndirect = 10.0f;
    }
    if (auto v = m.get("bounces")) s.bounces = r_.integer(*v, "render.bounces", 0, 16);
    if (auto v = m.get("clamp_indirect"))
      s.clampIndirect = r_.number(*v, "render.clamp_indirect", 0.0f, kNoMax);
    if (auto v = m.get("passes"))
      s.passes = r_.word(*v, "render.passes", {"true", "false"}) == "true" ? 1 : 0;
    if (auto v = m.get("tone_map"))
      s.toneMap = r_.word(*v, "render.tone_map", {"aces", "none"}) == "aces" ? ToneMap::Aces
                                                                             : ToneMap::None;
    if (auto v = m.get("white_balance")) {
      // A colour temperature (the light to neutralise), or gains.
      if (v->IsSequence()) {
        const Vec3f g = r_.vec3(*v, "render.white_balance", 0.0f, 100.0f);
        if (!(g.x > 0.0f && g.y > 0.0f && g.z > 0.0f))
          r_.fail(*v, "render.white_balance: expected gains above 0, got " + Reader::show(*v));
        s.whiteBalance[0] = g.x, s.whiteBalance[1] = g.y, s.whiteBalance[2] = g.z;
      } else {
        const Vec3f g = whiteBalanceGains(r_.number(*v, "render.white_balance", 1667.0f, 25000.0f));
        s.whiteBalance[0] = g.x, s.whiteBalance[1] = g.y, s.whiteBalance[2] = g.z;
      }
    }
    if (auto v = m.get("filter_radius"))
      s.filterRadius = r_.number(*v, "render.filter_radius", 0.0f, 4.0f, true);
    m.finish();
  }

  void camera(const YAML::Node& n, CameraSpec& c) {
    MapReader m(r_, n, "camera");
    if (auto v = m.get("position")) c.position = r_.vec3(*v, "camera.position");
    Vec3f target(0.0f);
    auto t = m.get("target");
    auto d = m.get("direction");
    if (t && d) r_.fail(*d, "camera: give either 'target' or 'direction', not both");
    if (t) target = r_.vec3(*t, "camera.target");
    c.fromDirection = d.has_value();
    if (d) {
      c.forward = r_.direction(*d, "camera.direction");
    } else {
      const double dx = double(target.x) - c.position.x, dy = double(target.y) - c.position.y,
                   dz = double(target.z) - c.position.z;
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(len > 0.0))
        r_.fail(t ? *t : n, "camera.target: expected a point away from camera.position");
      c.forward = Vec3f(static_cast<float>(dx / len), static_cast<float>(dy / len),
                        static_cast<float>(dz / len));
      c.focusDistance = static_cast<float>(len);
    }
    auto u = m.get("up");
    if (u) c.up = r_.direction(*u, "camera.up");
    if (length(cross(c.forward, c.up)) < 1e-4f)
      r_.fail(u   ? *u
              : d ? *d
              : t ? *t
                  : n,
              std::string("camera: 'up' must not be parallel to the viewing direction") +
                  (u ? "" : " (up defaults to [0, 0, 1]; give another 'up')"));
    if (auto v = m.get("fov")) c.fovDegrees = r_.number(*v, "camera.fov", 0.0f, 179.0f, true);
    if (auto v = m.get("aperture")) c.aperture = r_.number(*v, "camera.aperture", 0.0f);
    if (auto v = m.get("focus_distance"))
      c.focusDistance = r_.number(*v, "camera.focus_distance", 0.0f, kNoMax, true);
    else if (d)
      c.focusDistance = 1.0f;
    c.target = d ? c.position + c.forward : target;
    m.finish();
  }

  // environment.map: a file name, or {file, intensity, rotation}. The file is read here (once per
  // process), so that a bad one is reported at its line.
  void environmentMap(const YAML::Node& n, Scene& s) {
    YAML::Node fileNode = n;
    if (n.IsMap()) {
      MapReader m(r_, n, "environment.map");
      auto f = m.get("file");
      if (!f) r_.fail(n, "environment.map: expected a 'file' (an .exr or .hdr image)");
      fileNode = *f;
      if (auto v = m.get("intensity"))
        s.env.mapIntensity = r_.number(*v, "environment.map.intensity", 0.0f, kMaxColor);
      if (auto v = m.get("rotation")) {
        const double a = r_.number(*v, "environment.map.rotation", -3600.0f, 3600.0f) *
                         3.14159265358979323846 / 180.0;
        s.env.mapRotationCos = static_cast<float>(std::cos(a));
        s.env.mapRotationSin = static_cast<float>(std::sin(a));
      }
      m.finish();
    }
    if (!fileNode.IsScalar() || fileNode.Scalar().empty())
      r_.fail(fileNode, "environment.map: expected an image file name (.exr or .hdr)");
    std::filesystem::path path(fileNode.Scalar());
    std::error_code ec;
    // Relative to the scene file's directory (the working directory for standard input).
    if (path.is_relative() && std::filesystem::is_regular_file(r_.file(), ec))
      path = std::filesystem::path(r_.file()).parent_path() / path;
    try {
      s.environmentMap = assets::loadEnvironmentMap(path.string());
    } catch (const assets::EnvironmentMapError& e) {
      r_.fail(fileNode, std::string("environment.map: ") + e.what());
    }
  }

  void environment(const YAML::Node& n, Scene& s) {
    Environment& e = s.env;
    float& fogSun = s.fogSun;
    MapReader m(r_, n, "environment");
    if (auto v = m.get("map")) {
      environmentMap(*v, s);
      // The map lights the scene: no other ambient light unless the scene asks for it.
      if (!m.has("ambient")) e.ambient = Vec3f(0.0f);
    }
    if (auto v = m.get("zenith")) e.zenith = r_.color(*v, "environment.zenith");
    if (auto v = m.get("horizon")) e.horizon = r_.color(*v, "environment.horizon");
    if (auto v = m.get("ground")) e.ground = r_.color(*v, "environment.ground");
    if (auto v = m.get("ambient")) e.ambient = r_.color(*v, "environment.ambient");
    if (auto v = m.get("ambient_occlusion")) {
      MapReader a(r_, *v, "environment.ambient_occlusion");
      e.aoStrength = 1.0f;
      if (auto x = a.get("strength"))
        e.aoStrength = r_.number(*x, "ambient_occlusion.strength", 0.0f, 10.0f);
      if (auto x = a.get("distance"))
        e.aoDistance = r_.number(*x, "ambient_occlusion.distance", 0.0f, kNoMax, true);
      if (auto x = a.get("samples"))
        e.aoSamples = r_.integer(*x, "ambient_occlusion.samples", 1, 64);
      a.finish();
    }
    if (auto v = m.get("fog")) {
      MapReader f(r_, *v, "environment.fog");
      if (auto x = f.get("density")) e.fogDensity = r_.number(*x, "fog.density", 0.0f);
      if (auto x = f.get("color")) e.fogColor = r_.color(*x, "fog.color");
      if (auto x = f.get("falloff")) e.fogFalloff = r_.number(*x, "fog.falloff", 0.0f, 1e4f);
      if (auto x = f.get("height")) e.fogHeight = r_.number(*x, "fog.height");
      if (auto x = f.get("sun")) fogSun = r_.number(*x, "fog.sun", 0.0f, kMaxColor);
      f.finish();
    }
    if (auto v = m.get("glow")) {
      MapReader g(r_, *v, "environment.glow");
      e.glowIntensity = 1.0f;
      if (auto x = g.get("intensity"))
        e.glowIntensity = r_.number(*x, "glow.intensity", 0.0f, kMaxColor);
      if (auto x = g.get("color")) e.glowColor = r_.color(*x, "glow.color");
      if (auto x = g.get("core_color")) e.glowCore = r_.color(*x, "glow.core_color");
      if (auto x = g.get("steps")) e.glowSteps = r_.number(*x, "glow.steps", 0.0f, 1e6f, true);
      if (auto x = g.get("radius")) e.glowRadius = r_.number(*x, "glow.radius", 0.0f, 10.0f, true);
      g.finish();
    }
    m.finish();
  }

  void lights(const YAML::Node& n, std::vector<Light>& out) {
    r_.plain(n, "lights");
    if (!n.IsSequence() && !n.IsNull())
      r_.fail(n, "lights: expected a list of lights, got " + Reader::show(n));
    if (n.IsSequence() && n.size() > static_cast<size_t>(CompiledScene::kMaxLights))
      r_.fail(n, "lights: at most " + std::to_string(CompiledScene::kMaxLights) +
                     " lights are supported");
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string what = "lights[" + std::to_string(i) + "]";
      MapReader m(r_, n[i], what);
      Light l{};
      auto type = m.get("type");
      if (!type) r_.fail(n[i], what + ": expected a 'type' (directional or point)");
      l.type = r_.word(*type, what + ".type", {"directional", "point"}) == "directional"
                   ? LightType::Directional
                   : LightType::Point;
      if (l.type == LightType::Directional) {
        auto d = m.get("direction");
        l.vector = d ? r_.direction(*d, what + ".direction") : normalize(Vec3f(0.5f, -0.8f, 1.0f));
      } else {
        auto p = m.get("position");
        if (!p) r_.fail(n[i], what + ": a point light needs a 'position'");
        l.vector = r_.vec3(*p, what + ".position");
      }
      Vec3f color(1.0f);
      float intensity = 1.0f;
      if (auto v = m.get("color")) color = r_.color(*v, what + ".color");
      if (auto v = m.get("intensity"))
        intensity = r_.number(*v, what + ".intensity", 0.0f, kMaxColor);
      l.radiance = color * intensity;
      l.shadows = ShadowMode::Hard;
      if (auto v = m.get("shadows")) {
        const std::string s = r_.word(*v, what + ".shadows", {"hard", "soft", "none"});
        l.shadows = s == "hard"   ? ShadowMode::Hard
                    : s == "soft" ? ShadowMode::Soft
                                  : ShadowMode::None;
      }
      l.softness = 16.0f;
      if (auto v = m.get("softness"))
        l.softness = r_.number(*v, what + ".softness", 0.0f, kNoMax, true);
      m.finish();
      out.push_back(l);
    }
  }

  Material material(const YAML::Node& n, const std::string& what) {
    Material mt = defaultMaterial();
    MapReader m(r_, n, what);
    if (auto v = m.get("model"))
      mt.model = r_.word(*v, what + ".model", {"phong", "pbr"}) == "pbr" ? ShadingModel::Pbr
                                                                         : ShadingModel::Phong;
    const bool pbr = mt.model == ShadingModel::Pbr;
    // Keys of the other model are refused, not ignored.
    auto only = [&](const char* key, bool forPbr) {
      auto v = m.get(key);
      if (v && forPbr != pbr)
        r_.fail(*v, what + "." + key +
                        (forPbr ? ": only for `model: pbr` materials"
                                : ": not for `model: pbr` materials (their highlight and "
                                  "reflection come from metallic and roughness)"));
      return v;
    };
    if (auto v = m.get("color")) {
      const Vec3f c = r_.color(*v, what + ".color");
      mt.color[0] = c.x, mt.color[1] = c.y, mt.color[2] = c.z;
    }
    if (auto v = only("specular", false))
      mt.specular = r_.number(*v, what + ".specular", 0.0f, kMaxColor);
    if (auto v = only("shininess", false))
      mt.shininess = r_.number(*v, what + ".shininess", 1.0f, 10000.0f);
    if (auto v = only("reflection", false))
      mt.reflection = r_.number(*v, what + ".reflection", 0.0f, 1.0f);
    if (auto v = only("metallic", true))
      mt.metallic = r_.number(*v, what + ".metallic", 0.0f, 1.0f);
    if (auto v = only("roughness", true))
      mt.roughness = r_.number(*v, what + ".roughness", 0.0f, 1.0f);
    if (auto v = m.get("coloring")) {
      const std::string c = r_.word(*v, what + ".coloring", {"solid", "orbit_trap", "iterations"});
      mt.coloring = c == "solid"        ? Coloring::Solid
                    : c == "orbit_trap" ? Coloring::OrbitTrap
                                        : Coloring::Iterations;
      if (mt.coloring == Coloring::Iterations) mt.colorScale = 0.1f;
    }
    if (auto v = m.get("color2")) {
      const Vec3f c = r_.color(*v, what + ".color2");
      mt.color2[0] = c.x, mt.color2[1] = c.y, mt.color2[2] = c.z;
    }
    if (auto v = m.get("color_scale")) mt.colorScale = r_.number(*v, what + ".color_scale");
    if (auto v = m.get("color_offset")) mt.colorOffset = r_.number(*v, what + ".color_offset");
    m.finish();
    return mt;
  }

  void materials(const YAML::Node& n, Scene& s) {
    if (n.IsNull()) return;  // `materials:` with nothing under it, like every other section
    r_.plain(n, "materials");
    if (!n.IsMap())
      r_.fail(n, "materials: expected a map from names to materials, got " + Reader::show(n));
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string name = r_.key(it->first, "materials");
      if (named_.count(name)) r_.fail(it->first, "materials: '" + name + "' is defined twice");
      named_[name] = static_cast<int>(s.materials.size());
      addMaterial(s, material(it->second, "materials." + name), it->first);
    }
  }

  // The program holds kMaxMaterials, the default material among them.
  void addMaterial(Scene& s, const Material& m, const YAML::Node& at) {
    if (s.materials.size() >= static_cast<size_t>(Program::kMaxMaterials))
      r_.fail(at, "materials: at most " + std::to_string(Program::kMaxMaterials - 1) +
                      " materials can be defined, counting those given inline in nodes");
    s.materials.push_back(m);
  }

  int materialRef(const YAML::Node& n, const std::string& what, Scene& s) {
    r_.plain(n, what);
    if (n.IsScalar()) {
      auto it = named_.find(n.Scalar());
      if (it == named_.end()) {
        std::string list;
        for (const auto& [k, v] : named_) list += (list.empty() ? "" : ", ") + k;
        r_.fail(n, what + ": no material named '" + n.Scalar() + "'" +
                       (list.empty() ? " (the scene defines none)" : "; defined: " + list));
      }
      return it->second;
    }
    addMaterial(s, material(n, what), n);
    return static_cast<int>(s.materials.size()) - 1;
  }

  SceneNode combinationOf(const YAML::Node& list, const std::string& what, Op op) {
    SceneNode c;
    c.kind = SceneNode::Kind::Combination;
    c.op = op;
    c.line = list.Mark().line + 1;
    c.column = list.Mark().column + 1;
    r_.plain(list, what);
    if (!list.IsSequence() || list.size() == 0)
      r_.fail(list, what + ": expected a non-empty list of nodes, got " + Reader::show(list));
    for (size_t i = 0; i < list.size(); ++i)
      c.children.push_back(node(list[i], what + "[" + std::to_string(i) + "]"));
    return c;
  }

  SceneNode node(const YAML::Node& n, const std::string& what) {
    if (++nodes_ > kMaxSceneNodes)
      r_.fail(n,
              shortPath(what) + ": the scene has more than " + std::to_string(kMaxSceneNodes) +
                  " nodes (counting every use of a YAML alias; a scene's program holds at most " +
                  std::to_string(Program::kMaxInstrs) + " instructions)");
    if (depth_ >= kMaxSceneDepth)
      r_.fail(n, shortPath(what) + ": nodes are nested more than " +
                     std::to_string(kMaxSceneDepth) + " deep (or a YAML alias refers to itself)");
    struct Nest {
      int& d;
      explicit Nest(int& depth) : d(++depth) {}
      ~Nest() { --d; }
    } nest(depth_);
    if (!n.IsMap())
      r_.fail(n, what + ": expected a node (a map such as {sphere: {radius: 1}}), got " +
                     Reader::show(n));
    static const std::vector<std::pair<std::string, Op>> kCombinations = {
        {"union", Op::Union}, {"intersection", Op::Intersection}, {"subtraction", Op::Subtraction}};
    MapReader m(r_, n, what);  // rejects a key given twice
    std::string kind;
    YAML::Node kindValue;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = r_.key(it->first, what);
      bool isKind = findShape(key.c_str()) != nullptr;
      for (const auto& c : kCombinations) isKind = isKind || key == c.first;
      if (!isKind) continue;
      if (!kind.empty())
        r_.fail(it->first, what + ": a node has one kind, but both '" + kind + "' and '" + key +
                               "' are given");
      kind = key;
      kindValue = it->second;
    }
    if (kind.empty()) {
      std::string list;
      for (const auto& e : kShapeTable) list += std::string(list.empty() ? "" : ", ") + e.name;
      for (const auto& c : kCombinations) list += ", " + c.first;
      r_.fail(n, what + ": expected a node kind, one of: " + list);
    }
    m.get(kind);
    SceneNode out;
    out.line = n.Mark().line + 1;
    out.column = n.Mark().column + 1;
    const std::string path = what + "." + kind;
    if (const ShapeEntry* shape = findShape(kind.c_str())) {
      out.kind = SceneNode::Kind::Shape;
      out.op = shape->op;
      const YAML::Node value =
          shape->op == Op::IterationProgram ? withFormula(*shape, kindValue, path) : kindValue;
      MapReader p(r_, value, path);
      for (int i = 0; i < shape->paramCount; ++i) param(p, shape->params[i], path, out.params);
      if (shape->op == Op::IterationProgram) out.extra = iterationProgram(p, path);
      p.finish();
      const std::string problem = shape->check(out.params.data());
      if (!problem.empty()) r_.fail(kindValue, path + ": " + problem);
    } else {
      Op op = Op::Union;
      for (const auto& c : kCombinations)
        if (c.first == kind) op = c.second;
      const SceneNode c = combinationOf(kindValue, path, op);
      out.kind = c.kind;
      out.op = c.op;
      out.children = c.children;
      if (auto v = m.get("blend")) out.blend = r_.number(*v, what + ".blend", 0.0f);
    }
    if (auto v = m.get("translate")) out.translate = r_.vec3(*v, what + ".translate");
    if (auto v = m.get("rotate")) out.rotate = rotation(*v, what + ".rotate");
    if (auto v = m.get("scale")) out.scale = r_.number(*v, what + ".scale", 0.0f, kNoMax, true);
    if (auto v = m.get("mirror")) out.mirror = mirror(*v, what + ".mirror");
    if (auto v = m.get("repeat")) out.repeat = repeat(*v, what + ".repeat");
    if (auto v = m.get("material")) out.material = materialRef(*v, what + ".material", *scene_);
    m.finish();
    return out;
  }

  // A `fractal` with `formula: NAME`: the named formula's keys (src/scene/fractal_library.cpp),
  // with those given beside `formula` in their place (`bound` and `box_bound` replace each
  // other). Errors about the formula's own keys name it.
  YAML::Node withFormula(const ShapeEntry& shape, const YAML::Node& n, const std::string& path) {
    if (!n.IsMap()) return n;
    MapReader check(r_, n, path);  // rejects a key given twice
    auto name = check.get("formula");
    if (!name) return n;
    r_.plain(*name, path + ".formula");
    const std::string id = name->IsScalar() ? name->Scalar() : std::string();
    const FractalFormula* f = findFractalFormula(id);
    if (f == nullptr) {
      std::string list;
      for (const auto& e : fractalFormulas())
        list += (list.empty() ? "" : ", ") + std::string(e.name);
      r_.fail(*name, path + ".formula: expected a formula name, one of: " + list + "; got " +
                         Reader::show(*name));
    }
    YAML::Node merged = YAML::Load(f->yaml);
    r_.noteEdited(merged, "the built-in formula '" + id + "'");
    std::vector<std::string> known = {"formula", "estimate", "steps"};
    for (int i = 0; i < shape.paramCount; ++i) known.emplace_back(shape.params[i].name);
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = r_.key(it->first, path);
      if (key == "formula") continue;
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        r_.fail(it->first, "unknown key '" + key + "' in " + path + "; expected one of: " + list);
      }
      if (key == "bound" || key == "box_bound") {
        merged.remove("bound");
        merged.remove("box_bound");
      }
      merged[key] = it->second;
    }
    return merged;
  }

  // An iteration program (`fractal`): its estimate and its steps, encoded as
  // src/sdf/fractals/iteration_program.h reads them. Without `steps`, the Mandelbox's.
  std::vector<float> iterationProgram(MapReader& m, const std::string& path) {
    using namespace iter;
    std::vector<float> out(kProgramFloats, 0.0f);
    out[0] = kLinear;
    if (auto v = m.get("estimate")) {
      static const std::vector<std::string> kEstimates = {"linear", "log",      "box",
                                                          "sphere", "kleinian", "plane"};
      const std::string e = r_.word(*v, path + ".estimate", kEstimates);
      for (size_t i = 0; i < kEstimates.size(); ++i)
        if (e == kEstimates[i]) out[0] = static_cast<float>(i);
    }
    auto list = m.get("steps");
    YAML::Node steps;
    if (list) {
      r_.plain(*list, path + ".steps");
      if (!list->IsSequence() || list->size() == 0)
        r_.fail(*list, path +
                           ".steps: expected a list of steps such as [{box_fold: {}}, "
                           "{sphere_fold: {}}, {scale: {factor: 2}}, {add_c: {}}], got " +
                           Reader::show(*list));
      if (list->size() > static_cast<size_t>(kMaxSteps))
        r_.fail(*list, path + ".steps: at most " + std::to_string(kMaxSteps) + " steps, got " +
                           std::to_string(list->size()));
      steps = *list;
    } else {
      steps = YAML::Load("[{box_fold: {}}, {sphere_fold: {}}, {scale: {factor: 2}}, {add_c: {}}]");
    }
    int count = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
      float* st = out.data() + kProgramHead + count * kStepFloats;
      programStep(steps[k], path + ".steps[" + std::to_string(k) + "]", st);
      // A step and the constant added after it, over the same iterations, are one fused step:
      // the power map and + k p (Mandelbulb), the quaternion square and + c (Julia set).
      float* prev = st - kStepFloats;
      const bool sameRange = count > 0 && prev[1] == 1.0f && st[1] == 1.0f && prev[2] == st[2] &&
                             prev[3] == st[3] && prev[4] == st[4];
      if (sameRange && st[0] == float(kAddC) && prev[0] == float(kMandelbulb)) {
        prev[0] = float(kMandelbulbAddC);
        prev[kStepParams + 1] = st[kStepParams];
        std::fill(st, st + kStepFloats, 0.0f);
        continue;
      }
      if (sameRange && st[0] == float(kJuliaC) && prev[0] == float(kQuaternionSquare)) {
        prev[0] = float(kQuaternionJuliaC);
        std::copy(st + kStepParams, st + kStepParams + 4, prev + kStepParams);
        std::fill(st, st + kStepFloats, 0.0f);
        continue;
      }
      // A scale about the origin directly followed by add_c, over the same iterations, is one
      // fused step (z = s z + k p): the Mandelbox's form, a step fewer an iteration.
      if (count > 0 && st[0] == float(kAddC) && prev[0] == float(kScale) && prev[1] == 1.0f &&
          st[1] == 1.0f && prev[2] == st[2] && prev[3] == st[3] && prev[4] == st[4] &&
          prev[kStepParams + 1] == 0.0f && prev[kStepParams + 2] == 0.0f &&
          prev[kStepParams + 3] == 0.0f) {
        prev[0] = float(kScaleAddC);
        prev[kStepParams + 1] = st[kStepParams];
        std::fill(st, st + kStepFloats, 0.0f);
        // And a sphere fold just before it: the Mandelbox's whole iteration after the box fold.
        float* before = prev - kStepFloats;
        if (count > 1 && before[0] == float(kSphereFold) && before[1] == 1.0f &&
            before[2] == prev[2] && before[3] == prev[3] && before[4] == prev[4]) {
          before[0] = float(kSphereScaleAddC);
          before[kStepParams + 3] = prev[kStepParams];
          before[kStepParams + 4] = prev[kStepParams + 1];
          std::fill(prev, prev + kStepFloats, 0.0f);
          --count;
        }
        continue;
      }
      ++count;
    }
    out[1] = static_cast<float>(count);
    return out;
  }

  void programStep(const YAML::Node& n, const std::string& what, float* st) {
    using namespace iter;
    static const std::vector<std::pair<std::string, int>> kKinds = {
        {"box_fold", kBoxFold},
        {"sphere_fold", kSphereFold},
        {"abs_fold", kAbsFold},
        {"plane_fold", kPlaneFold},
        {"rotate", kRotate},
        {"scale", kScale},
        {"translate", kTranslate},
        {"menger_fold", kMengerFold},
        {"sierpinski_fold", kSierpinskiFold},
        {"octahedral_fold", kOctahedralFold},
        {"mandelbulb", kMandelbulb},
        {"add_c", kAddC},
        {"julia_c", kJuliaC},
        {"quaternion_square", kQuaternionSquare},
        {"invert", kInvert},
        {"mod_fold", kModFold}};
    if (!n.IsMap())
      r_.fail(n, what + ": expected a step (a map such as {box_fold: {limit: 1}}), got " +
                     Reader::show(n));
    MapReader m(r_, n, what);
    std::string kind;
    int op = kNone;
    YAML::Node value;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = r_.key(it->first, what);
      for (const auto& k : kKinds)
        if (key == k.first) {
          if (!kind.empty())
            r_.fail(it->first, what + ": a step has one kind, but both '" + kind + "' and '" + key +
                                   "' are given");
          kind = key, op = k.second, value = it->second;
        }
    }
    if (kind.empty()) {
      std::string list;
      for (const auto& k : kKinds) list += (list.empty() ? "" : ", ") + k.first;
      r_.fail(n, what + ": expected a step kind, one of: " + list);
    }
    m.get(kind);
    const std::string at = what + "." + kind;
    st[0] = static_cast<float>(op);
    st[1] = 1.0f;
    st[2] = 1.0f;
    st[3] = 1000.0f;
    st[4] = 1.0f;
    if (auto v = m.get("repeat"))
      st[1] = static_cast<float>(r_.integer(*v, what + ".repeat", 1, 16));
    if (auto v = m.get("iterations")) {
      const auto r = r_.vector(*v, what + ".iterations", 2, 1.0f, 1000.0f);
      if (r[0] != std::floor(r[0]) || r[1] != std::floor(r[1]) || r[1] < r[0])
        r_.fail(*v,
                what + ".iterations: expected [first, last], whole numbers from 1, first <= last");
      st[2] = r[0], st[3] = r[1];
    }
    if (auto v = m.get("every"))
      st[4] = static_cast<float>(r_.integer(*v, what + ".every", 1, 1000));
    m.finish();
    float* q = st + kStepParams;
    MapReader p(r_, value, at);
    auto num = [&](const char* key, float def, float lo = kNoMin, float hi = kNoMax,
                   bool excl = false) {
      auto v = p.get(key);
      return v ? r_.number(*v, at + "." + key, lo, hi, excl) : def;
    };
    auto vec = [&](const char* key, Vec3f def) {
      auto v = p.get(key);
      return v ? r_.vec3(*v, at + "." + key) : def;
    };
    switch (op) {
      case kBoxFold: {  // one limit, or one per axis
        auto v = p.get("limit");
        if (v && v->IsSequence()) {
          const auto l = r_.vector(*v, at + ".limit", 3, 0.0f, kNoMax, true);
          q[0] = l[0], q[1] = l[1], q[2] = l[2];
        } else {
          q[0] = q[1] = q[2] = v ? r_.number(*v, at + ".limit", 0.0f, kNoMax, true) : 1.0f;
        }
        break;
      }
      case kInvert: {
        const float r = num("radius", 1.0f, 0.0f, 1e3f, true);
        q[0] = r * r;
        break;
      }
      case kModFold: {  // one period, or one per axis (0: that axis left alone)
        auto v = p.get("period");
        if (v && v->IsSequence()) {
          const auto l = r_.vector(*v, at + ".period", 3, 0.0f, kNoMax);
          q[0] = l[0], q[1] = l[1], q[2] = l[2];
        } else {
          q[0] = q[1] = q[2] = v ? r_.number(*v, at + ".period", 0.0f, kNoMax, true) : 2.0f;
        }
        for (int i = 0; i < 3; ++i) q[3 + i] = q[i] > 0.0f ? 1.0f / q[i] : 0.0f;
        break;
      }
      case kSphereFold: {
        const float mn = num("min_radius", 0.5f, 0.0f, kNoMax, true);
        const float fx = num("fixed_radius", 1.0f, 0.0f, kNoMax, true);
        if (fx / mn > 1e3f) r_.fail(value, at + ": fixed_radius / min_radius at most 1000");
        q[0] = mn * mn, q[1] = fx * fx, q[2] = (fx * fx) / (mn * mn);
        break;
      }
      case kAbsFold: {
        q[0] = q[1] = q[2] = 1.0f;
        if (auto v = p.get("axes")) {
          q[0] = q[1] = q[2] = 0.0f;
          const std::array<float, 3> a = mirror(*v, at + ".axes");
          q[0] = a[0], q[1] = a[1], q[2] = a[2];
        }
        break;
      }
      case kPlaneFold: {
        auto v = p.get("normal");
        const Vec3f nn = v ? r_.direction(*v, at + ".normal") : Vec3f(1.0f, 0.0f, 0.0f);
        q[0] = nn.x, q[1] = nn.y, q[2] = nn.z;
        q[3] = num("offset", 0.0f);
        break;
      }
      case kRotate: {
        // The rotate modifier's forms: [x, y, z] degrees or {axis, angle}.
        auto v = p.get("angles");
        auto axis = p.get("axis");
        auto angle = p.get("angle");
        std::array<float, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
        if (v && (axis || angle)) r_.fail(value, at + ": give angles, or axis and angle");
        if (v) r = rotation(*v, at + ".angles");
        if (axis || angle) {
          YAML::Node aa;
          if (axis) aa["axis"] = *axis;
          if (angle) aa["angle"] = *angle;
          if (!axis || !angle) r_.fail(value, at + ": expected 'axis' and 'angle' (degrees)");
          r = rotation(aa, at);
        }
        for (int i = 0; i < 9; ++i) q[i] = r[static_cast<size_t>(i)];
        break;
      }
      case kScale: {
        const float f = num("factor", 2.0f, -100.0f, 100.0f);
        if (f == 0.0f) r_.fail(value, at + ".factor: expected a non-zero number");
        const Vec3f c = vec("center", Vec3f(0.0f));
        q[0] = f, q[1] = (f - 1.0f) * c.x, q[2] = (f - 1.0f) * c.y, q[3] = (f - 1.0f) * c.z;
        break;
      }
      case kTranslate: {
        const Vec3f t = vec("offset", Vec3f(0.0f));
        q[0] = t.x, q[1] = t.y, q[2] = t.z;
        break;
      }
      case kMengerFold: {
        const float f = num("scale", 3.0f, 1.0f, 100.0f, true);
        const Vec3f o = vec("offset", Vec3f(1.0f));
        q[0] = f, q[1] = (f - 1.0f) * o.x, q[2] = (f - 1.0f) * o.y, q[3] = (f - 1.0f) * o.z;
        q[4] = -0.5f * q[3];
        break;
      }
      case kMandelbulb:
        q[0] = num("power", 8.0f, 2.0f, 64.0f);
        break;
      case kAddC:
        q[0] = num("scale", 1.0f, -100.0f, 100.0f);
        break;
      case kJuliaC: {
        auto v = p.get("c");
        if (!v) r_.fail(value, at + ": expected c, the constant: [x, y, z] or [x, y, z, w]");
        r_.plain(*v, at + ".c");
        const int count = v->IsSequence() && v->size() == 4 ? 4 : 3;
        const auto c = r_.vector(*v, at + ".c", count);
        for (int i = 0; i < count; ++i) q[i] = c[static_cast<size_t>(i)];
        break;
      }
      default:  // sierpinski_fold, octahedral_fold, quaternion_square: no parameters
        break;
    }
    p.finish();
  }

  void param(MapReader& m, const ParamSpec& spec, const std::string& path,
             std::vector<float>& out) {
    const std::string what = path + "." + spec.name;
    const bool excl = (spec.flags & kExclusiveMin) != 0;
    const int count = paramFloatCount(spec.type);
    auto v = m.get(spec.name);
    if (!v) {
      for (int i = 0; i < count; ++i) out.push_back(spec.def[i]);
      return;
    }
    if (spec.type == ParamType::Float) {
      out.push_back(r_.number(*v, what, spec.minValue, spec.maxValue, excl));
    } else if (spec.type == ParamType::Int) {
      out.push_back(static_cast<float>(
          r_.integer(*v, what, static_cast<int>(spec.minValue), static_cast<int>(spec.maxValue))));
    } else {
      const auto vec = r_.vector(*v, what, count, spec.minValue, spec.maxValue, excl);
      if ((spec.flags & kNonZero) &&
          std::all_of(vec.begin(), vec.end(), [](float x) { return x == 0.0f; }))
        r_.fail(*v, what + ": expected a non-zero vector");
      out.insert(out.end(), vec.begin(), vec.end());
    }
  }

  std::array<float, 9> rotation(const YAML::Node& n, const std::string& what) {
    auto axisAngle = [](Vec3f a, float deg) {
      const float t = deg * 3.14159265358979f / 180.0f, c = std::cos(t), s = std::sin(t), k = 1 - c;
      return std::array<float, 9>{
          c + a.x * a.x * k,       a.x * a.y * k - a.z * s, a.x * a.z * k + a.y * s,
          a.y * a.x * k + a.z * s, c + a.y * a.y * k,       a.y * a.z * k - a.x * s,
          a.z * a.x * k - a.y * s, a.z * a.y * k + a.x * s, c + a.z * a.z * k};
    };
    auto mul = [](const std::array<float, 9>& a, const std::array<float, 9>& b) {
      std::array<float, 9> r{};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
      return r;
    };
    r_.plain(n, what);
    if (n.IsMap()) {
      MapReader m(r_, n, what);
      auto axis = m.get("axis");
      auto angle = m.get("angle");
      m.finish();
      if (!axis || !angle) r_.fail(n, what + ": expected 'axis' and 'angle' (degrees)");
      const Vec3f a = r_.direction(*axis, what + ".axis");
      const float deg = r_.number(*angle, what + ".angle");
      return axisAngle(a, deg);
    }
    if (!n.IsSequence())
      r_.fail(n, what + ": expected [x, y, z] angles in degrees or {axis, angle}, got " +
                     Reader::show(n));
    const Vec3f e = r_.vec3(n, what);
    // Rotate about x, then y, then z (fixed axes): R = Rz Ry Rx.
    return mul(axisAngle(Vec3f(0, 0, 1), e.z),
               mul(axisAngle(Vec3f(0, 1, 0), e.y), axisAngle(Vec3f(1, 0, 0), e.x)));
  }

  std::array<float, 3> mirror(const YAML::Node& n, const std::string& what) {
    std::array<float, 3> flags{0, 0, 0};
    auto axis = [&](const YAML::Node& a) {
      const std::string s = r_.word(a, what, {"x", "y", "z"});
      flags[s[0] - 'x'] = 1.0f;
    };
    r_.plain(n, what);
    if (n.IsSequence()) {
      if (n.size() == 0) r_.fail(n, what + ": expected at least one axis (x, y or z)");
      for (size_t i = 0; i < n.size(); ++i) axis(n[i]);
    } else {
      axis(n);
    }
    return flags;
  }

  std::array<float, 6> repeat(const YAML::Node& n, const std::string& what) {
    MapReader m(r_, n, what);
    auto period = m.get("period");
    if (!period)
      r_.fail(n, what + ": expected a 'period' [x, y, z] (0 = no repetition on that axis)");
    const Vec3f p = r_.vec3(*period, what + ".period", 0.0f);
    if (p.x == 0.0f && p.y == 0.0f && p.z == 0.0f)
      r_.fail(*period, what + ".period: expected at least one axis with a period above 0");
    std::array<float, 6> out{p.x, p.y, p.z, -1.0f, -1.0f, -1.0f};
    if (auto l = m.get("limit")) {
      r_.plain(*l, what + ".limit");
      if (!l->IsSequence() || l->size() != 3)
        r_.fail(*l, what + ".limit: expected a list of 3 integers (copies on each side), got " +
                        Reader::show(*l));
      for (int i = 0; i < 3; ++i)
        out[3 + i] = static_cast<float>(
            r_.integer((*l)[i], what + ".limit[" + std::to_string(i) + "]", 0, 1000000));
    }
    m.finish();
    return out;
  }

  // The animation section (docs/scene-format.md, "animation").
  anim::Animation animation(const YAML::Node& n) {
    anim::Animation a;
    a.line = n.Mark().line + 1;
    a.column = n.Mark().column + 1;
    MapReader m(r_, n, "animation");
    if (auto v = m.get("fps")) a.fps = r_.number(*v, "animation.fps", 0.0f, 1000.0f, true);
    if (auto v = m.get("shutter")) a.shutter = r_.number(*v, "animation.shutter", 0.0f, 1.0f);
    auto frames = m.get("frames");
    auto duration = m.get("duration");
    if (frames && duration)
      r_.fail(*duration, "animation: give either 'frames' or 'duration' (seconds), not both");
    if (frames) a.frames = r_.integer(*frames, "animation.frames", 1, 1000000);
    if (duration) {
      const double d = r_.number(*duration, "animation.duration", 0.0f, 1e6f, true);
      const double n = std::round(d * a.fps);
      char rate[32];
      std::snprintf(rate, sizeof rate, "%g", a.fps);
      if (n < 1)
        r_.fail(*duration, "animation.duration: " + duration->Scalar() +
                               " seconds is less than one frame at " + rate + " frames a second");
      if (n > 1000000)
        r_.fail(*duration, "animation.duration: " + duration->Scalar() + " seconds at " + rate +
                               " frames a second is more than 1000000 frames");
      a.frames = static_cast<int>(n);
    }
    if (!frames && !duration)
      r_.fail(n, "animation: expected 'frames' (a count) or 'duration' (seconds)");
    std::set<std::string> animated;
    if (auto v = m.get("camera")) {
      a.camera = cameraMove(*v, a);
      for (const char* k : {"camera.position", "camera.target", "camera.direction"})
        animated.insert(k);
    }
    if (auto v = m.get("tracks")) {
      r_.plain(*v, "animation.tracks");
      if (!v->IsSequence())
        r_.fail(*v, "animation.tracks: expected a list of tracks, got " + Reader::show(*v));
      for (size_t i = 0; i < v->size(); ++i) {
        const std::string what = "animation.tracks[" + std::to_string(i) + "]";
        anim::Track t = track((*v)[i], what, a.fps);
        if (animated.count(t.key))
          r_.fail((*v)[i], what + ": " + t.key +
                               (a.camera.type != anim::CameraMove::Type::None &&
                                        t.key.rfind("camera.", 0) == 0
                                    ? " is set by the animation's camera move"
                                    : " is animated by an earlier track"));
        animated.insert(t.key);
        a.tracks.push_back(std::move(t));
      }
    }
    if (a.tracks.empty() && a.camera.type == anim::CameraMove::Type::None)
      r_.fail(n, "animation: expected 'tracks' or a 'camera' move (nothing would change)");
    m.finish();
    return a;
  }

  anim::Track track(const YAML::Node& n, const std::string& what, double fps) {
    anim::Track t;
    t.line = n.Mark().line + 1;
    t.column = n.Mark().column + 1;
    MapReader m(r_, n, what);
    auto key = m.get("key");
    if (!key)
      r_.fail(n, what + ": expected a 'key', the scene value to animate (as --set names it)");
    r_.plain(*key, what + ".key");
    if (!key->IsScalar() || key->Scalar().empty())
      r_.fail(*key,
              what + ".key: expected a key path such as camera.fov, got " + Reader::show(*key));
    t.key = key->Scalar();
    const std::string last = t.key.substr(t.key.find_last_of(".]") + 1);
    const bool rotation = last == "rotate";
    std::optional<YAML::Node> interp = m.get("interpolation");
    if (interp) {
      const std::string w =
          r_.word(*interp, what + ".interpolation",
                  {"step", "linear", "catmull-rom", "centripetal", "slerp", "squad"});
      t.interpolation = w == "step"          ? anim::Interpolation::Step
                        : w == "linear"      ? anim::Interpolation::Linear
                        : w == "catmull-rom" ? anim::Interpolation::CatmullRom
                        : w == "centripetal" ? anim::Interpolation::Centripetal
                        : w == "slerp"       ? anim::Interpolation::Slerp
                                             : anim::Interpolation::Squad;
    } else if (rotation) {
      t.interpolation = anim::Interpolation::Slerp;
    }
    const bool spherical = t.interpolation == anim::Interpolation::Slerp ||
                           t.interpolation == anim::Interpolation::Squad;
    if (rotation && !spherical && t.interpolation != anim::Interpolation::Step)
      r_.fail(*interp,
              what + ".interpolation: a rotation (" + t.key + ") turns with step, slerp or squad");
    if (!rotation && t.interpolation == anim::Interpolation::Squad)
      r_.fail(*interp, what +
                           ".interpolation: squad is for rotations (a node's rotate); use "
                           "slerp for a direction or a spline for other values");
    t.kind = rotation                                        ? anim::ValueKind::Rotation
             : t.interpolation == anim::Interpolation::Slerp ? anim::ValueKind::Direction
                                                             : anim::ValueKind::Number;
    if (auto v = m.get("ease")) {
      const std::string w = r_.word(*v, what + ".ease", {"none", "in", "out", "in-out"});
      t.ease = w == "none"  ? anim::Ease::None
               : w == "in"  ? anim::Ease::In
               : w == "out" ? anim::Ease::Out
                            : anim::Ease::InOut;
    }
    auto keys = m.get("keys");
    if (!keys)
      r_.fail(n, what + ": expected 'keys', a map from frames (or times such as 2.5s) to values");
    r_.plain(*keys, what + ".keys");
    if (!keys->IsMap() || keys->size() == 0)
      r_.fail(*keys, what +
                         ".keys: expected a map from frames (12) or times (2.5s) to values, "
                         "e.g. {0: 40, 48: 30}, got " +
                         Reader::show(*keys));
    for (auto it = keys->begin(); it != keys->end(); ++it) {
      anim::Keyframe k;
      k.line = it->first.Mark().line + 1;
      k.column = it->first.Mark().column + 1;
      const std::string at = r_.key(it->first, what + ".keys");
      const std::string kw = what + ".keys[" + at + "]";
      k.frame = keyTime(it->first, at, kw, fps);
      for (const anim::Keyframe& other : t.keys)
        if (other.frame == k.frame)
          r_.fail(it->first, kw + ": a second key at frame " + Reader::show(it->first));
      k.value = keyValue(it->second, kw, t);
      if (!t.keys.empty() && k.value.size() != t.keys.front().value.size())
        r_.fail(it->second, kw + ": expected " +
                                (t.keys.front().value.size() == 1
                                     ? std::string("a number, as the first key")
                                     : "a list of " + std::to_string(t.keys.front().value.size()) +
                                           " numbers, as the first key"));
      t.keys.push_back(std::move(k));
    }
    std::sort(t.keys.begin(), t.keys.end(),
              [](const anim::Keyframe& a, const anim::Keyframe& b) { return a.frame < b.frame; });
    if (t.kind == anim::ValueKind::Number && t.keys.front().value.size() > 1)
      t.kind = anim::ValueKind::Vector;
    m.finish();
    return t;
  }

  // "12" (a frame) or "2.5s" (seconds).
  double keyTime(const YAML::Node& k, const std::string& at, const std::string& what, double fps) {
    const bool seconds = !at.empty() && at.back() == 's';
    YAML::Node num(seconds ? at.substr(0, at.size() - 1) : at);
    double v = 0;
    bool ok = true;
    try {
      v = r_.number(num, what, 0.0f, 1e7f);
    } catch (const SceneError&) {
      ok = false;
    }
    if (!ok)
      r_.fail(k, what +
                     ": expected a frame number (12) or a time in seconds (2.5s) at least 0, "
                     "got '" +
                     at + "'");
    // Times land on frames where they are meant to (0.1 s at 30 fps is frame 3, not 3.0000001).
    const double f = seconds ? v * fps : v;
    return std::fabs(f - std::round(f)) < 1e-4 ? std::round(f) : f;
  }

  std::vector<double> keyValue(const YAML::Node& v, const std::string& what, const anim::Track& t) {
    switch (t.kind) {
      case anim::ValueKind::Rotation: {
        anim::Quat q;
        r_.plain(v, what);
        if (v.IsMap()) {
          MapReader m(r_, v, what);
          auto axis = m.get("axis");
          auto angle = m.get("angle");
          m.finish();
          if (!axis || !angle) r_.fail(v, what + ": expected 'axis' and 'angle' (degrees)");
          const Vec3f a = r_.direction(*axis, what + ".axis");
          q = anim::quatFromAxisAngle({a.x, a.y, a.z}, r_.number(*angle, what + ".angle"));
        } else if (v.IsSequence()) {
          const Vec3f e = r_.vec3(v, what);
          q = anim::quatFromEuler({e.x, e.y, e.z});
        } else {
          r_.fail(v, what + ": expected a rotation, [x, y, z] degrees or {axis, angle}, got " +
                         Reader::show(v));
        }
        return {q.w, q.x, q.y, q.z};
      }
      case anim::ValueKind::Direction: {
        const Vec3f d = r_.direction(v, what);
        return {d.x, d.y, d.z};
      }
      default:
        break;
    }
    r_.plain(v, what);
    if (v.IsSequence()) {
      if (v.size() == 0 || v.size() > 16)
        r_.fail(v,
                what + ": expected a number or a list of 1 to 16 numbers, got " + Reader::show(v));
      std::vector<double> out;
      for (size_t i = 0; i < v.size(); ++i)
        out.push_back(r_.number(v[i], what + "[" + std::to_string(i) + "]"));
      return out;
    }
    if (!v.IsScalar())
      r_.fail(v, what + ": expected a number or a list of numbers, got " + Reader::show(v));
    return {r_.number(v, what)};
  }

  std::optional<anim::Vec3d> point(MapReader& m, const std::string& key, const std::string& what) {
    if (auto v = m.get(key)) {
      const Vec3f p = r_.vec3(*v, what + "." + key);
      return anim::Vec3d{p.x, p.y, p.z};
    }
    return std::nullopt;
  }

  anim::CameraMove cameraMove(const YAML::Node& n, const anim::Animation&) {
    anim::CameraMove c;
    c.line = n.Mark().line + 1;
    c.column = n.Mark().column + 1;
    r_.plain(n, "animation.camera");
    if (!n.IsMap() || n.size() != 1)
      r_.fail(n,
              "animation.camera: expected one camera move, {orbit: {...}}, {dolly: {...}} or "
              "{path: {...}}, got " +
                  Reader::show(n));
    const std::string type = r_.key(n.begin()->first, "animation.camera");
    const YAML::Node body = n.begin()->second;
    const std::string what = "animation.camera." + type;
    if (type == "orbit") {
      c.type = anim::CameraMove::Type::Orbit;
      MapReader m(r_, body, what);
      c.orbit.target = point(m, "target", what);
      if (auto v = m.get("radius"))
        c.orbit.radius = r_.number(*v, what + ".radius", 0.0f, kNoMax, true);
      if (auto v = m.get("elevation"))
        c.orbit.elevation = r_.number(*v, what + ".elevation", -89.9f, 89.9f);
      if (auto v = m.get("start")) c.orbit.start = r_.number(*v, what + ".start");
      if (auto v = m.get("turns"))
        c.orbit.turns = r_.number(*v, what + ".turns", -1000.0f, 1000.0f);
      m.finish();
    } else if (type == "dolly") {
      c.type = anim::CameraMove::Type::Dolly;
      MapReader m(r_, body, what);
      c.dolly.from = point(m, "from", what);
      c.dolly.target = point(m, "target", what);
      if (auto v = m.get("speed")) c.dolly.speed = r_.number(*v, what + ".speed", 0.0f, 0.5f, true);
      m.finish();
    } else if (type == "path") {
      c.type = anim::CameraMove::Type::Path;
      MapReader m(r_, body, what);
      auto w = m.get("waypoints");
      if (!w) r_.fail(body, what + ": expected 'waypoints', a list of at least 2 points");
      r_.plain(*w, what + ".waypoints");
      if (!w->IsSequence() || w->size() < 2)
        r_.fail(*w,
                what + ".waypoints: expected a list of at least 2 points, got " + Reader::show(*w));
      for (size_t i = 0; i < w->size(); ++i) {
        const Vec3f p = r_.vec3((*w)[i], what + ".waypoints[" + std::to_string(i) + "]");
        c.path.waypoints.push_back({p.x, p.y, p.z});
      }
      c.path.lookAt = point(m, "look_at", what);
      if (auto v = m.get("min_distance"))
        c.path.minDistance = r_.number(*v, what + ".min_distance", 0.0f);
      m.finish();
    } else {
      r_.fail(n.begin()->first,
              "animation.camera: expected orbit, dolly or path, got '" + type + "'");
    }
    return c;
  }

  Reader& r_;
  std::map<std::string, int> named_;
  Scene* scene_ = nullptr;
  int nodes_ = 0, depth_ = 0;
};

}  // namespace

namespace {

// The node at one step of an edit's path: a map key (created if missing) or an existing index.
struct PathStep {
  std::string key;
  long index = -1;  // >= 0: a list index
};

std::vector<PathStep> editPath(const SceneEdit& e) {
  auto bad = [&](const std::string& why) -> SceneError {
    return SceneError(e.origin, 0, 0,
                      "'" + e.key + "' is not a key path: " + why +
                          " (write keys separated by '.', list items as [N], "
                          "e.g. camera.fov or lights[0].intensity)");
  };
  std::vector<PathStep> steps;
  size_t i = 0;
  const std::string& k = e.key;
  if (k.empty()) throw bad("it is empty");
  while (i < k.size()) {
    if (k[i] == '[') {
      const size_t close = k.find(']', i);
      if (close == std::string::npos || close == i + 1) throw bad("an unclosed or empty [ ]");
      long v = 0;
      const auto [end, ec] = std::from_chars(k.data() + i + 1, k.data() + close, v);
      if (ec != std::errc() || end != k.data() + close || v < 0)
        throw bad("'" + k.substr(i, close - i + 1) + "' is not a list index");
      if (steps.empty()) throw bad("it starts with a list index");
      steps.push_back({"", v});
      i = close + 1;
      if (i < k.size() && k[i] == '.') ++i;
      continue;
    }
    size_t end = i;
    while (end < k.size() && k[end] != '.' && k[end] != '[') ++end;
    if (end == i) throw bad("an empty key");
    steps.push_back({k.substr(i, end - i), -1});
    i = end;
    if (i < k.size() && k[i] == '.') {
      ++i;
      if (i == k.size()) throw bad("it ends with '.'");
    }
  }
  return steps;
}

// Applies the edits to the document, in order; returns the new value nodes with their origins.
void applyEdits(YAML::Node& root, const std::vector<SceneEdit>& edits, Reader& r) {
  for (const SceneEdit& e : edits) {
    YAML::Node value;
    try {
      value = YAML::Load(e.value);
    } catch (const YAML::Exception& x) {
      throw SceneError(e.origin, 0, 0, "the value is not valid YAML: " + x.msg);
    }
    const std::vector<PathStep> path = editPath(e);
    if (!root.IsMap() && !root.IsNull())
      throw SceneError(e.origin, 0, 0, "the scene is not a map of sections");
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur = root;
    std::string where;
    for (size_t s = 0; s < path.size(); ++s) {
      const PathStep& step = path[s];
      const bool last = s + 1 == path.size();
      if (step.index >= 0) {
        std::string item = where;
        item.append("[").append(std::to_string(step.index)).append("]");
        if (!cur.IsSequence() || static_cast<size_t>(step.index) >= cur.size()) {
          std::string why = where;
          why.append(cur.IsSequence() ? " has " + std::to_string(cur.size()) + " items"
                                      : " is not a list");
          throw SceneError(e.origin, 0, 0, why + ", so there is no " + item);
        }
        where = item;
        if (last) {
          cur[step.index] = value;
        } else {
          cur.reset(cur[step.index]);
        }
        continue;
      }
      where += (where.empty() ? "" : ".") + step.key;
      if (cur.IsNull()) cur = YAML::Node(YAML::NodeType::Map);
      if (!cur.IsMap())
        throw SceneError(e.origin, 0, 0, "cannot set " + where + ": its parent is not a map");
      if (last) {
        cur[step.key] = value;
      } else {
        YAML::Node child = cur[step.key];
        if (!child.IsDefined() || child.IsNull()) cur[step.key] = YAML::Node(YAML::NodeType::Map);
        cur.reset(cur[step.key]);
      }
    }
    r.noteEdited(value, e.origin);
  }
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& file,
                 const std::vector<SceneEdit>& edits) {
  Reader r(file);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    r.fail(e.mark,
           "the file nests lists and maps more than " + std::to_string(e.depth()) + " levels deep");
  } catch (const YAML::ParserException& e) {
    r.fail(e.mark, "invalid YAML: " + e.msg);
  }
  if (docs.size() > 1)
    r.fail(docs[1], "a scene file holds one YAML document, but a second one starts here");
  YAML::Node root = docs.empty() ? YAML::Node() : docs[0];
  applyEdits(root, edits, r);
  SceneParser p(r);
  return p.parse(root);
}

Scene loadScene(const std::string& path, const std::vector<SceneEdit>& edits) {
  std::ostringstream ss;
  if (path == "-") {
    ss << std::cin.rdbuf();
    return parseScene(ss.str(), "<stdin>", edits);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "cannot open the scene file");
  ss << in.rdbuf();
  return parseScene(ss.str(), path, edits);
}

Scene defaultScene(const std::vector<SceneEdit>& edits) {
  return parseScene(kDefaultSceneText, "<built-in default scene>", edits);
}

}  // namespace rm
