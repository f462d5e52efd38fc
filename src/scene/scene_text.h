// A scene's YAML text edited as text, for drivers that keep a scene the user changes (the
// explorer): the same edits as --set (with the same limits and messages), keys removed, and the
// tree written back as YAML that the parser reads to the same scene. Comments are not kept.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace rm {

struct SceneTextEdit {
  std::vector<SceneEdit> set;       // as --set KEY=VALUE
  std::vector<std::string> remove;  // map keys by path (camera.direction); missing ones are fine
};

// The text with the edits applied (removals first), written back as YAML. Throws SceneError
// (positions in `text` are reported in `file`); the result is not parsed as a scene here.
std::string editSceneText(const std::string& text, const std::string& file,
                          const SceneTextEdit& edit);

// The text as the explorer writes scenes: block maps; lists of scalars and small maps of
// scalars in flow style ([1, 2, 3], {power: 8, iterations: 22}). Throws SceneError.
std::string normalisedSceneText(const std::string& text, const std::string& file);

}  // namespace rm
