// The few operations the GPU renderer (gpu_renderer.h) needs from a device, as a small interface:
// the CUDA implementation (src/backends/cuda) is a thin layer of CUDA calls, and the CPU emulation
// (host_runtime.h) runs the same work items on threads, so that everything above it (sub-domains,
// streams, launch strategies, double buffering, timing, film assembly) is tested on machines
// without a GPU.
//
// Work is enqueued on streams, in order per stream, as in CUDA; a job owns one of two buffer
// slots (scene, device film, host staging, work items, per-task counters and times), so that one
// job can render while the previous one is still being copied back and assembled.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "backends/gpu/work_item.h"
#include "engine/assets.h"
#include "engine/job.h"
#include "render/counters.h"
#include "schedule/decomposition.h"

namespace rm::gpu {

// A device error, with a message saying what was being done (e.g. "CUDA error in cudaMalloc
// (the device film, 530 MB): out of memory").
class GpuError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DeviceInfo {
  std::string name;  // e.g. "NVIDIA H100 80GB HBM3", or "CPU emulation (2 threads)"
  int index = 0;     // device number
  int computeMajor = 0, computeMinor = 0;
  int multiprocessors = 0;                    // SMs (emulation: threads)
  uint64_t memoryBytes = 0;                   // global memory
  int driverVersion = 0, runtimeVersion = 0;  // CUDA's encoding: 1000 * major + 10 * minor
  bool emulated = false;
};

// What the device measured for one task of a job: seconds from the job's start on the device,
// and the kernel's counters for its work items.
struct TaskTiming {
  double start = 0.0, end = 0.0;
  bool timed = false;  // false: the task ran inside a launch that was timed as a whole
  RayCounters counters{};
};

struct JobResult {
  double deviceSeconds = 0.0;  // from the job's start to its last operation, on the device clock
  std::vector<TaskTiming> tasks;
};

class DeviceRuntime {
 public:
  static constexpr int kBuffers = 2;

  virtual ~DeviceRuntime() = default;
  virtual const DeviceInfo& info() const = 0;

  // Starts a job in buffer slot `buffer`: the scene goes to the device (constant memory), bound
  // to the device's copies of its assets (uploaded when the slot does not hold them yet), the
  // device film and the host staging hold `region` (with `passes`, a pass film beside each),
  // `items` go to the device, and `tasks` counter and timing slots are cleared. The slot's
  // previous job must be finished. `streams`: how many streams the job's launches use (at least
  // 1); all of them start after this call's uploads.
  virtual void beginJob(int buffer, const CompiledScene& scene, const SceneAssets& assets,
                        bool passes, const schedule::Rect& region,
                        const std::vector<WorkItem>& items, int tasks, int streams) = 0;
  // Enqueues on `stream` one warp per item of [first, first + count) for samples [begin, end),
  // writing their pixels to the device film. timedTask >= 0: device times bracket the launch and
  // are that task's (events, in CUDA).
  virtual void launchItems(int buffer, int stream, int first, int count, SampleRange samples,
                           int timedTask) = 0;
  // Enqueues on `stream` a persistent launch: as many warps as the device keeps resident, each
  // taking the next item from a shared counter until none is left; each task's time is from its
  // first item's start to its last item's end on the device clock.
  virtual void launchPersistent(int buffer, int stream, SampleRange samples) = 0;
  // Enqueues on `stream` the copy of `rect`'s pixels from the device film to the host staging.
  virtual void copyBack(int buffer, int stream, const schedule::Rect& rect) = 0;
  // Whether all of the job's work is done (without waiting), and the fraction of its items done.
  virtual bool jobDone(int buffer) = 0;
  virtual double jobProgress(int buffer) = 0;
  // Waits for all of the job's work; returns the device's times and counters. Throws GpuError
  // for any error of the job's operations; the slot is free again either way.
  virtual JobResult finishJob(int buffer) = 0;
  // The slot's host staging film: the region's pixels, row-major, valid where copied back.
  virtual const FilmPixel* staging(int buffer) const = 0;
  // Its pass film, laid out the same (null when the job keeps no passes).
  virtual const PassPixel* passStaging(int buffer) const = 0;
  // Stops a job early: launches not yet begun skip their items (the film is then incomplete).
  virtual void cancelJob(int buffer) = 0;
};

}  // namespace rm::gpu
