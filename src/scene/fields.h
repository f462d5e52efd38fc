// The editable values of a scene, for a driver that draws controls for them (the explorer's
// parameter panel): every value the scene's text gives, with what the parser reads it as (a
// number and its range, an integer, a vector, a colour, one of some words); every parameter of
// each shape the scene uses, from the shape registry's tables (range, default, documentation),
// given or not; and the other keys the parser asks for in the maps the text gives (a camera's
// aperture, a light's softness), not set, each with what the parser would read it as. Nothing here
// is a list of its own: the parser and the registry say it all.
#pragma once

#include <string>
#include <vector>

namespace rm {

struct SceneField {
  std::string key;    // the --set key path: object.mandelbulb.power, lights[0].color
  std::string group;  // the section: render, camera, lights, materials, environment, object
  std::string label;  // for a control: the key's last part (a list item's: "steps #2")
  enum Kind { Float, Int, Vec3, Color, Bool, Choice, Text } kind = Text;
  // YAML text of the value: the text's, or a shape parameter's default when the text leaves it
  // out; empty for another key the text leaves out (the parser's default applies).
  std::string value;
  bool given = true;  // the value is the text's or a registry default (else: empty, not set)
  bool hasMin = false, hasMax = false;
  float min = 0.0f, max = 0.0f;
  std::string defaultValue;  // YAML text; empty when the registry gives none
  std::string doc;
  std::vector<std::string> choices;
};

// Throws SceneError when the text is not a valid scene.
std::vector<SceneField> sceneFields(const std::string& text, const std::string& file);

const char* fieldKindName(SceneField::Kind kind);

}  // namespace rm
