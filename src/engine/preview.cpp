#include "engine/preview.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "engine/job.h"
#include "engine/still.h"
#include "render/film_pixel.h"

namespace rm {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Each pixel's depth (its first sample's distance to the surface) for picking points.
std::vector<float> depthOf(const FilmRegion& film) {
  std::vector<float> out(static_cast<size_t>(film.width()) * film.height());
  const schedule::Rect& r = film.rect();
  size_t i = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      const FilmPixel& p = film.at(x, y);
      out[i++] = p.firstSample == kNoSample ? INFINITY : p.depth;
    }
  return out;
}

}  // namespace

CompiledScene reducedScene(const CompiledScene& scene, int divisor, bool oneSample) {
  CompiledScene s = scene;
  const int d = std::max(1, divisor);
  RenderSettings& r = s.settings;
  const int h = r.height;
  r.width = std::max(1, (r.width + d - 1) / d);
  r.height = std::max(1, (r.height + d - 1) / d);
  if (oneSample) {
    r.spp = 1;
    r.adaptive = 0;
  }
  // A pixel of the reduced image spans h / r.height pixels of the whole one: the same threshold
  // in scene units is that much smaller a fraction of it.
  if (r.epsilonMode == EpsilonMode::Pixel)
    r.epsilon = r.epsilon * static_cast<float>(r.height) / static_cast<float>(h);
  return s;
}

int previewDivisor(double msPerPixel, double pixels, double budgetMs, int maxDivisor) {
  if (!(msPerPixel > 0.0) || !(budgetMs > 0.0)) return std::max(1, maxDivisor / 2);
  const double d = std::ceil(std::sqrt(msPerPixel * pixels / budgetMs));
  return static_cast<int>(std::clamp(d, 1.0, static_cast<double>(std::max(1, maxDivisor))));
}

PreviewSession::PreviewSession(std::unique_ptr<Renderer> renderer, Encode encode,
                               PreviewOptions options)
    : renderer_(std::move(renderer)), encode_(std::move(encode)), options_(options) {
  thread_ = std::thread([this] { run(); });
}

PreviewSession::~PreviewSession() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    cancel_ = true;
  }
  wake_.notify_all();
  framed_.notify_all();
  thread_.join();
}

uint64_t PreviewSession::show(std::shared_ptr<const CompiledScene> scene) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = std::move(scene);
  pendingInput_ = Clock::now();
  cancel_ = true;  // the generation in flight stops at its next task
  ++generation_;
  wake_.notify_all();
  framed_.notify_all();  // a hand-off of the one in flight ends
  return generation_;
}

bool PreviewSession::waitFrame(uint64_t after, std::chrono::milliseconds timeout,
                               PreviewFrame& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!framed_.wait_for(lock, timeout, [&] { return stop_ || latest_.seq > after; })) return false;
  if (latest_.seq <= after) return false;
  out = latest_;
  if (latest_.seq > taken_) {
    taken_ = latest_.seq;
    framed_.notify_all();
  }
  return true;
}

void PreviewSession::handOff(uint64_t generation) {
  std::unique_lock<std::mutex> lock(mutex_);
  const uint64_t seq = latest_.seq;
  const auto stopped = [&] { return stop_ || generation != generation_; };
  framed_.wait_for(lock, options_.handoff, [&] { return stopped() || taken_ >= seq; });
  framed_.wait_for(lock, options_.handoffDraw, stopped);
}

PreviewFrame PreviewSession::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::shared_ptr<const CompiledScene> PreviewSession::scene() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_ ? pending_ : current_;
}

std::string PreviewSession::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void PreviewSession::run() {
  for (;;) {
    std::shared_ptr<const CompiledScene> scene;
    uint64_t generation = 0;
    Clock::time_point input;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_; });
      if (stop_) return;
      scene = std::move(pending_);
      pending_.reset();
      current_ = scene;
      generation = rendering_ = generation_;
      input = pendingInput_;
      cancel_ = false;  // under the lock: a show() after this cancels this generation
      error_.clear();
    }
    try {
      renderGeneration(generation, scene, input);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (generation == generation_) error_ = e.what();
    }
  }
}

void PreviewSession::renderGeneration(uint64_t generation,
                                      const std::shared_ptr<const CompiledScene>& scene,
                                      Clock::time_point input) {
  const RenderSettings& s = scene->settings;
  // A scene larger than the preview's cap is shown at the cap's size: its own is the final
  // render's business (and its memory check's).
  std::shared_ptr<const CompiledScene> whole = scene;
  const double asked = static_cast<double>(s.width) * s.height;
  if (asked > options_.maxPixels) {
    const int d = static_cast<int>(std::ceil(std::sqrt(asked / options_.maxPixels)));
    whole = std::make_shared<const CompiledScene>(reducedScene(*scene, d, false));
  }
  const RenderSettings& w = whole->settings;
  const double pixels = static_cast<double>(w.width) * w.height;
  const double wholeScale = static_cast<double>(w.width) / s.width;
  RenderControl control;
  control.cancel = &cancel_;
  const int divisor =
      previewDivisor(msPerPixel_, pixels, options_.frameBudgetMs, options_.maxDivisor);
  if (divisor > 1) {
    auto reduced = std::make_shared<const CompiledScene>(reducedScene(*whole, divisor));
    const RenderJob job = wholeImageJob(reduced);
    FilmRegion film = filmFor(job);
    const Clock::time_point start = Clock::now();
    const RenderStats stats = renderer_->render(job, film, control);
    if (stats.cancelled || cancel_) return;
    const double ms = msSince(start);
    const RenderSettings& r = reduced->settings;
    msPerPixel_ = ms / (static_cast<double>(r.width) * r.height);
    publish(generation, scene, film, *reduced, static_cast<double>(r.width) / s.width, 1, s.spp, ms,
            input, false);
    handOff(generation);
    if (cancel_) return;
  }
  const RenderJob job = wholeImageJob(whole);
  FilmRegion film = filmFor(job);
  StillOptions options;
  options.progressive = true;
  const Clock::time_point start = Clock::now();
  options.roundDone = [&](int samples) {
    const double ms = msSince(start);
    if (samples == 1) msPerPixel_ = ms / pixels;
    publish(generation, scene, film, *whole, wholeScale, samples, s.spp, ms, input, false);
  };
  const StillResult result = renderStill(*renderer_, job, film, options, control);
  if (result.cancelled || cancel_) return;
  const double ms = msSince(start);
  if (result.samplesDone <= 1) msPerPixel_ = ms / pixels;
  publish(generation, scene, film, *whole, wholeScale, result.samplesDone, result.samplesDone, ms,
          input, true);
}

void PreviewSession::publish(uint64_t generation, const std::shared_ptr<const CompiledScene>& whole,
                             const FilmRegion& film, const CompiledScene& scene, double scale,
                             int samples, int spp, double renderMs, Clock::time_point input,
                             bool complete) {
  PreviewFrame f;
  f.generation = generation;
  f.width = film.width();
  f.height = film.height();
  f.scale = scale;
  f.samples = samples;
  f.spp = spp;
  f.renderMs = renderMs;
  f.complete = complete;
  const Clock::time_point encodeStart = Clock::now();
  f.image = encode_ ? encode_(film, scene) : std::string();
  f.depth = depthOf(film);
  f.encodeMs = msSince(encodeStart);
  f.scene = whole;
  f.inputMs = msSince(input);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (generation != generation_) return;  // a newer input came while this was encoded
    f.seq = latest_.seq + 1;
    latest_ = std::move(f);
  }
  framed_.notify_all();
}

}  // namespace rm
