#include "scene/scene_text.h"

#include <yaml-cpp/yaml.h>

#include <sstream>

#include "scene/input_limits.h"
#include "scene/parser_internal.h"

namespace rm {

namespace {

YAML::Node load(const std::string& text, const std::string& file) {
  return limits::loadYamlDocument(text, "the file",
                                  [&file](const YAML::Mark& at, const std::string& what) {
                                    throw SceneError(file, at.line >= 0 ? at.line + 1 : 1,
                                                     at.column >= 0 ? at.column + 1 : 1, what);
                                  });
}

bool allScalars(const YAML::Node& n) {
  for (const auto& item : n) {
    const YAML::Node& v = n.IsMap() ? item.second : item;
    if (!v.IsScalar() && !v.IsNull()) return false;
  }
  return true;
}

// Flow style for the short things people write on one line; a section (depth 1) is a block.
bool flowStyle(const YAML::Node& n, int depth) {
  if (n.IsSequence()) return n.size() <= 16 && allScalars(n);
  if (n.IsMap()) return depth > 1 && n.size() <= 4 && allScalars(n);
  return false;
}

void emit(YAML::Emitter& out, const YAML::Node& n, int depth = 0) {
  if (n.IsScalar()) {
    out << n.Scalar();
  } else if (n.IsNull() || !n.IsDefined()) {
    out << YAML::Null;
  } else if (n.IsSequence()) {
    out << (flowStyle(n, depth) ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (const auto& item : n) emit(out, item, depth + 1);
    out << YAML::EndSeq;
  } else {
    out << (flowStyle(n, depth) ? YAML::Flow : YAML::Block) << YAML::BeginMap;
    for (const auto& item : n) {
      out << YAML::Key;
      emit(out, item.first, depth + 1);
      out << YAML::Value;
      emit(out, item.second, depth + 1);
    }
    out << YAML::EndMap;
  }
}

std::string written(const YAML::Node& root) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, root);
  std::string s = out.c_str();
  if (!s.empty() && s.back() != '\n') s += '\n';
  return s;
}

// Removes the map key at a dotted path of map keys, when it is there.
void removeKey(YAML::Node root, const std::string& path) {
  YAML::Node cur = root;
  size_t start = 0;
  for (;;) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    const YAML::Node& view = cur;  // const: looking a key up must not add it
    if (!cur.IsMap() || !view[key]) return;
    if (dot == std::string::npos) {
      cur.remove(key);
      return;
    }
    cur.reset(view[key]);
    start = dot + 1;
  }
}

}  // namespace

std::string editSceneText(const std::string& text, const std::string& file,
                          const SceneTextEdit& edit) {
  YAML::Node root = load(text, file);
  for (const std::string& k : edit.remove) removeKey(root, k);
  parsing::Reader r(file);
  parsing::applyEdits(root, edit.set, r);
  return written(root);
}

std::string normalisedSceneText(const std::string& text, const std::string& file) {
  return written(load(text, file));
}

}  // namespace rm
