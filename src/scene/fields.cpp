#include "scene/fields.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <map>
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

class FieldWalker {
 public:
  explicit FieldWalker(const Hints& hints) : hints_(hints) {}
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
    SceneField f;
    f.key = path;
    f.group = group;
    f.label = label;
    f.value = yamlText(n);
    const parsing::ValueHint& v = h->second;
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
    fields.push_back(std::move(f));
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
  }

  const Hints& hints_;
};

}  // namespace

std::vector<SceneField> sceneFields(const std::string& text, const std::string& file) {
  parsing::Reader r(file);
  std::vector<parsing::ValueHint> recorded;
  r.recordHints(&recorded);
  YAML::Node root = limits::loadYamlDocument(
      text, "the file", [&r](const YAML::Mark& at, const std::string& what) { r.fail(at, what); });
  parsing::SceneParser(r).parse(root);
  Hints hints;
  for (parsing::ValueHint& h : recorded) hints.emplace(std::make_pair(h.line, h.column), h);
  FieldWalker w(hints);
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
