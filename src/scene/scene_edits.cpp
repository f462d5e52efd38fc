// Scene edits (--set KEY=VALUE, and the animator's frames): values put into the YAML tree at a
// key path before the scene is read, so that an edited scene is read by the same rules as a file.
#include <charconv>
#include <optional>

#include "scene/input_limits.h"
#include "scene/parser_internal.h"

namespace rm::parsing {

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

}  // namespace

// Each edit's value (YAML) put at its key path, a map key added where missing.
void applyEdits(YAML::Node& root, const std::vector<SceneEdit>& edits, Reader& r) {
  for (const SceneEdit& e : edits) {
    // The same limits as a file's (a cycle or an alias bomb in a value is refused here).
    const YAML::Node value = limits::loadYamlDocument(
        e.value, "the value", [&e](const YAML::Mark&, const std::string& what) {
          throw SceneError(e.origin, 0, 0, what);
        });
    const std::vector<PathStep> path = editPath(e);
    if (!root.IsMap() && !root.IsNull())  // the file's fault, not the edit's
      r.fail(root,
             "the scene: expected a map of sections (render, camera, lights, environment, "
             "materials, object), got " +
                 Reader::show(root));
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur = root;
    std::optional<YAML::Node> made;  // the outermost map the path made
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
        if (!child.IsDefined() || child.IsNull()) {
          cur[step.key] = YAML::Node(YAML::NodeType::Map);
          if (!made) made = cur[step.key];
        }
        cur.reset(cur[step.key]);
      }
    }
    // Errors about the value, or about a map the path made for it (an unknown section), name
    // the edit.
    r.noteEdited(made ? *made : value, e.origin);
  }
}

}  // namespace rm::parsing
