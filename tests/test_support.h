// For the tests: the example scenes (examples/*.yaml, read at run time: examples come and go) and
// scenes made small for fast renders.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "scene/overrides.h"
#include "scene/scene.h"
#include "source_dir.h"

namespace rm::test {

// The .yaml files in dir, sorted; none when dir is not a directory.
inline std::vector<std::filesystem::path> yamlFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

inline std::filesystem::path examplesDir() { return sourceDir() / "examples"; }

// The examples' names (examples/NAME.yaml), sorted.
inline std::vector<std::string> exampleNames() {
  std::vector<std::string> names;
  for (const auto& f : yamlFiles(examplesDir())) names.push_back(f.stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline std::filesystem::path examplePath(const std::string& name) {
  return examplesDir() / (name + ".yaml");
}

// The scene at width x height pixels with spp samples a pixel, as --width, --height and --spp set.
inline Scene shrunk(Scene scene, int width, int height, int spp) {
  SceneOverrides o;
  o.width = width;
  o.height = height;
  o.spp = spp;
  applyOverrides(scene, o);
  return scene;
}

// examples/NAME.yaml for a fast render: width x height pixels, and its samples a pixel but at
// most maxSpp.
inline Scene smallExampleScene(const std::string& name, int width, int height, int maxSpp) {
  Scene scene = loadScene(examplePath(name).string());
  const int spp = std::min(scene.settings.spp, maxSpp);
  return shrunk(std::move(scene), width, height, spp);
}

inline std::shared_ptr<CompiledScene> smallExample(const std::string& name, int width, int height,
                                                   int maxSpp) {
  return compileScene(smallExampleScene(name, width, height, maxSpp));
}

// The built-in default scene (examples/mandelbulb.yaml) at width x height with spp samples.
inline std::shared_ptr<CompiledScene> smallDefaultScene(int width, int height, int spp) {
  return compileScene(shrunk(defaultScene(), width, height, spp));
}

// Expects the scene text to fail to parse or compile; returns the error.
inline SceneError parseError(const std::string& text) {
  try {
    compileScene(parseScene(text, "<test>"));
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no SceneError for:\n" << text;
  return SceneError("<none>", 0, 0, "");
}

}  // namespace rm::test
