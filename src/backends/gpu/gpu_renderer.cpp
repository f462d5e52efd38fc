#include "backends/gpu/gpu_renderer.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "engine/tasks.h"
#include "schedule/parallel_for.h"

namespace rm::gpu {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr struct {
  GpuSchedule schedule;
  const char* name;
} kSchedules[] = {
    {GpuSchedule::Streams, "streams"},
    {GpuSchedule::Persistent, "persistent"},
    {GpuSchedule::Whole, "whole"},
};

// A row segment of a task, for assembling the film in parallel.
struct Segment {
  int x0, x1, y;
};

}  // namespace

const char* gpuScheduleName(GpuSchedule s) {
  for (const auto& e : kSchedules)
    if (e.schedule == s) return e.name;
  return "unknown";
}

std::optional<GpuSchedule> parseGpuSchedule(std::string_view name) {
  for (const auto& e : kSchedules)
    if (name == e.name) return e.schedule;
  return std::nullopt;
}

schedule::DecomposeOptions defaultDecomposition(GpuSchedule s) {
  schedule::DecomposeOptions d;
  d.strategy =
      s == GpuSchedule::Streams ? schedule::Strategy::Uniform : schedule::Strategy::Dynamic;
  d.uniformGrid = 8;
  d.tileSize = 16;
  return d;
}

std::vector<WorkItem> workItems(const std::vector<schedule::Task>& tasks) {
  std::vector<WorkItem> items;
  int64_t cells = 0;
  for (const schedule::Task& t : tasks)
    cells += static_cast<int64_t>((t.rect.x1 - 1) / kItemWidth - t.rect.x0 / kItemWidth + 1) *
             ((t.rect.y1 - 1) / kItemHeight - t.rect.y0 / kItemHeight + 1);
  items.reserve(static_cast<size_t>(cells));
  for (size_t i = 0; i < tasks.size(); ++i) {
    const schedule::Rect& r = tasks[i].rect;
    if (r.width() <= 0 || r.height() <= 0) continue;
    for (int cy = r.y0 / kItemHeight * kItemHeight; cy < r.y1; cy += kItemHeight)
      for (int cx = r.x0 / kItemWidth * kItemWidth; cx < r.x1; cx += kItemWidth)
        items.push_back({std::max(cx, r.x0), std::max(cy, r.y0), std::min(cx + kItemWidth, r.x1),
                         std::min(cy + kItemHeight, r.y1), static_cast<int32_t>(i)});
  }
  return items;
}

class GpuRenderer::Pending final : public PendingRender {
 public:
  // started: false for a job cancelled before it reached the device.
  Pending(GpuRenderer& owner, int buffer, FilmRegion& film, const RenderControl& control,
          std::vector<schedule::Task> tasks, const schedule::Rect& region, RenderStats stats,
          Clock::time_point start, bool started)
      : started_(started),
        region_(region),
        owner_(owner),
        buffer_(buffer),
        film_(film),
        control_(control),
        tasks_(std::move(tasks)),
        stats_(std::move(stats)),
        start_(start) {}

  ~Pending() override {
    if (!waited_) try {
        wait();
      } catch (...) {
        // Nothing to report to: the caller dropped the render.
      }
  }

  RenderStats wait() override {
    if (waited_) throw std::logic_error("GPU render: wait() called twice");
    waited_ = true;
    if (!started_) {
      stats_.seconds = since(start_);
      return std::move(stats_);
    }
    DeviceRuntime& rt = *owner_.runtime_;
    JobResult result;
    try {
      // Poll, so that a cancel reaches the device and progress reaches the caller.
      auto lastProgress = Clock::now();
      while (!rt.jobDone(buffer_)) {
        if (!stats_.cancelled && control_.cancel && control_.cancel->load()) {
          rt.cancelJob(buffer_);
          stats_.cancelled = true;
        }
        if (control_.progress && since(lastProgress) > 0.1) {
          control_.progress(rt.jobProgress(buffer_));
          lastProgress = Clock::now();
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      result = rt.finishJob(buffer_);
    } catch (...) {
      owner_.busy_[buffer_] = false;
      throw;
    }
    if (control_.cancel && control_.cancel->load()) stats_.cancelled = true;
    if (!stats_.cancelled) assemble();
    owner_.busy_[buffer_] = false;

    double first = std::numeric_limits<double>::infinity(), last = 0.0;
    for (size_t i = 0; i < tasks_.size(); ++i) {
      const TaskTiming& t = result.tasks[i];
      TaskRecord& rec = stats_.tasks[i];
      rec.start = t.start;
      rec.end = t.end;
      rec.evaluations = t.counters.evaluations();
      rec.done = !stats_.cancelled;
      stats_.counters.add(t.counters);
      if (t.timed) {
        first = std::min(first, t.start);
        last = std::max(last, t.end);
      }
    }
    stats_.deviceSeconds = result.deviceSeconds;
    stats_.kernelSeconds = last > first ? last - first : 0.0;
    stats_.seconds = since(start_);
    if (control_.progress && !stats_.cancelled) control_.progress(1.0);
    return std::move(stats_);
  }

 private:
  // Adds the staged pixels of every task to the film, rows in parallel.
  void assemble() {
    std::vector<Segment> rows;
    for (const schedule::Task& t : tasks_)
      for (int y = t.rect.y0; y < t.rect.y1; ++y) rows.push_back({t.rect.x0, t.rect.x1, y});
    const FilmPixel* staged = owner_.runtime_->staging(buffer_);
    const PassPixel* stagedPasses = owner_.runtime_->passStaging(buffer_);
    const schedule::Rect& region = region_;  // the staging's layout (the film may be larger)
    constexpr int64_t kRowsPerItem = 16;
    const int64_t n = static_cast<int64_t>(rows.size());
    schedule::parallelFor((n + kRowsPerItem - 1) / kRowsPerItem, 0, [&](int64_t chunk) {
      for (int64_t i = chunk * kRowsPerItem; i < std::min(n, (chunk + 1) * kRowsPerItem); ++i) {
        const Segment& s = rows[static_cast<size_t>(i)];
        for (int x = s.x0; x < s.x1; ++x) {
          const size_t at = filmIndex(x, s.y, region.x0, region.y0, region.width());
          mergePixel(film_.at(x, s.y), staged[at]);
          if (stagedPasses) mergePasses(film_.passAt(x, s.y), stagedPasses[at]);
        }
      }
    });
  }

  bool started_;
  schedule::Rect region_;  // the job's region: how the device film and the staging are laid out
  GpuRenderer& owner_;
  int buffer_;
  FilmRegion& film_;
  const RenderControl control_;  // a copy: submit() may be given a temporary
  std::vector<schedule::Task> tasks_;
  RenderStats stats_;
  Clock::time_point start_;
  bool waited_ = false;
};

GpuRenderer::GpuRenderer(std::unique_ptr<DeviceRuntime> runtime, const GpuOptions& options,
                         std::string name)
    : runtime_(std::move(runtime)), options_(options), name_(std::move(name)) {
  if (!runtime_) throw std::invalid_argument("GPU renderer: no device");
  if (options_.streams < 1) throw std::invalid_argument("GPU renderer: at least one stream");
}

GpuRenderer::~GpuRenderer() = default;

int GpuRenderer::threads() const {
  return options_.schedule == GpuSchedule::Streams ? options_.streams : 1;
}

std::optional<std::string> GpuRenderer::refuses(const RenderJob& job,
                                                const FilmRegion& film) const {
  const uint64_t memory = runtime_->info().memoryBytes;
  if (memory == 0) return std::nullopt;  // not known (the emulation)
  const SceneAssets assets = sceneAssets(*job.scene);
  const uint64_t pixels = static_cast<uint64_t>(jobRegion(job).area());
  const uint64_t need =
      pixels * (sizeof(FilmPixel) + (film.hasPasses() ? sizeof(PassPixel) : 0)) +
      (assets.environment ? assets.environment->values.size() * sizeof(float) : 0);
  if (need <= memory) return std::nullopt;
  return "this render needs " + std::to_string(need >> 20) + " MiB of device memory, and " +
         runtime_->info().name + " has " + std::to_string(memory >> 20) +
         " MiB; render a smaller image or region, or on the CPU";
}

RenderStats GpuRenderer::render(const RenderJob& job, FilmRegion& film,
                                const RenderControl& control) {
  return submit(job, film, control)->wait();
}

std::unique_ptr<PendingRender> GpuRenderer::submit(const RenderJob& job, FilmRegion& film,
                                                   const RenderControl& control) {
  checkJob(*this, job, film);
  const SceneAssets assets = sceneAssets(*job.scene);
  int buffer = -1;
  for (int i = 0; i < DeviceRuntime::kBuffers && buffer < 0; ++i) {
    const int b = (nextBuffer_ + i) % DeviceRuntime::kBuffers;
    if (!busy_[b]) buffer = b;
  }
  if (buffer < 0)
    throw std::logic_error("GPU renderer: more than " + std::to_string(maxInFlight()) +
                           " jobs submitted and not waited for");
  nextBuffer_ = (buffer + 1) % DeviceRuntime::kBuffers;

  const schedule::Rect region = jobRegion(job);
  const SampleRange samples = jobSamples(job);
  RenderStats stats;
  stats.backend = name_;
  stats.device = runtime_->info().name;
  stats.laneWidth = kItemLanes;
  stats.threads = threads();
  stats.workerKind = options_.schedule == GpuSchedule::Streams ? "GPU streams" : "GPU launch";

  // The tasks, planned on the CPU.
  const Clock::time_point t0 = Clock::now();
  std::vector<schedule::Task> tasks;
  if (!job.tasks.empty()) {
    tasks = job.tasks;
  } else if (options_.schedule == GpuSchedule::Whole) {
    tasks = {{region, 0.0}};
  } else {
    tasks = planTasks(job, schedule::hardwareThreads());
  }
  stats.decomposeSeconds = job.tasks.empty() ? since(t0) : 0.0;
  const int n = static_cast<int>(tasks.size());
  stats.tasks.resize(tasks.size());
  for (int i = 0; i < n; ++i) {
    stats.tasks[i].rect = tasks[i].rect;
    stats.tasks[i].estimate = tasks[i].estimate;
    stats.tasks[i].worker = options_.schedule == GpuSchedule::Streams ? i % options_.streams : 0;
  }
  const Clock::time_point start = Clock::now();
  if (control.cancel && control.cancel->load()) {
    stats.cancelled = true;
    return std::make_unique<Pending>(*this, buffer, film, control, std::vector<schedule::Task>{},
                                     region, std::move(stats), start, false);
  }

  // The items of one task are consecutive: where each task's start.
  const std::vector<WorkItem> items = workItems(tasks);
  std::vector<int> firstItem(static_cast<size_t>(n) + 1, static_cast<int>(items.size()));
  for (int i = static_cast<int>(items.size()) - 1; i >= 0; --i) firstItem[items[i].task] = i;
  for (int t = n - 1; t >= 0; --t) firstItem[t] = std::min(firstItem[t], firstItem[t + 1]);

  // The pixels the tasks cover: what comes back in one copy (a hybrid batch covers part of the
  // region only).
  schedule::Rect covered = tasks.empty() ? schedule::Rect{0, 0, 0, 0} : tasks[0].rect;
  for (const schedule::Task& t : tasks)
    covered = {std::min(covered.x0, t.rect.x0), std::min(covered.y0, t.rect.y0),
               std::max(covered.x1, t.rect.x1), std::max(covered.y1, t.rect.y1)};

  DeviceRuntime& rt = *runtime_;
  const int streams =
      options_.schedule == GpuSchedule::Streams ? std::max(1, std::min(options_.streams, n)) : 1;
  rt.beginJob(buffer, *job.scene, assets, film.hasPasses(), region, items, n, streams);
  busy_[buffer] = true;
  auto pending = std::make_unique<Pending>(*this, buffer, film, control, tasks, region,
                                           std::move(stats), start, true);
  switch (options_.schedule) {
    case GpuSchedule::Streams:
      for (int t = 0; t < n; ++t) {
        const int stream = t % streams;
        rt.launchItems(buffer, stream, firstItem[t], firstItem[t + 1] - firstItem[t], samples, t);
        rt.copyBack(buffer, stream, tasks[t].rect);
      }
      break;
    case GpuSchedule::Persistent:
      // One copy of what the tasks cover (thousands of small copies would cost more).
      rt.launchPersistent(buffer, 0, samples);
      rt.copyBack(buffer, 0, covered);
      break;
    case GpuSchedule::Whole:
      rt.launchItems(buffer, 0, 0, static_cast<int>(items.size()), samples, n == 1 ? 0 : -1);
      rt.copyBack(buffer, 0, covered);
      break;
  }
  return pending;
}

}  // namespace rm::gpu
