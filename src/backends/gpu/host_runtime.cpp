#include "backends/gpu/host_runtime.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#include "schedule/parallel_for.h"

namespace rm::gpu {
namespace {

using Clock = std::chrono::steady_clock;

struct Slot {
  bool active = false;
  std::unique_ptr<CompiledScene> scene = std::make_unique<CompiledScene>();
  schedule::Rect region{0, 0, 0, 0};
  std::vector<FilmPixel> film, staging;
  std::vector<PassPixel> passFilm, passStaging;  // empty: the job keeps no passes
  // The slot's "device" copy of the environment map's texels, and whose they are.
  std::vector<float> mapTexels;
  uint64_t mapId = 0;
  std::vector<WorkItem> items;
  std::vector<TaskTiming> tasks;
  std::mutex tasksMutex;  // tasks, from the launch threads
  Clock::time_point start{};
  double lastEnd = 0.0;
  std::atomic<int64_t> itemsDone{0};
  std::atomic<bool> cancel{false};
  int pending = 0;  // operations queued and not yet run (under HostRuntime::mutex_)
  std::exception_ptr error;

  double since(Clock::time_point t) const {
    return std::chrono::duration<double>(t - start).count();
  }
};

struct Op {
  int buffer;
  const char* name;
  std::function<void(Slot&)> run;
};

class HostRuntime final : public DeviceRuntime {
 public:
  explicit HostRuntime(const HostRuntimeOptions& o) : options_(o) {
    threads_ = o.threads > 0 ? o.threads : schedule::hardwareThreads();
    info_.name = "CPU emulation of a CUDA device (" + std::to_string(threads_) + " threads)";
    info_.multiprocessors = threads_;
    info_.emulated = true;
    device_ = std::thread([this] { loop(); });
  }

  ~HostRuntime() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    queued_.notify_all();
    device_.join();
  }

  const DeviceInfo& info() const override { return info_; }

  void beginJob(int buffer, const CompiledScene& scene, const SceneAssets& assets, bool passes,
                const schedule::Rect& region, const std::vector<WorkItem>& items, int tasks,
                int streams) override {
    Slot& s = slot(buffer);
    {
      std::lock_guard lock(mutex_);
      if (s.active)
        throw std::logic_error("emulated device: buffer " + std::to_string(buffer) +
                               " still holds an unfinished job");
    }
    if (streams < 1) throw std::invalid_argument("emulated device: a job needs a stream");
    if (options_.failAt == "beginJob")
      throw GpuError("emulated device: allocating the device film failed (as asked)");
    // The uploads: what the caller passed is copied before the call returns, as CUDA's copies
    // from pageable memory are.
    *s.scene = scene;
    // The map goes to the slot's memory once, and the scene reads it there, as on a device.
    if (assets.environment && s.mapId != assets.environment->id) {
      s.mapTexels = assets.environment->values;
      s.mapId = assets.environment->id;
    }
    bindAssets(*s.scene, assets.environment ? s.mapTexels.data() : nullptr);
    s.region = region;
    const size_t pixels = static_cast<size_t>(region.area());
    s.film.assign(pixels, emptyFilmPixel());
    s.staging.assign(pixels, emptyFilmPixel());
    s.passFilm.assign(passes ? pixels : 0, emptyPassPixel());
    s.passStaging.assign(passes ? pixels : 0, emptyPassPixel());
    s.items = items;
    s.tasks.assign(static_cast<size_t>(tasks), TaskTiming{});
    s.itemsDone = 0;
    s.cancel = false;
    s.error = nullptr;
    s.lastEnd = 0.0;
    s.start = Clock::now();
    std::lock_guard lock(mutex_);
    s.active = true;
  }

  void launchItems(int buffer, int stream, int first, int count, SampleRange samples,
                   int timedTask) override {
    checkStream(stream);
    enqueue(buffer, "launch", [this, first, count, samples, timedTask](Slot& s) {
      const Clock::time_point t0 = Clock::now();
      schedule::parallelFor(count, threads_, [&](int64_t i) {
        if (!s.cancel.load(std::memory_order_relaxed)) renderItem(s, s.items[first + i], samples);
      });
      if (timedTask >= 0) {
        TaskTiming& t = s.tasks[timedTask];
        t.start = s.since(t0);
        t.end = s.since(Clock::now());
        t.timed = true;
      }
    });
  }

  void launchPersistent(int buffer, int stream, SampleRange samples) override {
    checkStream(stream);
    enqueue(buffer, "persistent", [this, samples](Slot& s) {
      std::vector<double> first(s.tasks.size(), std::numeric_limits<double>::infinity());
      std::vector<double> last(s.tasks.size(), 0.0);
      // The resident warps: each takes the next item from the shared counter.
      std::atomic<size_t> next{0};
      schedule::parallelFor(threads_, threads_, [&](int64_t) {
        for (;;) {
          const size_t i = next.fetch_add(1, std::memory_order_relaxed);
          if (i >= s.items.size() || s.cancel.load(std::memory_order_relaxed)) return;
          const WorkItem& it = s.items[i];
          const double t0 = s.since(Clock::now());
          renderItem(s, it, samples);
          const double t1 = s.since(Clock::now());
          std::lock_guard lock(s.tasksMutex);
          first[it.task] = std::min(first[it.task], t0);
          last[it.task] = std::max(last[it.task], t1);
        }
      });
      for (size_t t = 0; t < s.tasks.size(); ++t)
        if (last[t] > 0.0) {
          s.tasks[t].start = first[t];
          s.tasks[t].end = last[t];
          s.tasks[t].timed = true;
        }
    });
  }

  void copyBack(int buffer, int stream, const schedule::Rect& rect) override {
    checkStream(stream);
    enqueue(buffer, "copy", [rect](Slot& s) {
      const int pitch = s.region.width();
      for (int y = rect.y0; y < rect.y1; ++y) {
        const size_t i = filmIndex(rect.x0, y, s.region.x0, s.region.y0, pitch);
        std::copy_n(s.film.begin() + static_cast<ptrdiff_t>(i), rect.width(),
                    s.staging.begin() + static_cast<ptrdiff_t>(i));
        if (!s.passFilm.empty())
          std::copy_n(s.passFilm.begin() + static_cast<ptrdiff_t>(i), rect.width(),
                      s.passStaging.begin() + static_cast<ptrdiff_t>(i));
      }
    });
  }

  bool jobDone(int buffer) override {
    std::lock_guard lock(mutex_);
    return slot(buffer).pending == 0;
  }

  double jobProgress(int buffer) override {
    const Slot& s = slot(buffer);
    return s.items.empty()
               ? 1.0
               : static_cast<double>(s.itemsDone.load()) / static_cast<double>(s.items.size());
  }

  JobResult finishJob(int buffer) override {
    Slot& s = slot(buffer);
    std::unique_lock lock(mutex_);
    if (!s.active) throw std::logic_error("emulated device: no job in this buffer");
    finished_.wait(lock, [&] { return s.pending == 0; });
    s.active = false;
    if (s.error) std::rethrow_exception(std::exchange(s.error, nullptr));
    JobResult r;
    r.deviceSeconds = s.lastEnd;
    r.tasks = s.tasks;
    return r;
  }

  const FilmPixel* staging(int buffer) const override { return slots_[buffer].staging.data(); }
  const PassPixel* passStaging(int buffer) const override {
    const Slot& s = slots_[buffer];
    return s.passStaging.empty() ? nullptr : s.passStaging.data();
  }

  void cancelJob(int buffer) override { slot(buffer).cancel = true; }

 private:
  Slot& slot(int buffer) {
    if (buffer < 0 || buffer >= kBuffers)
      throw std::out_of_range("emulated device: no such buffer");
    return slots_[buffer];
  }
  void checkStream(int stream) const {
    if (stream < 0) throw std::invalid_argument("emulated device: no such stream");
  }

  void renderItem(Slot& s, const WorkItem& it, SampleRange samples) {
    RayCounters c{};
    const float starts[2] = {itemConeStart(*s.scene, it, 0, c.primaryEvals),
                             itemConeStart(*s.scene, it, 1, c.primaryEvals)};
    const ItemFilm out{s.film.data(), s.passFilm.empty() ? nullptr : s.passFilm.data(), s.region.x0,
                       s.region.y0, s.region.width()};
    for (int lane = 0; lane < kItemLanes; ++lane)
      renderItemLane(*s.scene, it, lane, starts[itemConeOf(lane)], samples.begin, samples.end, out,
                     c);
    if (options_.itemDelaySeconds > 0.0)
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.itemDelaySeconds));
    s.itemsDone.fetch_add(1, std::memory_order_relaxed);
    std::lock_guard lock(s.tasksMutex);
    s.tasks[it.task].counters.add(c);
  }

  void enqueue(int buffer, const char* name, std::function<void(Slot&)> run) {
    Slot& s = slot(buffer);
    {
      std::lock_guard lock(mutex_);
      if (!s.active) throw std::logic_error("emulated device: no job in this buffer");
      ++s.pending;
      queue_.push_back({buffer, name, std::move(run)});
    }
    queued_.notify_one();
  }

  // The device: runs the operations in order; after an operation of a job fails, the job's
  // remaining ones are skipped and finishJob reports the error.
  void loop() {
    for (;;) {
      Op op;
      {
        std::unique_lock lock(mutex_);
        queued_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;
        op = std::move(queue_.front());
        queue_.pop_front();
      }
      Slot& s = slots_[op.buffer];
      if (!s.error) {
        try {
          if (options_.failAt == op.name)
            throw GpuError(std::string("emulated device: the ") + op.name + " failed (as asked)");
          op.run(s);
        } catch (...) {
          s.error = std::current_exception();
        }
      }
      s.lastEnd = s.since(Clock::now());
      {
        std::lock_guard lock(mutex_);
        --s.pending;
      }
      finished_.notify_all();
    }
  }

  HostRuntimeOptions options_;
  int threads_ = 1;
  DeviceInfo info_;
  Slot slots_[kBuffers];
  std::mutex mutex_;
  std::condition_variable queued_, finished_;
  std::deque<Op> queue_;
  bool stop_ = false;
  std::thread device_;
};

}  // namespace

std::unique_ptr<DeviceRuntime> makeHostRuntime(const HostRuntimeOptions& options) {
  return std::make_unique<HostRuntime>(options);
}

}  // namespace rm::gpu
