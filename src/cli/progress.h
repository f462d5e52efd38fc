// Progress of a render on stderr: a bar with elapsed time and ETA for people (on a terminal), or
// JSON lines for render farms and GUIs; at most about ten updates a second, and a final one.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace rm::cli {

enum class ProgressMode { Auto, Bar, Json, None };

class Progress {
 public:
  // pixels, samples: of the whole render (for rates and counts).
  Progress(ProgressMode mode, int64_t pixels, int64_t samples);
  void update(double fraction);
  // In a sequence: the frame being rendered, the index-th (from 1) of count; shown with the bar
  // and as "frame" in JSON lines.
  void setFrame(int frame, int index, int count);
  void finish();  // the final update (when any was shown) and the bar's newline

 private:
  void draw(double fraction);
  ProgressMode mode_;
  int64_t pixels_, samples_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  double lastFraction_ = -1.0;
  int frame_ = -1, index_ = 0, count_ = 0;
};

}  // namespace rm::cli
