#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace rm::cli {

Progress::Progress(ProgressMode mode, int64_t pixels, int64_t samples, bool stdoutTaken)
    : mode_(mode),
      plainOut_(stdoutTaken ? stderr : stdout),
      pixels_(pixels),
      samples_(samples),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (mode_ == ProgressMode::Auto) mode_ = ::isatty(2) ? ProgressMode::Bar : ProgressMode::None;
}

void Progress::update(double fraction) {
  if (mode_ == ProgressMode::None) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (mode_ != ProgressMode::Plain && drawn_ && now - last_ < std::chrono::milliseconds(100) &&
      fraction < 1.0)
    return;
  last_ = now;
  draw(fraction);
}

void Progress::setFrame(int frame, int index, int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  frame_ = frame;
  index_ = index;
  count_ = count;
}

void Progress::draw(double fraction) {
  if (mode_ == ProgressMode::Plain) {
    // Whole percentages, rounded down: 100 only when the render is done.
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
    if (percent <= percent_) return;
    percent_ = percent;
    lastFraction_ = fraction;
    std::fprintf(plainOut_, "Progress: %d%%\n", percent);
    std::fflush(plainOut_);
    drawn_ = true;
    return;
  }
  if (fraction == lastFraction_) return;
  lastFraction_ = fraction;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  if (mode_ == ProgressMode::Json) {
    const double rate = elapsed > 0.0 ? fraction * static_cast<double>(pixels_) / elapsed : 0.0;
    char frame[64] = "";
    if (frame_ >= 0)
      std::snprintf(frame, sizeof frame, ", \"frame\": %d, \"frames_done\": %d, \"frames\": %d",
                    frame_, index_ - 1, count_);
    std::fprintf(stderr,
                 "{\"fraction\": %.4f, \"elapsed\": %.3f, \"eta\": %.3f, \"pixels_per_second\": "
                 "%.1f, \"samples\": %lld%s}\n",
                 fraction, elapsed, eta < 0.0 ? 0.0 : eta, rate,
                 static_cast<long long>(fraction * static_cast<double>(samples_) + 0.5), frame);
  } else {
    constexpr int kWidth = 32;
    char bar[kWidth + 1];
    const int filled = static_cast<int>(fraction * kWidth);
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    if (frame_ >= 0) std::fprintf(stderr, "\rframe %d (%d/%d) ", frame_, index_, count_);
    if (fraction > 0.0 && fraction < 1.0) {
      std::fprintf(stderr, "%s[%s] %5.1f%%  %6.1fs elapsed  ETA %6.1fs ", frame_ >= 0 ? "" : "\r",
                   bar, fraction * 100.0, elapsed, eta);
    } else {
      std::fprintf(stderr, "%s[%s] %5.1f%%  %6.1fs elapsed              ", frame_ >= 0 ? "" : "\r",
                   bar, fraction * 100.0, elapsed);
    }
  }
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (mode_ == ProgressMode::None) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (lastFraction_ < 1.0) draw(1.0);
  if (mode_ == ProgressMode::Bar && drawn_) std::fputc('\n', stderr);
}

}  // namespace rm::cli
