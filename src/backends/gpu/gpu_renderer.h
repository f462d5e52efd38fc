// The GPU renderer: the engine's Renderer over a DeviceRuntime (CUDA, or its CPU emulation). It
// plans the job's tasks on the CPU (the decomposition module, with the 2016 RAYMARCHING proposal's
// sampled cost estimates where the strategy uses them), cuts them into warp-sized work items
// (work_item.h), and launches them by one of three strategies:
//   streams     the proposal's design: one launch per sub-domain, the sub-domains dealt round-robin
//               to N streams, each copied back on its stream as soon as it is done;
//   persistent  one launch of as many warps as the device keeps resident, each taking the next
//               item from a global counter until none is left;
//   whole       one launch over the whole region: the baseline.
// Up to two jobs are in flight (submit()): while one renders, the previous one is copied back and
// assembled, and the caller prepares the next.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "backends/gpu/device_runtime.h"
#include "engine/renderer.h"

namespace rm::gpu {

enum class GpuSchedule { Streams, Persistent, Whole };

const char* gpuScheduleName(GpuSchedule s);  // "streams", "persistent", "whole"
std::optional<GpuSchedule> parseGpuSchedule(std::string_view name);

struct GpuOptions {
  GpuSchedule schedule = GpuSchedule::Streams;
  int streams = 8;  // streams: how many streams the sub-domains are dealt to
};

// The decomposition a schedule uses when the job does not say: the proposal's 64 sub-domains
// (uniform 8 x 8) for streams, 16-pixel tiles for persistent, the region for whole.
schedule::DecomposeOptions defaultDecomposition(GpuSchedule s);

// The work items of `tasks`, task by task (the items of one task are consecutive), each task's
// pixels cut by the image-aligned 8 x 4 grid.
std::vector<WorkItem> workItems(const std::vector<schedule::Task>& tasks);

class GpuRenderer final : public Renderer {
 public:
  // name: as --backend takes it ("cuda", or "cuda-emulated" on the CPU emulation).
  GpuRenderer(std::unique_ptr<DeviceRuntime> runtime, const GpuOptions& options, std::string name);
  ~GpuRenderer() override;

  const char* name() const override { return name_.c_str(); }
  // The workers tasks are dealt to: the streams (streams schedule), else the one launch.
  int threads() const override;
  const DeviceInfo& device() const { return runtime_->info(); }
  const GpuOptions& options() const { return options_; }

  // The device's memory: the job's film (and pass film) and assets must fit.
  std::optional<std::string> refuses(const RenderJob& job, const FilmRegion& film) const override;
  RenderStats render(const RenderJob& job, FilmRegion& film,
                     const RenderControl& control = {}) override;
  int maxInFlight() const override { return DeviceRuntime::kBuffers; }
  std::unique_ptr<PendingRender> submit(const RenderJob& job, FilmRegion& film,
                                        const RenderControl& control = {}) override;

 private:
  class Pending;
  std::unique_ptr<DeviceRuntime> runtime_;
  GpuOptions options_;
  std::string name_;
  int nextBuffer_ = 0;
  bool busy_[DeviceRuntime::kBuffers] = {};
};

}  // namespace rm::gpu
