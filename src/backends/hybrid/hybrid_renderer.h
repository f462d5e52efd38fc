// CPU threads and a GPU on one frame: the job's tasks, largest estimate first, form one queue that
// the GPU takes from the front (big tasks, in batches so that a launch fills the device) and the
// CPU threads from the back (small ones). Batch sizes follow the measured rates of both sides
// (estimate units per second, kept from one render to the next): the GPU takes half of its
// share of what is left, so the two meet near the same moment. Both render with the shared
// pipeline, so the picture is the one either would draw alone.
#pragma once

#include <memory>
#include <mutex>

#include "engine/renderer.h"

namespace rm {

class HybridRenderer final : public Renderer {
 public:
  HybridRenderer(std::unique_ptr<Renderer> cpu, std::unique_ptr<Renderer> gpu);
  const char* name() const override { return "hybrid"; }
  // The CPU's threads and the GPU (the last worker in task records).
  int threads() const override { return cpu_->threads() + 1; }
  // Both sides' limits.
  std::optional<std::string> refuses(const RenderJob& job, const FilmRegion& film) const override;
  RenderStats render(const RenderJob& job, FilmRegion& film,
                     const RenderControl& control = {}) override;

  // Measured rates so far (estimate units per second; 0 before the first render).
  double cpuRate() const { return cpuRate_; }
  double gpuRate() const { return gpuRate_; }

 private:
  std::unique_ptr<Renderer> cpu_, gpu_;
  double cpuRate_ = 0.0, gpuRate_ = 0.0;
};

}  // namespace rm
