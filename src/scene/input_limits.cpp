#include "scene/input_limits.h"

#include <yaml-cpp/depthguard.h>

#include <vector>

namespace rm::limits {
namespace {

std::string count(long n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<size_t>(i), ",");
  return s;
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
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    refuse(e.mark,
           what + " nests lists and maps more than " + std::to_string(e.depth()) + " levels deep");
  } catch (const YAML::ParserException& e) {
    refuse(e.mark, "invalid YAML in " + what + ": " + e.msg);
  }
  if (docs.size() > 1)
    refuse(docs[1].Mark(), what + " holds one YAML document, but a second one starts here");
  if (docs.empty()) return YAML::Node();
  checkYamlTree(docs[0], what, refuse);
  return docs[0];
}

}  // namespace rm::limits
