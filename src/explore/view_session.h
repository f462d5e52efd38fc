// One explorer tab's scene: its YAML text (the one source of what the tab shows and saves), the
// scene read from it, the keyframes captured, and the engine's preview session rendering it.
// Every change goes through the scene's text and the parser, as a file and --set do, so that a
// saved scene renders to what the tab showed. Thread-safe: each call takes the tab's lock.
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "backends/backends.h"
#include "engine/preview.h"
#include "explore/guard.h"
#include "scene/scene.h"
#include "scene/scene_text.h"

namespace rm::explore {

using nlohmann::json;

class ViewSession {
 public:
  // file: the scene's name relative to the root ("" for a scene not saved yet).
  ViewSession(const FileRoot& root, Backend backend, int threads, const std::string& text,
              const std::string& file);

  json state();
  // Camera keys (position, target, up, fov, focus_distance, aperture): the preview starts anew.
  json setCamera(const json& body);
  json edit(const SceneTextEdit& edit);  // throws SceneError: the scene stays as it was
  json replaceText(const std::string& text);
  json open(const std::string& text, const std::string& file);
  // The animation at `seconds` (none: the scene itself).
  json showTime(std::optional<double> seconds);
  json pick(double fx, double fy);
  double distanceAtCamera();
  json addKey(double seconds);
  json deleteKey(double seconds);

  std::string text();
  std::string file();
  void setFile(const std::string& file);
  PreviewSession& preview() { return *preview_; }
  std::chrono::steady_clock::time_point lastUsed();
  void touch();

 private:
  // Reads and compiles `text` and shows it; throws SceneError and changes nothing when it fails.
  void adopt(const std::string& text);
  std::string sceneName() const;  // for messages and relative paths: the file in the root
  json stateLocked();
  json cameraJson() const;
  void checkFiles(const std::string& text) const;
  void writeAnimation();

  const FileRoot& root_;
  std::mutex mutex_;
  std::string text_, file_;
  Scene scene_;
  std::shared_ptr<const CompiledScene> compiled_;
  uint64_t generation_ = 0;
  std::optional<double> time_;
  // Keyframes: at each key time, the values of the scene's fields and camera (YAML text).
  std::map<double, std::map<std::string, std::string>> keys_;
  int baseFrames_ = 0;  // the scene's own animation's frames before the first key
  // Read without the tab's lock (which a slow edit may hold): steady clock ticks.
  std::atomic<std::chrono::steady_clock::rep> lastUsed_;
  std::unique_ptr<PreviewSession> preview_;
};

// The scene's display: a film's pixels as 8-bit sRGB, JPEG-encoded (the preview's frames).
std::string previewJpeg(const FilmRegion& film, const CompiledScene& scene);

}  // namespace rm::explore
