#include "backends/cpu/cpu_renderer.h"

#include <omp.h>

#include <atomic>
#include <chrono>

#include "backends/cpu/packet_tracer.h"
#include "engine/tasks.h"
#include "render/pixel.h"

namespace rm {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The scalar path for one rectangle: the per-pixel pipeline call, with each image-aligned block's
// pre-pass distance computed once.
void renderRectScalar(const CompiledScene& scene, const schedule::Rect& r, SampleRange samples,
                      FilmRegion& film, RayCounters& c, std::vector<float>& starts) {
  const ConeBlocks blocks(r.x0, r.y0, r.x1, r.y1);
  starts.resize(static_cast<size_t>(blocks.count()));
  for (int b = 0; b < blocks.count(); ++b)
    starts[b] = blockStart(scene, blocks.pixelX(b), blocks.pixelY(b), c.primaryEvals);
  const bool passes = scene.settings.passes && film.hasPasses();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      renderPixelFrom(scene, x, y, samples.begin, samples.end, starts[blocks.of(x, y)],
                      film.at(x, y), c, passes ? &film.passAt(x, y) : nullptr);
}

}  // namespace

const char* cpuSimdName() { return PackArch::name(); }
int cpuPacketLanes() { return kPacketLanes; }

CpuRenderer::CpuRenderer(CpuMode mode, int threads)
    : mode_(mode), threads_(threads > 0 ? threads : omp_get_max_threads()) {}

RenderStats CpuRenderer::render(const RenderJob& job, FilmRegion& film,
                                const RenderControl& control) {
  checkJob(*this, job, film);
  const CompiledScene& scene = *job.scene;
  const SampleRange samples = jobSamples(job);
  RenderStats stats;
  stats.backend = name();
  stats.threads = threads_;
  stats.laneWidth = mode_ == CpuMode::Packet ? kPacketLanes : 1;

  const auto t0 = Clock::now();
  const std::vector<schedule::Task> tasks = planTasks(job, threads_);
  stats.decomposeSeconds = job.tasks.empty() ? since(t0) : 0.0;

  const int n = static_cast<int>(tasks.size());
  stats.tasks.resize(tasks.size());
  for (int i = 0; i < n; ++i)
    stats.tasks[i].rect = tasks[i].rect, stats.tasks[i].estimate = tasks[i].estimate;
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stopped{false};
  const auto start = Clock::now();
#pragma omp parallel num_threads(threads_)
  {
    RayCounters local{};
    PacketWorkspace workspace;
    std::vector<float> starts;
    const int worker = omp_get_thread_num();
    for (;;) {
      if (control.cancel && control.cancel->load(std::memory_order_relaxed)) {
        stopped = true;
        break;
      }
      // List scheduling: the next task in order, whoever is free.
      const int i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n) break;
      const schedule::Rect& r = tasks[i].rect;
      TaskRecord& rec = stats.tasks[i];
      rec.worker = worker;
      rec.start = since(start);
      const uint64_t before = local.evaluations();
      if (mode_ == CpuMode::Packet) {
        renderTilePackets(scene, r, samples, film, local, workspace);
      } else {
        renderRectScalar(scene, r, samples, film, local, starts);
      }
      rec.end = since(start);
      rec.evaluations = local.evaluations() - before;
      rec.done = true;
      const int finished = done.fetch_add(1, std::memory_order_relaxed) + 1;
      if (control.progress && worker == 0) control.progress(static_cast<double>(finished) / n);
    }
#pragma omp critical
    stats.counters.add(local);
  }
  stats.seconds = since(start);
  stats.cancelled = stopped;
  if (control.progress && !stats.cancelled) control.progress(1.0);
  return stats;
}

}  // namespace rm
