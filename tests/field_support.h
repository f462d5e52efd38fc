// A scene of one object, and its distance at a point (the scalar evaluator), for the tests of
// shapes and operators.
#pragma once

#include <memory>
#include <string>

#include "engine/field.h"
#include "scene/scene.h"

namespace rm::test {

// `object` is the YAML under `object:`, indented by two spaces.
inline std::unique_ptr<CompiledScene> objectScene(const std::string& object) {
  return compileScene(parseScene("object:\n" + object, "<test>"));
}

inline double distanceOf(const CompiledScene& s, double x, double y, double z) {
  const float fx = float(x), fy = float(y), fz = float(z);
  float d;
  distanceFieldScalar(s.program, &fx, &fy, &fz, 1, &d);
  return d;
}

}  // namespace rm::test
