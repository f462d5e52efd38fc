// What every driver writes about a render, written once: the image's metadata (the EXR header's
// attributes and camera matrices, PNG text chunks) and the statistics as JSON. The command line,
// Python and the explorer call these, so their files and figures agree.
#pragma once

#include <string>

#include "engine/stats.h"
#include "io/image_output.h"
#include "render/compiled_scene.h"

namespace rm::io {

// "bounds,polynomial,..." of the Feature bits, or "none".
std::string featureList(uint32_t features);

// The image options of a render of `scene`: its display transform, metadata (the software, the
// scene's name, its settings, camera and channels, and with frame >= 0 the frame) and camera
// matrices. The driver sets the bit depth, alpha and cancel flag.
ImageOptions renderImageOptions(const CompiledScene& scene, const RenderStats& stats,
                                const std::string& sceneName, int frame = -1,
                                const std::string& software = "raymarch");

// s with quotes and backslashes escaped and control characters dropped, for a JSON string.
std::string jsonEscape(const std::string& s);

// The statistics of a render as a JSON object (one key a line); `extra`: more members, already
// JSON ("\"ranks\": [...]"), put before the closing brace.
std::string statsJson(const RenderStats& stats, const CompiledScene& scene,
                      const std::string& extra = "");

}  // namespace rm::io
