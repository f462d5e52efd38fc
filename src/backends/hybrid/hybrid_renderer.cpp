#include "backends/hybrid/hybrid_renderer.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include "engine/tasks.h"

namespace rm {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The GPU's first batch, before its rate is known: this fraction of the frame's estimate.
constexpr double kFirstGpuBatch = 0.05;
// Before both rates are known, the GPU's assumed share of the work (the 2016 RAYMARCHING proposal
// measured its GPU at about 10 times its CPU).
constexpr double kAssumedGpuShare = 0.9;
// CPU batches: this many tasks per CPU thread.
constexpr int kCpuTasksPerThread = 4;

double blend(double old, double measured) { return old > 0.0 ? 0.5 * (old + measured) : measured; }

}  // namespace

HybridRenderer::HybridRenderer(std::unique_ptr<Renderer> cpu, std::unique_ptr<Renderer> gpu)
    : cpu_(std::move(cpu)), gpu_(std::move(gpu)) {
  if (!cpu_ || !gpu_)
    throw std::invalid_argument("hybrid renderer: needs a CPU and a GPU renderer");
}

std::optional<std::string> HybridRenderer::refuses(const RenderJob& job,
                                                   const FilmRegion& film) const {
  if (std::optional<std::string> why = cpu_->refuses(job, film)) return why;
  return gpu_->refuses(job, film);
}

RenderStats HybridRenderer::render(const RenderJob& job, FilmRegion& film,
                                   const RenderControl& control) {
  checkJob(*this, job, film);
  RenderStats stats;
  stats.backend = name();
  stats.threads = threads();
  stats.workerKind = "workers (CPU threads and the GPU)";
  const int cpuThreads = cpu_->threads();

  const Clock::time_point t0 = Clock::now();
  const std::vector<schedule::Task> tasks = planTasks(job, cpuThreads);
  stats.decomposeSeconds = job.tasks.empty() ? since(t0) : 0.0;
  const int n = static_cast<int>(tasks.size());
  stats.tasks.resize(tasks.size());
  for (int i = 0; i < n; ++i)
    stats.tasks[i].rect = tasks[i].rect, stats.tasks[i].estimate = tasks[i].estimate;

  // The queue: largest estimate first (the area where a strategy gives no estimates).
  const bool estimated =
      std::any_of(tasks.begin(), tasks.end(), [](const auto& t) { return t.estimate > 0.0; });
  std::vector<double> cost(tasks.size());
  for (int i = 0; i < n; ++i)
    cost[i] = estimated ? tasks[i].estimate : static_cast<double>(tasks[i].rect.area());
  std::vector<int> order(tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost[a] > cost[b]; });
  std::vector<double> prefix(tasks.size() + 1, 0.0);
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + cost[order[i]];

  std::mutex mutex;  // the queue, the statistics and progress
  int front = 0, back = n, finished = 0;
  bool stop = false;
  std::exception_ptr error;
  const Clock::time_point start = Clock::now();

  // Renders one batch (positions in `order`) on one side and books its results.
  auto renderBatch = [&](Renderer& r, const std::vector<int>& batch, int gpuWorker, double& rate) {
    RenderJob sub = job;
    sub.tasks.clear();
    double batchCost = 0.0;
    for (int i : batch) {
      sub.tasks.push_back(tasks[i]);
      batchCost += cost[i];
    }
    RenderControl c;
    c.cancel = control.cancel;
    const double batchStart = since(start);
    const RenderStats s = r.render(sub, film, c);
    std::lock_guard lock(mutex);
    if (s.seconds > 0.0) rate = blend(rate, batchCost / s.seconds);
    for (size_t k = 0; k < batch.size(); ++k) {
      TaskRecord rec = s.tasks[k];
      rec.start += batchStart;
      rec.end += batchStart;
      if (gpuWorker >= 0) rec.worker = gpuWorker;
      stats.tasks[batch[k]] = rec;
      finished += rec.done;
    }
    stats.counters.add(s.counters);
    if (stats.device.empty()) stats.device = s.device;
    stats.deviceSeconds += s.deviceSeconds;
    stats.kernelSeconds += s.kernelSeconds;
    if (s.cancelled) stop = true;
    if (control.progress && n > 0) control.progress(static_cast<double>(finished) / n);
  };

  double gpuRate = gpuRate_, cpuRate = cpuRate_;
  // The GPU's next batch from the front of the queue (under the lock).
  auto gpuBatch = [&](bool first) {
    std::vector<int> batch;
    const double share =
        gpuRate > 0.0 && cpuRate > 0.0 ? gpuRate / (gpuRate + cpuRate) : kAssumedGpuShare;
    const double target =
        first ? kFirstGpuBatch * prefix[n] : 0.5 * share * (prefix[back] - prefix[front]);
    double sum = 0.0;
    while (front < back && (batch.empty() || sum < target)) {
      sum += cost[order[front]];
      batch.push_back(order[front++]);
    }
    return batch;
  };
  // The GPU's first batch is taken before the CPU starts, so that the biggest tasks are the
  // GPU's however late its thread gets going.
  std::vector<int> firstBatch = gpuBatch(gpuRate <= 0.0);
  std::thread gpuSide([&] {
    try {
      for (std::vector<int> batch = std::move(firstBatch); !batch.empty();) {
        renderBatch(*gpu_, batch, cpuThreads, gpuRate);
        std::lock_guard lock(mutex);
        batch = stop ? std::vector<int>{} : gpuBatch(false);
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      error = std::current_exception();
      stop = true;
    }
  });
  try {
    for (;;) {
      std::vector<int> batch;
      {
        std::lock_guard lock(mutex);
        if (front >= back || stop) break;
        for (int k = 0; k < cpuThreads * kCpuTasksPerThread && front < back; ++k)
          batch.push_back(order[--back]);
      }
      renderBatch(*cpu_, batch, -1, cpuRate);
    }
  } catch (...) {
    std::lock_guard lock(mutex);
    if (!error) error = std::current_exception();
    stop = true;
  }
  gpuSide.join();
  if (error) std::rethrow_exception(error);
  gpuRate_ = gpuRate;
  cpuRate_ = cpuRate;
  stats.seconds = since(start);
  stats.cancelled = finished < n;
  if (control.progress && !stats.cancelled) control.progress(1.0);
  return stats;
}

}  // namespace rm
