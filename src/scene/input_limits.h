// The limits every text input is held to before anything reads it: scene files, `--set` values,
// the scene text Python passes, and any later input (the explorer's requests, imported files). A
// YAML document is walked as the reader will walk it, aliases expanded, so a small text that
// describes a huge tree ("billion laughs") or a cycle (`&a [*a]`) is refused at once, at its
// position, instead of growing without bound. The limits are core/input_limits.h's.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <string>

#include "core/input_limits.h"

namespace rm::limits {

// Where a limit was passed: the node (for its position) and what was passed.
using Refusal = std::function<void(const YAML::Mark& at, const std::string& what)>;

// Throws through `refuse` (which must not return) where `root` passes a limit; `what` names the
// input in messages ("the file", "the value").
void checkYamlTree(const YAML::Node& root, const std::string& what, const Refusal& refuse);

// The one YAML document of `text` (none: a null node), checked by checkYamlTree. `text` larger
// than kMaxTextBytes, invalid YAML, or a second document are refused the same way.
YAML::Node loadYamlDocument(const std::string& text, const std::string& what,
                            const Refusal& refuse);

}  // namespace rm::limits
