// An interactive preview, as the explorer shows it: each new view or scene (a "generation") is
// rendered as a ladder of frames — first at a reduced resolution chosen so that the frame takes
// about the frame budget, then the whole image at one sample per pixel, then progressive rounds
// of samples up to the scene's samples per pixel (the still session's rounds) — and a newer
// generation cancels the one in flight at once. The reduced frame keeps the full image's surface
// threshold in scene units (a `pixel` threshold is scaled with the resolution), so it shows the
// structures the final image will have. The driver turns each frame's film into what it sends
// (the explorer: a JPEG) through `encode`, on the preview's thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/renderer.h"

namespace rm {

struct PreviewFrame {
  uint64_t seq = 0;         // 0: no frame yet; frames of a session count up from 1
  uint64_t generation = 0;  // the input it shows
  int width = 0, height = 0;
  double scale = 1.0;     // width / the scene's width
  int samples = 0;        // per pixel, so far
  int spp = 0;            // the scene's
  double renderMs = 0.0;  // the render of this frame (for a round: of the rounds so far)
  double inputMs = 0.0;   // from the input (show()) to this frame being ready
  double encodeMs = 0.0;  // the driver's encode (and the depths) of this frame
  bool complete = false;  // every sample of the scene done
  std::string image;      // what the driver's encode made of the film
  // The scene of the generation, at its whole size (for the rays of the frame's pixels).
  std::shared_ptr<const CompiledScene> scene;
  // Distance along each pixel's primary ray to the surface (+inf: none), rows top to bottom.
  std::vector<float> depth;
};

struct PreviewOptions {
  double frameBudgetMs = 50.0;  // the reduced frame's target render time
  int maxDivisor = 8;           // the reduced frame is at least 1/maxDivisor of each side
  // The largest image the preview renders (3840 x 2160): a larger scene's preview is scaled down
  // to it (its film takes 64 bytes a pixel).
  double maxPixels = 3840.0 * 2160.0;
  // After the reduced frame the preview leaves the cores to the viewer for a moment: it waits
  // until the frame is taken (waitFrame), at most `handoff`, then `handoffDraw` more, so that the
  // frame is decoded and drawn before the whole image's render takes every core.
  std::chrono::milliseconds handoff{40}, handoffDraw{8};
};

// The reduced-resolution scene of a preview: each side divided by `divisor` (at least 1 pixel),
// the same surface threshold in scene units, and (oneSample) one sample per pixel.
CompiledScene reducedScene(const CompiledScene& scene, int divisor, bool oneSample = true);

// The divisor of each side that brings a 1-sample frame of `pixels` pixels, at `msPerPixel`, to
// about `budgetMs`: 1 (the whole image) to maxDivisor.
int previewDivisor(double msPerPixel, double pixels, double budgetMs, int maxDivisor);

class PreviewSession {
 public:
  using Encode = std::function<std::string(const FilmRegion& film, const CompiledScene& scene)>;

  PreviewSession(std::unique_ptr<Renderer> renderer, Encode encode, PreviewOptions options = {});
  ~PreviewSession();  // cancels the render in flight and joins the thread
  PreviewSession(const PreviewSession&) = delete;
  PreviewSession& operator=(const PreviewSession&) = delete;

  // Starts rendering `scene` (cancelling the generation in flight); returns its generation.
  uint64_t show(std::shared_ptr<const CompiledScene> scene);
  // The newest frame with seq > after, waiting up to `timeout` for one; false when none came.
  bool waitFrame(uint64_t after, std::chrono::milliseconds timeout, PreviewFrame& out);
  PreviewFrame latest() const;
  // The scene of the newest generation (null before the first show()).
  std::shared_ptr<const CompiledScene> scene() const;
  const char* backend() const { return renderer_->name(); }
  // A render error of the newest generation ("" when none).
  std::string error() const;

 private:
  void run();
  void handOff(uint64_t generation);
  void renderGeneration(uint64_t generation, const std::shared_ptr<const CompiledScene>& scene,
                        std::chrono::steady_clock::time_point input);
  void publish(uint64_t generation, const std::shared_ptr<const CompiledScene>& whole,
               const FilmRegion& film, const CompiledScene& scene, double scale, int samples,
               int spp, double renderMs, std::chrono::steady_clock::time_point input,
               bool complete);

  std::unique_ptr<Renderer> renderer_;
  Encode encode_;
  PreviewOptions options_;
  double msPerPixel_ = 0.0;  // measured on the last 1-sample frames (0: none yet)

  mutable std::mutex mutex_;
  std::condition_variable wake_;    // a new generation, or stopping
  std::condition_variable framed_;  // a new frame
  std::shared_ptr<const CompiledScene> pending_;
  std::shared_ptr<const CompiledScene> current_;
  std::chrono::steady_clock::time_point pendingInput_;
  uint64_t generation_ = 0, rendering_ = 0;
  uint64_t taken_ = 0;  // the newest frame a waitFrame returned
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  PreviewFrame latest_;
  std::string error_;
  std::thread thread_;
};

}  // namespace rm
