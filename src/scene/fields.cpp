#include "scene/fields.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <utility>

#include "scene/input_limits.h"
#include "scene/parser_internal.h"
#include "sdf/shape_table.h"

namespace rm {

namespace {

using Hints = std::map<std::pair<int, int>, parsing::ValueHint>;

const ShapeEntry* shapeNamed(const std::string& name) {
  for (const ShapeEntry& e : kShapeTable)
    if (name == e.name) return &e;
  return nullptr;
}

std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A value on one line ([1, 2, 3] even where the file writes a block list).
std::string yamlText(const YAML::Node& n) {
  YAML::Node flow = YAML::Clone(n);
  if (flow.IsSequence() || flow.IsMap()) flow.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter out;
  out << flow;
  return out.c_str();
}

void setRange(SceneField& f, float lo, float hi) {
  f.hasMin = lo > kNoMin;
  f.hasMax = hi < kNoMax;
  f.min = lo;
  f.max = hi;
}

// What the parser reads the value at an edit's key path as, when the text does not give it (null:
// not a value a control could set).
using Probe = std::function<std::optional<parsing::ValueHint>(const std::string& key)>;

class FieldWalker {
 public:
  FieldWalker(const Hints& hints, const parsing::AskedKeys& asked, Probe probe)
      : hints_(hints), asked_(asked), probe_(std::move(probe)) {}
  std::vector<SceneField> fields;

  // `label`: the value's own key, or its list's and its number ("steps #2").
  void walk(const YAML::Node& n, const std::string& path, const std::string& group,
            const std::string& label = "") {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        if (!kv.first.IsScalar() || !editableKey(kv.first.Scalar())) continue;
        const std::string key = kv.first.Scalar();
        const std::string at = path.empty() ? key : path + "." + key;
        const std::string& named = key;  // the page heads a map's values by its path
        const ShapeEntry* shape = group == "object" ? shapeNamed(key) : nullptr;
        if (shape && (kv.second.IsMap() || kv.second.IsNull()))
          shapeFields(*shape, kv.second, at, group);
        else
          walk(kv.second, at, group, named);
      }
      absentFields(n, path, group, {});
    } else if (n.IsSequence() && !hinted(n)) {
      for (size_t i = 0; i < n.size(); ++i)
        walk(n[i], path + "[" + std::to_string(i) + "]", group,
             (label.empty() ? "#" : label + " #") + std::to_string(i + 1));
    } else if (n.IsScalar() || n.IsSequence()) {
      valueField(n, path, group, label.empty() ? path : label);
    }
  }

 private:
  bool hinted(const YAML::Node& n) const {
    return hints_.count({n.Mark().line, n.Mark().column}) != 0;
  }

  // A key an edit's path can name: not empty, no '.', '[' or ']' (a material's name may be any
  // text, but a --set path could not reach it).
  static bool editableKey(const std::string& k) {
    return !k.empty() && k.find_first_of(".[]") == std::string::npos;
  }

  void valueField(const YAML::Node& n, const std::string& path, const std::string& group,
                  const std::string& label) {
    auto h = hints_.find({n.Mark().line, n.Mark().column});
    if (h == hints_.end()) return;  // read by the parser as something not edited here
    fields.push_back(fieldOf(h->second, path, group, label, yamlText(n)));
  }

  static SceneField fieldOf(const parsing::ValueHint& v, const std::string& path,
                            const std::string& group, const std::string& label,
                            const std::string& value) {
    SceneField f;
    f.key = path;
    f.group = group;
    f.label = label;
    f.value = value;
    f.given = !value.empty();
    switch (v.kind) {
      case parsing::ValueHint::Float:
        f.kind = SceneField::Float;
        break;
      case parsing::ValueHint::Int:
        f.kind = SceneField::Int;
        break;
      case parsing::ValueHint::Vec3:
        f.kind = SceneField::Vec3;
        break;
      case parsing::ValueHint::Color:
        f.kind = SceneField::Color;
        break;
      case parsing::ValueHint::Choice:
        f.choices = v.choices;
        f.kind = v.choices == std::vector<std::string>{"true", "false"} ||
                         v.choices == std::vector<std::string>{"false", "true"}
                     ? SceneField::Bool
                     : SceneField::Choice;
        break;
    }
    setRange(f, v.lo, v.hi);
    return f;
  }

  // The keys the parser asked the map for that the text leaves out, each a value a control can
  // set (what the parser reads it as, from a probe); the shapes' own parameters are elsewhere.
  void absentFields(const YAML::Node& map, const std::string& path, const std::string& group,
                    const std::set<std::string>& skip) {
    auto asked = asked_.find({map.Mark().line, map.Mark().column});
    if (asked == asked_.end()) return;
    std::set<std::string> seen;
    for (const std::string& key : asked->second) {
      const YAML::Node& view = map;
      if (!seen.insert(key).second || skip.count(key) || view[key] || shapeNamed(key) ||
          !editableKey(key) || key == "union" || key == "intersection" || key == "subtraction")
        continue;
      const std::string at = path + "." + key;
      if (const auto hint = probe_(at)) fields.push_back(fieldOf(*hint, at, group, key, ""));
    }
  }

  // Every parameter of a shape, from its table, given or not; the node's other keys as values.
  void shapeFields(const ShapeEntry& shape, const YAML::Node& n, const std::string& path,
                   const std::string& group) {
    std::set<std::string> params;
    for (int i = 0; i < shape.paramCount; ++i) {
      const ParamSpec& p = shape.params[i];
      params.insert(p.name);
      SceneField f;
      f.key = path + "." + p.name;
      f.group = group;
      f.label = p.name;
      f.doc = p.doc ? p.doc : "";
      const int count = paramFloatCount(p.type);
      f.kind = p.type == ParamType::Int    ? SceneField::Int
               : p.type == ParamType::Vec3 ? SceneField::Vec3
               : count == 1                ? SceneField::Float
                                           : SceneField::Text;
      std::string def = count == 1 ? number(p.def[0]) : "[";
      for (int k = 0; count > 1 && k < count; ++k)
        def += number(p.def[k]) + (k + 1 < count ? ", " : "]");
      f.defaultValue = def;
      const YAML::Node& view = n;
      f.value = n.IsMap() && view[p.name] ? yamlText(view[p.name]) : def;
      setRange(f, p.minValue, p.maxValue);
      fields.push_back(std::move(f));
    }
    if (!n.IsMap()) return;
    for (const auto& kv : n)
      if (kv.first.IsScalar() && editableKey(kv.first.Scalar()) && !params.count(kv.first.Scalar()))
        walk(kv.second, path + "." + kv.first.Scalar(), group, kv.first.Scalar());
    absentFields(n, path, group, params);
  }

  const Hints& hints_;
  const parsing::AskedKeys& asked_;
  Probe probe_;
};

}  // namespace

namespace {

YAML::Node loadText(parsing::Reader& r, const std::string& text) {
  return limits::loadYamlDocument(
      text, "the file", [&r](const YAML::Mark& at, const std::string& what) { r.fail(at, what); });
}

// The key path with its list indices left out, for the probes' cache: lights[1].intensity is read
// as lights[0].intensity is.
std::string pathShape(const std::string& key) {
  std::string out;
  bool inIndex = false;
  for (char c : key) {
    if (c == '[') inIndex = true;
    if (!inIndex) out += c;
    if (c == ']') inIndex = false, out += "[]";
  }
  return out;
}

// What the parser reads `key` as: the scene read once more with the key set (to a list, which no
// reader takes for a file name), its value's hint recorded before the value is checked. Cached
// by the key's shape: the answer depends on the parser, not on the scene.
std::optional<parsing::ValueHint> probeKey(const std::string& text, const std::string& file,
                                           const std::string& key) {
  static std::mutex mutex;
  static std::map<std::string, std::optional<parsing::ValueHint>> cache;
  const std::string shape = pathShape(key);
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(shape);
    if (it != cache.end()) return it->second;
  }
  parsing::Reader r(file);
  std::vector<parsing::ValueHint> hints;
  r.recordHints(&hints);
  try {
    YAML::Node root = loadText(r, text);
    parsing::applyEdits(root, {{key, "[0]", "probe"}}, r);
    parsing::SceneParser(r).parse(root);
  } catch (const std::exception&) {  // the value is wrong for it, as expected
  }
  std::optional<parsing::ValueHint> found;
  for (const parsing::ValueHint& h : hints)
    if (h.edited) {
      found = h;
      break;
    }
  std::lock_guard<std::mutex> lock(mutex);
  cache.emplace(shape, found);
  return found;
}

}  // namespace

std::vector<SceneField> sceneFields(const std::string& text, const std::string& file) {
  parsing::Reader r(file);
  std::vector<parsing::ValueHint> recorded;
  parsing::AskedKeys asked;
  r.recordHints(&recorded, &asked);
  YAML::Node root = loadText(r, text);
  parsing::SceneParser(r).parse(root);
  Hints hints;
  for (parsing::ValueHint& h : recorded) hints.emplace(std::make_pair(h.line, h.column), h);
  FieldWalker w(hints, asked, [&](const std::string& key) { return probeKey(text, file, key); });
  // The sections in the order of the panel; the animation section is the keyframes' business.
  for (const char* section : {"object", "camera", "lights", "materials", "environment", "render"}) {
    const YAML::Node& view = root;
    if (root.IsMap() && view[section]) w.walk(view[section], section, section, "");
  }
  return w.fields;
}

const char* fieldKindName(SceneField::Kind kind) {
  switch (kind) {
    case SceneField::Float:
      return "float";
    case SceneField::Int:
      return "int";
    case SceneField::Vec3:
      return "vec3";
    case SceneField::Color:
      return "color";
    case SceneField::Bool:
      return "bool";
    case SceneField::Choice:
      return "choice";
    case SceneField::Text:
      return "text";
  }
  return "text";
}

}  // namespace rm
