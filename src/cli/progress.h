// Progress of a render: on stderr a bar with elapsed time and ETA for people (on a terminal), or
// JSON lines for render farms and GUIs, at most about ten updates a second, and a final one; or
// plain "Progress: N%" lines for render farm managers that read a job's output (Deadline, ...),
// one each time the whole percentage grows, on stdout (on stderr when stdout carries data).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace rm::cli {

enum class ProgressMode { Auto, Bar, Json, Plain, None };

class Progress {
 public:
  // pixels, samples: of the whole render (for rates and counts). stdoutTaken: standard output
  // carries the image or the statistics, so plain lines go to stderr.
  Progress(ProgressMode mode, int64_t pixels, int64_t samples, bool stdoutTaken = false);
  void update(double fraction);
  // In a sequence: the frame being rendered, the index-th (from 1) of count; shown with the bar
  // and as "frame" in JSON lines.
  void setFrame(int frame, int index, int count);
  void finish();  // the final update (when any was shown) and the bar's newline

 private:
  void draw(double fraction);
  ProgressMode mode_;
  std::FILE* plainOut_;
  int percent_ = 0;   // the last plain line's
  std::mutex mutex_;  // renderers may report from several threads
  int64_t pixels_, samples_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  double lastFraction_ = -1.0;
  int frame_ = -1, index_ = 0, count_ = 0;
};

}  // namespace rm::cli
