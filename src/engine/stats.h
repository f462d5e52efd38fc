// What a renderer reports about a job, whatever the backend: times, the kernel's counters, and one
// record per task (where, the estimate, who ran it and when), for the load-balancing study.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/counters.h"
#include "schedule/decomposition.h"

namespace rm {

struct TaskRecord {
  schedule::Rect rect;
  double estimate = 0.0;
  int worker = 0;
  double start = 0.0, end = 0.0;  // seconds from the start of rendering
  uint64_t evaluations = 0;
  bool done = false;  // false: skipped after a cancel
};

// What adaptive sampling (render.adaptive, engine/adaptive.h) spent on a still; rounds 0: it did
// not run.
struct AdaptiveSummary {
  int rounds = 0;            // sample rounds (the first samples of every pixel count as one)
  double meanSamples = 0.0;  // samples per pixel, over the image
  int fewest = 0, most = 0;  // samples of a pixel
  float noise = 0.0f;        // the target
};

struct RenderStats {
  std::string backend;                 // the renderer's name
  int laneWidth = 1;                   // lanes per group of the packet renderers; 1: scalar
  int threads = 1;                     // workers
  std::string workerKind = "threads";  // what the workers are: threads, GPU streams, ...
  double seconds = 0.0;                // rendering, after the decomposition
  double decomposeSeconds = 0.0;  // estimating and splitting (0 when the job brought its tasks)
  // GPU backends: the device's name, the job's time on the device clock (uploads, kernels and
  // copies back) and its kernels' (first launch's start to last one's end); 0 elsewhere.
  std::string device;
  double deviceSeconds = 0.0;
  double kernelSeconds = 0.0;
  RayCounters counters{};
  std::vector<TaskRecord> tasks;  // in the job's task order
  bool cancelled = false;
  AdaptiveSummary adaptive;  // the still session's, over all its rounds

  // Active lanes over lanes offered; 1 for the scalar renderers.
  double laneUtilization() const {
    return counters.laneSlots ? static_cast<double>(counters.evaluations()) /
                                    static_cast<double>(counters.laneSlots)
                              : 1.0;
  }
};

// The finished tasks with their measured times as estimates: what
// schedule::estimatorFromMeasured() needs to split the next frame by this one's costs.
std::vector<schedule::Task> measuredTasks(const RenderStats& stats);

}  // namespace rm
