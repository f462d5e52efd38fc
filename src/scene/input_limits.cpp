#include "scene/input_limits.h"

#include <yaml-cpp/depthguard.h>

#include <optional>
#include <string_view>
#include <vector>

namespace rm::limits {
namespace {

std::string count(long n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<size_t>(i), ",");
  return s;
}

// Where a second YAML document starts in `text`, if one does: a document marker at the start of a
// line ("---", or "..." and then more) after content. (Markers at the start of a line cannot be
// inside a value: YAML ends a block scalar there and forbids them in quoted ones.)
std::optional<YAML::Mark> secondDocument(const std::string& text) {
  bool content = false, ended = false;
  size_t at = 0;
  for (int line = 0; at <= text.size(); ++line) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + at, end - at);
    auto marker = [&](const char* m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t' || l[3] == '\r');
    };
    const size_t first = l.find_first_not_of(" \t\r");
    const bool blank = first == std::string_view::npos || l[first] == '#';
    YAML::Mark here;
    here.pos = static_cast<int>(at), here.line = line, here.column = 0;
    if (marker("---")) {
      if (content || ended) return here;
      content = l.find_first_not_of(" \t\r", 3) != std::string_view::npos &&
                l[l.find_first_not_of(" \t\r", 3)] != '#';
    } else if (marker("...")) {
      ended = content || ended;
    } else if (!blank && l[0] != '%') {
      if (ended) return here;
      content = true;
    }
    at = end + 1;
  }
  return std::nullopt;
}

}  // namespace

void checkYamlTree(const YAML::Node& root, const std::string& what, const Refusal& refuse) {
  // Depth first, with an explicit stack: the walk itself must not recurse without bound.
  struct Item {
    YAML::Node node;
    int depth;
  };
  std::vector<Item> stack{{root, 0}};
  long visited = 0;
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const YAML::Node& n = item.node;
    if (!n.IsDefined()) continue;
    if (++visited > kMaxYamlNodes)
      refuse(n.Mark(), what + " expands to more than " + count(kMaxYamlNodes) +
                           " values (every use of a YAML alias counts: an alias used many times "
                           "over expands to that many values)");
    if (n.IsScalar()) {
      if (n.Scalar().size() > kMaxScalarBytes)
        refuse(n.Mark(), what + " has a value of " + count(static_cast<long>(n.Scalar().size())) +
                             " bytes; one value holds at most " +
                             count(static_cast<long>(kMaxScalarBytes)));
      continue;
    }
    if (!n.IsSequence() && !n.IsMap()) continue;
    if (item.depth >= kMaxYamlDepth)
      refuse(n.Mark(), what + " nests lists and maps more than " + std::to_string(kMaxYamlDepth) +
                           " levels deep (or uses a YAML alias inside the list or map it names)");
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (n.IsMap()) {
        stack.push_back({it->first, item.depth + 1});
        stack.push_back({it->second, item.depth + 1});
      } else {
        stack.push_back({*it, item.depth + 1});
      }
    }
  }
}

YAML::Node loadYamlDocument(const std::string& text, const std::string& what,
                            const Refusal& refuse) {
  if (text.size() > kMaxTextBytes)
    refuse(YAML::Mark::null_mark(), what + " has " + count(static_cast<long>(text.size())) +
                                        " bytes; at most " +
                                        count(static_cast<long>(kMaxTextBytes)) + " are read");
  // One document: yaml-cpp's LoadAll can loop for ever on some broken texts (a stray ',' at the
  // top), so the first document is loaded on its own and a second is found by its marker.
  if (const std::optional<YAML::Mark> second = secondDocument(text))
    refuse(*second, what + " holds one YAML document, but a second one starts here");
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    refuse(e.mark,
           what + " nests lists and maps more than " + std::to_string(e.depth()) + " levels deep");
  } catch (const YAML::ParserException& e) {
    refuse(e.mark, "invalid YAML in " + what + ": " + e.msg);
  }
  checkYamlTree(doc, what, refuse);
  return doc;
}

}  // namespace rm::limits
