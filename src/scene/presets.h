// What a driver asks of a scene besides its own keys, as scene edits the parser reads: the
// user's values (--set and its shorthands, Python's keyword arguments), then the presets — a
// preview, one side of the image keeping the aspect ratio, a scale, a transparent sky — in one
// order and with one set of messages for every driver (the command line, Python, the explorer).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rm {

// The scene's text and its name, or the built-in default scene (text empty, builtin true).
struct SceneSource {
  std::string text;
  std::string file;  // for messages ("<stdin>" for standard input)
  bool builtin = false;
};

struct ScenePresets {
  // Values the user gave, in order (a later one wins); origins name the option.
  std::vector<SceneEdit> user;
  // render.width / render.height given alone keep the scene's aspect ratio; both: as given.
  std::optional<std::string> width, height;
  // Origins of the size and scale edits: the value follows ("--width 640", "width=640").
  std::string widthOrigin = "--width ", heightOrigin = "--height ", scaleOrigin = "--scale ";
  double scale = 0.0;  // > 0: both sides times this, after the size
  // A quick look: half the width and height (unless a size or scale is given) and 1 sample (unless
  // render.spp was given), with the full render's surface threshold in scene units (a `pixel`
  // threshold is halved with the size), so that it shows the same structures.
  bool preview = false;
  bool alpha = false;  // a transparent sky
  std::string previewOrigin = "--preview", alphaOrigin = "--alpha";
};

// The scene with the presets applied: frameEdits (an animation frame's) first, then the user's
// values, the size, the preview, the scale, the sky. Every value goes through the parser, so a
// bad one is reported as the file's would be, naming its origin. Throws SceneError.
Scene readScene(const SceneSource& source, const ScenePresets& presets,
                const std::vector<SceneEdit>& frameEdits = {});

// A number as scene text (9 significant digits).
std::string sceneNumber(double v);

}  // namespace rm
