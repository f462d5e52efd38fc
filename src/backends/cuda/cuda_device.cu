// The CUDA DeviceRuntime: the thin layer of CUDA calls under the GPU renderer
// (src/backends/gpu/gpu_renderer.h). The kernels run the shared work items (work_item.h: one warp
// per 8 x 4 cell, the per-pixel pipeline call per lane), so the device computes what the CPU
// renderers compute; the scene sits in constant memory, one copy per buffer slot, so that two jobs
// can be in flight. Every CUDA call is checked and turned into a GpuError that says what was being
// done; every resource is owned by an RAII holder, so error paths leak nothing.
#include <cuda_runtime.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "backends/cuda/cuda_device.h"
#include "backends/gpu/work_item.h"

namespace rm::gpu {
namespace {

constexpr unsigned kFullMask = 0xffffffffu;
constexpr int kBlockThreads = 128;      // 4 warps
constexpr int kCancelEvery = 8;         // persistent warps look at the cancel flag every 8 items
constexpr unsigned kPublishEvery = 64;  // progress reaches the host every 64 items

// The scenes of the two buffer slots. A byte array: __constant__ variables cannot have
// constructors, and the CompiledScene's vectors have (trivial-copy) ones.
__constant__ alignas(16) unsigned char gScenes[DeviceRuntime::kBuffers][sizeof(CompiledScene)];

__device__ inline const CompiledScene& sceneIn(int buffer) {
  return *reinterpret_cast<const CompiledScene*>(gScenes[buffer]);
}

__device__ inline unsigned long long globalTimer() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

// What the kernels of one job read and write.
struct KernelJob {
  const WorkItem* items;
  int itemCount;
  ItemFilm out;                  // the device film (and pass film) of the job's region
  unsigned long long* counters;  // per task: the RayCounters fields, kCounterFields each
  unsigned long long* first;     // per task: the first item's start (globaltimer, ns)
  unsigned long long* last;      // per task: the last item's end
  unsigned int* next;            // the persistent launch's item counter
  unsigned int* doneDevice;      // items done (device memory)
  unsigned int* itemsDone;       // mapped host memory: items done, published every kPublishEvery
  const volatile int* cancel;    // mapped host memory: set by cancelJob()
  int buffer;
  int sampleBegin, sampleEnd;
};

constexpr int kCounterFields = 10;
static_assert(sizeof(RayCounters) == kCounterFields * sizeof(uint64_t));

__device__ inline unsigned long long warpSum(unsigned long long v) {
  for (int d = 16; d > 0; d >>= 1) v += __shfl_down_sync(kFullMask, v, d);
  return v;
}

// One warp renders item `index`; all 32 lanes call it.
__device__ inline void runItem(const KernelJob& j, int index, int lane) {
  const WorkItem it = j.items[index];
  const CompiledScene& scene = sceneIn(j.buffer);
  RayCounters c{};
  float start = 0.0f;
  if (lane < 2) start = itemConeStart(scene, it, lane, c.primaryEvals);
  start = __shfl_sync(kFullMask, start, itemConeOf(lane));
  renderItemLane(scene, it, lane, start, j.sampleBegin, j.sampleEnd, j.out, c);
  __syncwarp();
  const uint64_t* fields = reinterpret_cast<const uint64_t*>(&c);
  unsigned long long* out = j.counters + static_cast<size_t>(it.task) * kCounterFields;
  for (int f = 0; f < kCounterFields; ++f) {
    const unsigned long long s = warpSum(fields[f]);
    if (lane == 0 && s) atomicAdd(out + f, s);
  }
  if (lane == 0) {
    // Counted in device memory; the host's copy (over the bus) is written now and then.
    const unsigned done = atomicAdd(j.doneDevice, 1u) + 1u;
    if (done % kPublishEvery == 0 || done == static_cast<unsigned>(j.itemCount))
      atomicMax_system(j.itemsDone, done);
  }
}

// Whether the job was cancelled, the same answer for every lane (lane 0 reads the flag).
__device__ inline bool cancelled(const KernelJob& j, int lane) {
  int c = 0;
  if (lane == 0) c = *j.cancel;
  return __shfl_sync(kFullMask, c, 0) != 0;
}

// One warp per item of [first, first + count). The block's first thread reads the cancel flag
// (host memory) once for the block's four warps.
__global__ void __launch_bounds__(kBlockThreads) itemsKernel(KernelJob j, int first, int count) {
  __shared__ int stop;
  if (threadIdx.x == 0) stop = *j.cancel;
  __syncthreads();
  const long long warp = (static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x) / 32;
  const int lane = static_cast<int>(threadIdx.x % 32);
  if (warp >= count || stop) return;  // the same for the whole warp
  runItem(j, first + static_cast<int>(warp), lane);
}

// Resident warps taking items from j.next until none is left.
__global__ void __launch_bounds__(kBlockThreads) persistentKernel(KernelJob j) {
  const int lane = static_cast<int>(threadIdx.x % 32);
  for (int taken = 0;; ++taken) {
    unsigned int i = 0;
    if (lane == 0) i = atomicAdd(j.next, 1u);
    i = __shfl_sync(kFullMask, i, 0);
    if (i >= static_cast<unsigned>(j.itemCount)) return;
    if (taken % kCancelEvery == 0 && cancelled(j, lane)) return;
    const unsigned long long t0 = globalTimer();
    runItem(j, static_cast<int>(i), lane);
    if (lane == 0) {
      const int task = j.items[i].task;
      atomicMin(j.first + task, t0);
      atomicMax(j.last + task, globalTimer());
    }
  }
}

std::string errorText(cudaError_t e) {
  return std::string(cudaGetErrorString(e)) + " (" + cudaGetErrorName(e) + ")";
}

void check(cudaError_t e, const std::string& what) {
  if (e != cudaSuccess) throw GpuError("CUDA error in " + what + ": " + errorText(e));
}

std::string megabytes(size_t bytes) {
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB";
}

// Owners of CUDA resources. Destructors ignore errors: they also run while a GpuError unwinds.
template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  ~DeviceBuffer() { cudaFree(p_); }
  // At least n elements (the contents are not kept).
  // Grows by at least half, so that jobs of slowly growing size (hybrid batches) reallocate
  // rarely: cudaFree waits for the whole device, the other buffer slot's work included.
  void reserve(size_t n, const char* what) {
    if (n <= n_) return;
    const size_t want = std::max(n, n_ + n_ / 2);
    cudaFree(p_);
    p_ = nullptr;
    n_ = 0;
    if (cudaMalloc(&p_, want * sizeof(T)) != cudaSuccess) {
      cudaGetLastError();
      p_ = nullptr;
      check(cudaMalloc(&p_, n * sizeof(T)),
            std::string("cudaMalloc (") + what + ", " + megabytes(n * sizeof(T)) + ")");
      n_ = n;
      return;
    }
    n_ = want;
  }
  T* get() const { return p_; }

 private:
  T* p_ = nullptr;
  size_t n_ = 0;
};

template <class T>
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  ~PinnedBuffer() { cudaFreeHost(p_); }
  void reserve(size_t n, const char* what, unsigned flags = cudaHostAllocDefault) {
    if (n <= n_) return;
    const size_t want = std::max(n, n_ + n_ / 2);
    cudaFreeHost(p_);
    p_ = nullptr;
    n_ = 0;
    check(cudaHostAlloc(&p_, want * sizeof(T), flags),
          std::string("cudaHostAlloc (") + what + ", " + megabytes(want * sizeof(T)) + ")");
    n_ = want;
  }
  T* get() const { return p_; }

 private:
  T* p_ = nullptr;
  size_t n_ = 0;
};

class Stream {
 public:
  Stream() { check(cudaStreamCreateWithFlags(&s_, cudaStreamNonBlocking), "cudaStreamCreate"); }
  Stream(const Stream&) = delete;
  Stream& operator=(const Stream&) = delete;
  ~Stream() { cudaStreamDestroy(s_); }
  cudaStream_t get() const { return s_; }

 private:
  cudaStream_t s_ = nullptr;
};

class Event {
 public:
  Event() { check(cudaEventCreate(&e_), "cudaEventCreate"); }
  Event(const Event&) = delete;
  Event& operator=(const Event&) = delete;
  ~Event() { cudaEventDestroy(e_); }
  cudaEvent_t get() const { return e_; }

 private:
  cudaEvent_t e_ = nullptr;
};

// Grow-only lists of streams and events.
template <class T>
void ensure(std::vector<std::unique_ptr<T>>& v, size_t n) {
  while (v.size() < n) v.push_back(std::make_unique<T>());
}

struct Slot {
  bool active = false;
  schedule::Rect region{0, 0, 0, 0};
  int tasks = 0, streams = 0, items = 0;
  DeviceBuffer<FilmPixel> film;
  PinnedBuffer<FilmPixel> staging;
  bool passes = false;  // the job keeps passes: passFilm and passStaging hold its region
  DeviceBuffer<PassPixel> passFilm;
  PinnedBuffer<PassPixel> passStaging;
  DeviceBuffer<float> map;            // the environment map's texels on the device
  uint64_t mapId = 0;                 // whose (0: none uploaded)
  PinnedBuffer<CompiledScene> scene;  // the upload's source, alive until the copy is done
  PinnedBuffer<WorkItem> hostItems;
  DeviceBuffer<WorkItem> items_;
  DeviceBuffer<unsigned long long> counters, first, last;
  DeviceBuffer<unsigned int> next, doneDevice;
  PinnedBuffer<unsigned int> itemsDone;       // mapped
  PinnedBuffer<int> cancel;                   // mapped
  unsigned int* itemsDoneOnDevice = nullptr;  // their device addresses
  int* cancelOnDevice = nullptr;
  std::vector<std::unique_ptr<Stream>> streamList;
  std::vector<std::unique_ptr<Event>> taskStart, taskEnd, streamEnd;
  std::unique_ptr<Event> jobStart;
  std::vector<bool> timed, ended;  // per task: launch timed; per stream: streamEnd recorded
  bool persistent = false;
  std::unique_ptr<Event> persistentStart;
  KernelJob kernel{};
  cudaError_t error = cudaSuccess;  // the first error jobDone() saw, reported by finishJob
};

class CudaRuntime final : public DeviceRuntime {
 public:
  explicit CudaRuntime(int device) : device_(device) {
    check(cudaSetDevice(device), "cudaSetDevice(" + std::to_string(device) + ")");
    cudaDeviceProp p{};
    check(cudaGetDeviceProperties(&p, device), "cudaGetDeviceProperties");
    info_.name = p.name;
    info_.index = device;
    info_.computeMajor = p.major;
    info_.computeMinor = p.minor;
    info_.multiprocessors = p.multiProcessorCount;
    info_.memoryBytes = p.totalGlobalMem;
    cudaDriverGetVersion(&info_.driverVersion);
    cudaRuntimeGetVersion(&info_.runtimeVersion);
    int perSm = 0;
    check(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, persistentKernel, kBlockThreads, 0),
          "cudaOccupancyMaxActiveBlocksPerMultiprocessor");
    persistentBlocks_ = std::max(1, perSm) * p.multiProcessorCount;
    // The kernels' stack (the evaluator's fixed arrays), reserved now: the driver would otherwise
    // grow it at the first launch, in the middle of a render, where it can fail.
    size_t stack = 0;
    for (const void* kernel : {reinterpret_cast<const void*>(itemsKernel),
                               reinterpret_cast<const void*>(persistentKernel)}) {
      cudaFuncAttributes a{};
      check(cudaFuncGetAttributes(&a, kernel), "cudaFuncGetAttributes");
      stack = std::max(stack, a.localSizeBytes);
    }
    size_t current = 0;
    check(cudaDeviceGetLimit(&current, cudaLimitStackSize), "cudaDeviceGetLimit");
    if (stack > current)
      check(cudaDeviceSetLimit(cudaLimitStackSize, stack),
            "cudaDeviceSetLimit (a stack of " + std::to_string(stack) + " bytes a thread)");
    for (Slot& s : slots_) {
      s.itemsDone.reserve(1, "the progress counter", cudaHostAllocMapped);
      s.cancel.reserve(1, "the cancel flag", cudaHostAllocMapped);
      s.scene.reserve(1, "the scene");
      s.doneDevice.reserve(1, "the progress counter");
      check(cudaHostGetDevicePointer(reinterpret_cast<void**>(&s.itemsDoneOnDevice),
                                     s.itemsDone.get(), 0),
            "cudaHostGetDevicePointer");
      check(
          cudaHostGetDevicePointer(reinterpret_cast<void**>(&s.cancelOnDevice), s.cancel.get(), 0),
          "cudaHostGetDevicePointer");
      s.jobStart = std::make_unique<Event>();
      s.persistentStart = std::make_unique<Event>();
    }
  }

  ~CudaRuntime() override {
    cudaSetDevice(device_);
    for (Slot& s : slots_)
      for (auto& st : s.streamList) cudaStreamSynchronize(st->get());
  }

  const DeviceInfo& info() const override { return info_; }

  void beginJob(int buffer, const CompiledScene& scene, const SceneAssets& assets, bool passes,
                const schedule::Rect& region, const std::vector<WorkItem>& items, int tasks,
                int streams) override {
    Slot& s = slot(buffer);
    if (s.active)
      throw std::logic_error("CUDA: buffer " + std::to_string(buffer) +
                             " still holds an unfinished job");
    if (streams < 1) throw std::invalid_argument("CUDA: a job needs a stream");
    use();
    const size_t pixels = static_cast<size_t>(region.area());
    const size_t n = std::max<size_t>(items.size(), 1);
    const size_t t = static_cast<size_t>(std::max(tasks, 1));
    s.film.reserve(pixels, "the device film");
    s.staging.reserve(pixels, "the host film");
    s.passes = passes;
    if (passes) {
      s.passFilm.reserve(pixels, "the device pass film");
      s.passStaging.reserve(pixels, "the host pass film");
    }
    // The environment map, once per slot and map: the slot's previous job is finished, so its
    // copy is free to replace.
    if (assets.environment && s.mapId != assets.environment->id) {
      const std::vector<float>& texels = assets.environment->values;
      s.mapId = 0;
      s.map.reserve(texels.size(), "the environment map");
      check(cudaMemcpy(s.map.get(), texels.data(), texels.size() * sizeof(float),
                       cudaMemcpyHostToDevice),
            "cudaMemcpy (the environment map, " + megabytes(texels.size() * sizeof(float)) + ")");
      s.mapId = assets.environment->id;
    }
    s.hostItems.reserve(n, "the work items (host)");
    s.items_.reserve(n, "the work items");
    s.counters.reserve(t * kCounterFields, "the counters");
    s.first.reserve(t, "the task times");
    s.last.reserve(t, "the task times");
    s.next.reserve(1, "the item counter");
    ensure(s.streamList, static_cast<size_t>(streams));
    ensure(s.taskStart, t);
    ensure(s.taskEnd, t);
    ensure(s.streamEnd, static_cast<size_t>(streams));
    s.region = region;
    s.tasks = tasks;
    s.streams = streams;
    s.items = static_cast<int>(items.size());
    s.timed.assign(t, false);
    s.ended.assign(static_cast<size_t>(streams), false);
    s.persistent = false;
    s.error = cudaSuccess;
    *s.itemsDone.get() = 0;
    *s.cancel.get() = 0;

    // The uploads, on the first stream; the others start after them. Should one of these calls
    // fail, the copies already queued finish before the error leaves (they read the slot's pinned
    // buffers, which the next job overwrites).
    cudaStream_t s0 = s.streamList[0]->get();
    std::memcpy(static_cast<void*>(s.scene.get()), &scene, sizeof(CompiledScene));
    bindAssets(*s.scene.get(), assets.environment ? s.map.get() : nullptr);
    std::copy(items.begin(), items.end(), s.hostItems.get());
    try {
      upload(s, buffer, items.size(), t, streams);
    } catch (...) {
      cudaStreamSynchronize(s0);
      throw;
    }

    KernelJob& k = s.kernel;
    k.items = s.items_.get();
    k.itemCount = s.items;
    k.out = {s.film.get(), passes ? s.passFilm.get() : nullptr, region.x0, region.y0,
             region.width()};
    k.counters = s.counters.get();
    k.first = s.first.get();
    k.last = s.last.get();
    k.next = s.next.get();
    k.doneDevice = s.doneDevice.get();
    k.itemsDone = s.itemsDoneOnDevice;
    k.cancel = s.cancelOnDevice;
    k.buffer = buffer;
    s.active = true;
  }

  // beginJob's asynchronous part.
  void upload(Slot& s, int buffer, size_t items, size_t t, int streams) {
    cudaStream_t s0 = s.streamList[0]->get();
    check(cudaEventRecord(s.jobStart->get(), s0), "cudaEventRecord");
    check(cudaMemcpyToSymbolAsync(gScenes, s.scene.get(), sizeof(CompiledScene),
                                  static_cast<size_t>(buffer) * sizeof(CompiledScene),
                                  cudaMemcpyHostToDevice, s0),
          "cudaMemcpyToSymbolAsync (the scene to constant memory)");
    check(cudaMemcpyAsync(s.items_.get(), s.hostItems.get(), items * sizeof(WorkItem),
                          cudaMemcpyHostToDevice, s0),
          "cudaMemcpyAsync (the work items)");
    check(cudaMemsetAsync(s.counters.get(), 0, t * kCounterFields * sizeof(unsigned long long), s0),
          "cudaMemsetAsync (the counters)");
    check(cudaMemsetAsync(s.first.get(), 0xff, t * sizeof(unsigned long long), s0),
          "cudaMemsetAsync (the task times)");
    check(cudaMemsetAsync(s.last.get(), 0, t * sizeof(unsigned long long), s0),
          "cudaMemsetAsync (the task times)");
    check(cudaMemsetAsync(s.next.get(), 0, sizeof(unsigned int), s0),
          "cudaMemsetAsync (the item counter)");
    check(cudaMemsetAsync(s.doneDevice.get(), 0, sizeof(unsigned int), s0),
          "cudaMemsetAsync (the progress counter)");
    Event uploaded;
    check(cudaEventRecord(uploaded.get(), s0), "cudaEventRecord");
    for (int i = 1; i < streams; ++i)
      check(cudaStreamWaitEvent(s.streamList[i]->get(), uploaded.get(), 0), "cudaStreamWaitEvent");
  }

  void launchItems(int buffer, int stream, int first, int count, SampleRange samples,
                   int timedTask) override {
    Slot& s = activeSlot(buffer);
    cudaStream_t st = streamOf(s, stream);
    use();
    if (first < 0 || count < 0 || first + count > s.items || timedTask >= s.tasks)
      throw std::out_of_range("CUDA: a launch outside the job's items or tasks");
    KernelJob k = s.kernel;
    k.sampleBegin = samples.begin;
    k.sampleEnd = samples.end;
    if (timedTask >= 0)
      check(cudaEventRecord(s.taskStart[timedTask]->get(), st), "cudaEventRecord");
    if (count > 0) {
      const long long threads = static_cast<long long>(count) * 32;
      const unsigned blocks = static_cast<unsigned>((threads + kBlockThreads - 1) / kBlockThreads);
      itemsKernel<<<blocks, kBlockThreads, 0, st>>>(k, first, count);
      check(cudaGetLastError(),
            "launching the render kernel (" + std::to_string(count) + " items)");
    }
    if (timedTask >= 0) {
      check(cudaEventRecord(s.taskEnd[timedTask]->get(), st), "cudaEventRecord");
      s.timed[timedTask] = true;  // both events recorded
    }
    markEnd(s, stream);
  }

  void launchPersistent(int buffer, int stream, SampleRange samples) override {
    Slot& s = activeSlot(buffer);
    cudaStream_t st = streamOf(s, stream);
    use();
    KernelJob k = s.kernel;
    k.sampleBegin = samples.begin;
    k.sampleEnd = samples.end;
    check(cudaEventRecord(s.persistentStart->get(), st), "cudaEventRecord");
    persistentKernel<<<static_cast<unsigned>(persistentBlocks_), kBlockThreads, 0, st>>>(k);
    check(cudaGetLastError(), "launching the persistent render kernel (" +
                                  std::to_string(persistentBlocks_) + " blocks)");
    s.persistent = true;
    markEnd(s, stream);
  }

  void copyBack(int buffer, int stream, const schedule::Rect& rect) override {
    Slot& s = activeSlot(buffer);
    cudaStream_t st = streamOf(s, stream);
    use();
    if (rect.width() <= 0 || rect.height() <= 0) return;
    if (rect.x0 < s.region.x0 || rect.y0 < s.region.y0 || rect.x1 > s.region.x1 ||
        rect.y1 > s.region.y1)
      throw std::out_of_range("CUDA: a copy outside the job's region");
    const size_t offset = filmIndex(rect.x0, rect.y0, s.region.x0, s.region.y0, s.region.width());
    const size_t pitch = static_cast<size_t>(s.region.width()) * sizeof(FilmPixel);
    check(cudaMemcpy2DAsync(s.staging.get() + offset, pitch, s.film.get() + offset, pitch,
                            static_cast<size_t>(rect.width()) * sizeof(FilmPixel),
                            static_cast<size_t>(rect.height()), cudaMemcpyDeviceToHost, st),
          "cudaMemcpy2DAsync (the film back to the host)");
    if (s.passes) {
      const size_t passPitch = static_cast<size_t>(s.region.width()) * sizeof(PassPixel);
      check(cudaMemcpy2DAsync(s.passStaging.get() + offset, passPitch, s.passFilm.get() + offset,
                              passPitch, static_cast<size_t>(rect.width()) * sizeof(PassPixel),
                              static_cast<size_t>(rect.height()), cudaMemcpyDeviceToHost, st),
            "cudaMemcpy2DAsync (the pass film back to the host)");
    }
    markEnd(s, stream);
  }

  bool jobDone(int buffer) override {
    Slot& s = slot(buffer);
    use();
    for (int i = 0; i < s.streams; ++i) {
      const cudaError_t e = cudaStreamQuery(s.streamList[i]->get());
      if (e == cudaErrorNotReady) return false;
      if (e != cudaSuccess && s.error == cudaSuccess) s.error = e;  // finishJob reports it
    }
    return true;
  }

  double jobProgress(int buffer) override {
    Slot& s = slot(buffer);
    if (s.items <= 0) return 1.0;
    // Written by the device (mapped memory), so read as an atomic.
    const unsigned done =
        std::atomic_ref<unsigned>(*s.itemsDone.get()).load(std::memory_order_relaxed);
    return std::min(1.0, static_cast<double>(done) / s.items);
  }

  JobResult finishJob(int buffer) override {
    Slot& s = slot(buffer);
    if (!s.active) throw std::logic_error("CUDA: no job in this buffer");
    use();
    // Every stream is waited for before the slot is free again, whatever fails.
    cudaError_t error = s.error;
    for (int i = 0; i < s.streams; ++i) {
      const cudaError_t e = cudaStreamSynchronize(s.streamList[i]->get());
      if (error == cudaSuccess) error = e;
    }
    s.active = false;
    check(error, "rendering on the GPU");
    JobResult r;
    for (int i = 0; i < s.streams; ++i)
      if (s.ended[i])
        r.deviceSeconds =
            std::max(r.deviceSeconds, elapsed(s.jobStart->get(), s.streamEnd[i]->get()));
    const size_t t = static_cast<size_t>(s.tasks);
    std::vector<unsigned long long> counters(t * kCounterFields), first(t), last(t);
    check(cudaMemcpy(counters.data(), s.counters.get(), counters.size() * sizeof(counters[0]),
                     cudaMemcpyDeviceToHost),
          "cudaMemcpy (the counters)");
    if (s.persistent) {
      check(cudaMemcpy(first.data(), s.first.get(), t * sizeof(first[0]), cudaMemcpyDeviceToHost),
            "cudaMemcpy (the task times)");
      check(cudaMemcpy(last.data(), s.last.get(), t * sizeof(last[0]), cudaMemcpyDeviceToHost),
            "cudaMemcpy (the task times)");
    }
    // Persistent task times are on the device clock (ns); they are placed after the launch's
    // start event, their earliest at its start.
    unsigned long long origin = std::numeric_limits<unsigned long long>::max();
    for (size_t i = 0; s.persistent && i < t; ++i)
      if (last[i] != 0) origin = std::min(origin, first[i]);
    const double launchStart =
        s.persistent ? elapsed(s.jobStart->get(), s.persistentStart->get()) : 0.0;
    r.tasks.resize(t);
    for (size_t i = 0; i < t; ++i) {
      TaskTiming& tt = r.tasks[i];
      std::memcpy(static_cast<void*>(&tt.counters), counters.data() + i * kCounterFields,
                  sizeof(RayCounters));
      if (s.timed[i]) {
        tt.start = elapsed(s.jobStart->get(), s.taskStart[i]->get());
        tt.end = elapsed(s.jobStart->get(), s.taskEnd[i]->get());
        tt.timed = true;
      } else if (s.persistent && last[i] != 0) {
        tt.start = launchStart + static_cast<double>(first[i] - origin) * 1e-9;
        tt.end = launchStart + static_cast<double>(last[i] - origin) * 1e-9;
        tt.timed = true;
      }
    }
    return r;
  }

  const FilmPixel* staging(int buffer) const override { return slots_[buffer].staging.get(); }
  const PassPixel* passStaging(int buffer) const override {
    return slots_[buffer].passes ? slots_[buffer].passStaging.get() : nullptr;
  }

  void cancelJob(int buffer) override {
    std::atomic_ref<int>(*slot(buffer).cancel.get()).store(1, std::memory_order_relaxed);
  }

 private:
  Slot& slot(int buffer) {
    if (buffer < 0 || buffer >= kBuffers) throw std::out_of_range("CUDA: no such buffer");
    return slots_[buffer];
  }
  // The runtime's device, for the calling thread (each thread has its own current device).
  void use() const { check(cudaSetDevice(device_), "cudaSetDevice"); }
  Slot& activeSlot(int buffer) {
    Slot& s = slot(buffer);
    if (!s.active) throw std::logic_error("CUDA: no job in this buffer");
    return s;
  }
  cudaStream_t streamOf(const Slot& s, int stream) const {
    if (stream < 0 || stream >= s.streams) throw std::invalid_argument("CUDA: no such stream");
    return s.streamList[static_cast<size_t>(stream)]->get();
  }
  // The stream's last operation so far: the job's end on that stream is after it.
  static void markEnd(Slot& s, int stream) {
    check(cudaEventRecord(s.streamEnd[stream]->get(), s.streamList[stream]->get()),
          "cudaEventRecord");
    s.ended[stream] = true;
  }
  static double elapsed(cudaEvent_t a, cudaEvent_t b) {
    float ms = 0.0f;
    check(cudaEventElapsedTime(&ms, a, b), "cudaEventElapsedTime");
    return static_cast<double>(ms) * 1e-3;
  }

  int device_;
  DeviceInfo info_;
  int persistentBlocks_ = 1;
  Slot slots_[kBuffers];
};

}  // namespace

const CudaStatus& cudaStatus() {
  static const CudaStatus status = [] {
    CudaStatus s;
    s.compiled = true;
    cudaRuntimeGetVersion(&s.runtimeVersion);
    cudaDriverGetVersion(&s.driverVersion);
    int n = 0;
    const cudaError_t e = cudaGetDeviceCount(&n);
    auto version = [](int v) {
      return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10);
    };
    if (e != cudaSuccess) {
      if (s.driverVersion == 0)
        s.whyNone = "no CUDA driver is installed (" + errorText(e) + ")";
      else if (e == cudaErrorInsufficientDriver)
        s.whyNone = "the CUDA driver (for CUDA " + version(s.driverVersion) +
                    ") is older than this build's runtime (CUDA " + version(s.runtimeVersion) +
                    "): update the driver, or build with an older CUDA toolkit";
      else
        s.whyNone = "no usable CUDA device: " + errorText(e);
      cudaGetLastError();  // clear it
      return s;
    }
    if (n == 0) s.whyNone = "the CUDA driver reports no device";
    for (int i = 0; i < n; ++i) {
      cudaDeviceProp p{};
      if (cudaGetDeviceProperties(&p, i) != cudaSuccess) continue;
      DeviceInfo d;
      d.name = p.name;
      d.index = i;
      d.computeMajor = p.major;
      d.computeMinor = p.minor;
      d.multiprocessors = p.multiProcessorCount;
      d.memoryBytes = p.totalGlobalMem;
      d.driverVersion = s.driverVersion;
      d.runtimeVersion = s.runtimeVersion;
      s.devices.push_back(d);
    }
    return s;
  }();
  return status;
}

std::unique_ptr<DeviceRuntime> makeCudaRuntime(int device) {
  const CudaStatus& s = cudaStatus();
  if (s.devices.empty()) throw GpuError("no CUDA device: " + s.whyNone);
  if (device < 0 || device >= static_cast<int>(s.devices.size()))
    throw GpuError("no CUDA device " + std::to_string(device) + " (there are " +
                   std::to_string(s.devices.size()) + ")");
  return std::make_unique<CudaRuntime>(device);
}

}  // namespace rm::gpu
