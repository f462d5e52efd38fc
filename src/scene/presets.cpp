#include "scene/presets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

namespace rm {

std::string sceneNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

namespace {

std::vector<SceneEdit> concat(std::initializer_list<const std::vector<SceneEdit>*> lists) {
  std::vector<SceneEdit> out;
  for (const auto* l : lists) out.insert(out.end(), l->begin(), l->end());
  return out;
}

// The preview's half size, unless the user gave a size or a scale.
bool halvesSize(const ScenePresets& p) {
  return p.preview && !p.width && !p.height && p.scale <= 0.0;
}

// The size from one side given alone (the other keeps the aspect ratio of the scene as the
// user's other values leave it) and the scale, as edits after the sides given.
std::vector<SceneEdit> derivedSize(const ScenePresets& p, const Scene& original,
                                   const Scene& given) {
  const double scale = p.scale > 0.0 ? p.scale : halvesSize(p) ? 0.5 : 0.0;
  const double w0 = original.settings.width, h0 = original.settings.height;
  double w = given.settings.width, h = given.settings.height;
  std::string why;
  if (p.width && !p.height) {
    h = std::max(1.0, std::round(w * h0 / w0));
    why = p.widthOrigin + *p.width + " (the height keeps the scene's aspect ratio)";
  } else if (!p.width && p.height) {
    w = std::max(1.0, std::round(h * w0 / h0));
    why = p.heightOrigin + *p.height + " (the width keeps the scene's aspect ratio)";
  }
  if (scale > 0.0) {
    w = std::max(1.0, std::round(w * scale));
    h = std::max(1.0, std::round(h * scale));
    why = p.scale > 0.0 ? p.scaleOrigin + sceneNumber(p.scale)
                        : p.previewOrigin + " (half the width and height)";
  }
  return {{"render.width", sceneNumber(w), why}, {"render.height", sceneNumber(h), why}};
}

}  // namespace

Scene readScene(const SceneSource& source, const ScenePresets& p,
                const std::vector<SceneEdit>& frameEdits) {
  auto read = [&](const std::vector<SceneEdit>& e) {
    if (source.builtin) return defaultScene(e);
    return parseScene(source.text, source.file, e);
  };
  const std::vector<SceneEdit> user = concat({&frameEdits, &p.user});
  std::vector<SceneEdit> size;
  if (p.width) size.push_back({"render.width", *p.width, p.widthOrigin + *p.width});
  if (p.height) size.push_back({"render.height", *p.height, p.heightOrigin + *p.height});
  const Scene given = read(concat({&user, &size}));  // validates every value given
  const bool resized =
      p.width.has_value() != p.height.has_value() || p.scale > 0.0 || halvesSize(p);
  if (!p.preview && !resized && !p.alpha) return given;

  std::vector<SceneEdit> preview;
  if (p.preview) {
    const bool sppGiven = std::any_of(user.begin(), user.end(),
                                      [](const SceneEdit& e) { return e.key == "render.spp"; });
    if (!sppGiven) preview.push_back({"render.spp", "1", p.previewOrigin});
    // Half the size: half the threshold in pixels is the full render's in scene units.
    const RenderSettings s = read(user).settings;
    if (s.epsilonMode == EpsilonMode::Pixel && halvesSize(p))
      preview.push_back({"render.epsilon", sceneNumber(s.epsilon * 0.5), p.previewOrigin});
  }
  if (resized) {
    const std::vector<SceneEdit> derived = derivedSize(p, read(user), given);
    size.insert(size.end(), derived.begin(), derived.end());
  }
  std::vector<SceneEdit> alpha;
  if (p.alpha) {
    if (given.environmentMap)
      throw SceneError(p.alphaOrigin, 0, 0,
                       "the sky of a scene with an environment map (environment.map) is the map, "
                       "which a transparent sky cannot leave out (yet); render without " +
                           p.alphaOrigin);
    for (const char* key : {"environment.zenith", "environment.horizon", "environment.ground"})
      alpha.push_back({key, "[0, 0, 0]", p.alphaOrigin});
  }
  return read(concat({&preview, &user, &size, &alpha}));
}

}  // namespace rm
