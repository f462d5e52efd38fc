// The GPU renderer's host side on the CPU emulation of a device (host_runtime.h): work items,
// the launch strategies and what they report, double buffering, errors, cancellation, pipelined
// frame sequences and the hybrid renderer. What only a real device can show (speed, and that the
// CUDA kernels compute the emulation's bits) is in the conformance suite's cuda cases and
// scripts/gpu-check.sh.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <set>
#include <thread>

#include "backends/backends.h"
#include "backends/cpu/cpu_renderer.h"
#include "backends/gpu/gpu_renderer.h"
#include "backends/gpu/host_runtime.h"
#include "backends/hybrid/hybrid_renderer.h"
#include "engine/sequence.h"
#include "film_compare.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

using rm::gpu::GpuOptions;
using rm::gpu::GpuRenderer;
using rm::gpu::GpuSchedule;
using rm::schedule::Rect;
using rm::test::differingPixels;

// By default not multiples of the 8 x 4 cells.
std::shared_ptr<const rm::CompiledScene> smallScene(int w = 67, int h = 45, int spp = 1) {
  return rm::test::smallDefaultScene(w, h, spp);
}

std::unique_ptr<GpuRenderer> emulated(GpuSchedule s, int streams = 4,
                                      rm::gpu::HostRuntimeOptions h = {}) {
  if (h.threads == 0) h.threads = 2;
  GpuOptions o;
  o.schedule = s;
  o.streams = streams;
  return std::make_unique<GpuRenderer>(rm::gpu::makeHostRuntime(h), o, "cuda-emulated");
}

rm::FilmRegion cpuFilm(const rm::RenderJob& job) {
  rm::FilmRegion f = rm::filmFor(job);
  rm::makeRenderer(rm::Backend::Cpu, 2)->render(job, f);
  return f;
}

TEST(GpuWorkItems, CoverEveryPixelOfEveryTaskOnceInsideOneCell) {
  const std::vector<rm::schedule::Task> tasks = {
      {{0, 0, 13, 7}, 0}, {{13, 0, 67, 7}, 0}, {{0, 7, 67, 45}, 0}, {{30, 45, 31, 46}, 0}};
  const std::vector<rm::gpu::WorkItem> items = rm::gpu::workItems(tasks);
  std::vector<int> seen(67 * 46, 0);
  int lastTask = 0;
  for (const rm::gpu::WorkItem& it : items) {
    EXPECT_GE(it.task, lastTask) << "the items of a task are consecutive";
    lastTask = it.task;
    const Rect& r = tasks[it.task].rect;
    EXPECT_TRUE(it.x0 >= r.x0 && it.x1 <= r.x1 && it.y0 >= r.y0 && it.y1 <= r.y1);
    EXPECT_EQ(rm::gpu::itemCellX(it), (it.x1 - 1) / 8 * 8) << "inside one 8-wide cell";
    EXPECT_EQ(rm::gpu::itemCellY(it), (it.y1 - 1) / 4 * 4) << "inside one 4-high cell";
    int inside = 0;
    for (int lane = 0; lane < rm::gpu::kItemLanes; ++lane) {
      int x, y;
      if (rm::gpu::itemPixel(it, lane, x, y)) {
        ++seen[y * 67 + x];
        ++inside;
      }
    }
    EXPECT_EQ(inside, (it.x1 - it.x0) * (it.y1 - it.y0));
  }
  for (int y = 0; y < 46; ++y)
    for (int x = 0; x < 67; ++x)
      EXPECT_EQ(seen[y * 67 + x], (y < 45 || x == 30) ? 1 : 0) << x << "," << y;
}

// The streams schedule: the proposal's 64 sub-domains by default, dealt round-robin to the
// streams, each timed on the device and counted; the counters add up to the render's.
TEST(GpuRenderer, StreamsTimeAndCountEverySubDomain) {
  const auto renderer = emulated(GpuSchedule::Streams, 5);
  const rm::RenderJob job =
      rm::wholeImageJob(smallScene(), rm::gpu::defaultDecomposition(GpuSchedule::Streams));
  rm::FilmRegion film = rm::filmFor(job);
  const rm::RenderStats stats = renderer->render(job, film);
  EXPECT_EQ(differingPixels(film, cpuFilm(job)), 0);
  ASSERT_EQ(stats.tasks.size(), 64u);
  EXPECT_EQ(stats.threads, 5);
  uint64_t evaluations = 0;
  for (size_t i = 0; i < stats.tasks.size(); ++i) {
    const rm::TaskRecord& t = stats.tasks[i];
    EXPECT_TRUE(t.done);
    EXPECT_EQ(t.worker, static_cast<int>(i % 5));
    EXPECT_GT(t.end, t.start);
    EXPECT_LE(t.end, stats.deviceSeconds + 1e-9);

    evaluations += t.evaluations;
  }
  EXPECT_EQ(evaluations, stats.counters.evaluations());
  EXPECT_EQ(stats.counters.primaryRays, 67u * 45u);
  EXPECT_GT(stats.kernelSeconds, 0.0);
  EXPECT_LE(stats.kernelSeconds, stats.deviceSeconds + 1e-9);
  EXPECT_EQ(stats.device, renderer->device().name);
}

// Persistent warps: every tile is timed from its first item to its last; whole: one task.
TEST(GpuRenderer, PersistentAndWholeReportTheirTasks) {
  const auto scene = smallScene();
  {
    const auto renderer = emulated(GpuSchedule::Persistent);
    const rm::RenderJob job =
        rm::wholeImageJob(scene, rm::gpu::defaultDecomposition(GpuSchedule::Persistent));
    rm::FilmRegion film = rm::filmFor(job);
    const rm::RenderStats stats = renderer->render(job, film);
    EXPECT_EQ(differingPixels(film, cpuFilm(job)), 0);
    EXPECT_EQ(stats.tasks.size(), 5u * 3u);  // 16-pixel tiles of 67 x 45
    for (const rm::TaskRecord& t : stats.tasks) {
      EXPECT_TRUE(t.done);
      EXPECT_GE(t.end, t.start);
    }
  }
  {
    const auto renderer = emulated(GpuSchedule::Whole);
    const rm::RenderJob job = rm::wholeImageJob(scene);
    rm::FilmRegion film = rm::filmFor(job);
    const rm::RenderStats stats = renderer->render(job, film);
    EXPECT_EQ(differingPixels(film, cpuFilm(job)), 0);
    ASSERT_EQ(stats.tasks.size(), 1u);
    EXPECT_EQ(stats.tasks[0].rect, (Rect{0, 0, 67, 45}));
    EXPECT_GT(stats.tasks[0].end, stats.tasks[0].start);
  }
}

// A job for part of the image, rendered into a film of the whole image: its pixels land where
// they belong (the device film is laid out by the job's region, not the film's), the rest stays
// empty.
TEST(GpuRenderer, ARegionRendersIntoALargerFilm) {
  const auto scene = smallScene(48, 32, 2);
  rm::RenderJob job = rm::wholeImageJob(scene);
  job.region = Rect{9, 5, 41, 27};
  for (const GpuSchedule s : {GpuSchedule::Streams, GpuSchedule::Persistent, GpuSchedule::Whole}) {
    SCOPED_TRACE(rm::gpu::gpuScheduleName(s));
    rm::FilmRegion got(48, 32), want(48, 32);
    emulated(s)->render(job, got);
    rm::makeRenderer(rm::Backend::Cpu, 2)->render(job, want);
    EXPECT_EQ(differingPixels(got, want), 0);
  }
}

// Two jobs in flight, in separate buffer slots, with different scenes; a third is refused until
// one is waited for.
TEST(GpuRenderer, TwoJobsInFlightRenderTheirOwnScenes) {
  const auto renderer = emulated(GpuSchedule::Streams);
  EXPECT_EQ(renderer->maxInFlight(), 2);
  const rm::RenderJob a = rm::wholeImageJob(smallScene(40, 30, 1));
  const rm::Scene other =
      rm::test::shrunk(rm::loadScene(rm::test::examplePath("menger").string()), 33, 21, 2);
  const rm::RenderJob b = rm::wholeImageJob(rm::compileScene(other));
  rm::FilmRegion fa = rm::filmFor(a), fb = rm::filmFor(b), fc = rm::filmFor(a);
  auto pa = renderer->submit(a, fa);
  auto pb = renderer->submit(b, fb);
  EXPECT_THROW(renderer->submit(a, fc), std::logic_error);
  pa->wait();
  auto pc = renderer->submit(a, fc);
  pb->wait();
  pc->wait();
  EXPECT_EQ(differingPixels(fa, cpuFilm(a)), 0);
  EXPECT_EQ(differingPixels(fb, cpuFilm(b)), 0);
  EXPECT_EQ(differingPixels(fc, fa), 0);
}

// A device error reaches the caller as a GpuError naming what failed, the film is left alone,
// and the renderer works again afterwards (nothing is left holding a buffer).
TEST(GpuRenderer, DeviceErrorsAreReportedAndLeaveTheRendererUsable) {
  const rm::RenderJob job = rm::wholeImageJob(smallScene(24, 16, 1));
  for (const char* op : {"beginJob", "launch", "copy"}) {
    SCOPED_TRACE(op);
    rm::gpu::HostRuntimeOptions h;
    h.failAt = op;
    const auto renderer = emulated(GpuSchedule::Streams, 2, h);
    rm::FilmRegion film = rm::filmFor(job);
    try {
      renderer->render(job, film);
      ADD_FAILURE() << "no error";
    } catch (const rm::gpu::GpuError& e) {
      EXPECT_NE(std::string(e.what()).find(op == std::string("beginJob") ? "allocating" : op),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(differingPixels(film, rm::filmFor(job)), 0) << "the film was changed";
    // Both buffers are free again: two submits in a row are accepted.
    rm::FilmRegion f1 = rm::filmFor(job), f2 = rm::filmFor(job);
    for (int i = 0; i < 2; ++i) {
      try {
        renderer->submit(job, i == 0 ? f1 : f2)->wait();
      } catch (const rm::gpu::GpuError&) {
        // The injected failure happens every time; what matters is that no slot stays busy.
      }
    }
  }
}

// A cancel during a slow render reaches the device: the render returns long before it would
// have finished, cancelled, with no task marked done.
TEST(GpuRenderer, CancelStopsARenderInFlight) {
  for (const GpuSchedule s : {GpuSchedule::Streams, GpuSchedule::Persistent}) {
    SCOPED_TRACE(rm::gpu::gpuScheduleName(s));
    rm::gpu::HostRuntimeOptions h;
    h.threads = 1;
    h.itemDelaySeconds = 0.002;  // 60 x 40 pixels: 75 items, 150 ms at least
    const auto renderer = emulated(s, 2, h);
    const rm::RenderJob job = rm::wholeImageJob(smallScene(60, 40, 1));
    std::atomic<bool> cancel{false};
    rm::RenderControl control;
    control.cancel = &cancel;
    rm::FilmRegion film = rm::filmFor(job);
    auto pending = renderer->submit(job, film, control);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    cancel = true;
    const auto t0 = std::chrono::steady_clock::now();
    const rm::RenderStats stats = pending->wait();
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(stats.cancelled);
    EXPECT_LT(waited, 0.1);
    for (const rm::TaskRecord& t : stats.tasks) EXPECT_FALSE(t.done);
  }
}

// The proposal's frame pipeline on a device that renders on its own: frame n + 1 is submitted
// before frame n is delivered, so frame n's delivery (here slowed to 30 ms) overlaps frame
// n + 1's render; every frame is what a single render of its time gives; frames from the third
// on are split by the costs of the frame two before them (the latest finished one).
TEST(GpuRenderer, PipelinedSequenceDeliversOneFrameWhileTheNextRenders) {
  auto orbit = [](double t) {
    rm::Scene sc = rm::test::shrunk(rm::defaultScene(), 40, 28, 1);
    const float a = static_cast<float>(t);
    sc.camera.position = rm::Vec3f(3.0f * std::sin(a), -3.0f * std::cos(a), 1.0f);
    sc.camera.forward = rm::normalize(rm::Vec3f(0.0f) - sc.camera.position);
    return rm::compileScene(sc);
  };
  rm::gpu::HostRuntimeOptions h;
  h.itemDelaySeconds = 0.0005;
  const auto renderer = emulated(GpuSchedule::Persistent, 1, h);
  rm::SequenceSpec spec;
  spec.first = 0;
  spec.last = 4;
  spec.fps = 2.0;
  spec.sceneAt = [&](int, double t) { return orbit(t); };
  spec.base.decompose.strategy = rm::schedule::Strategy::Guided;
  const auto frames =
      rm::renderSequence(*renderer, spec, [&](const rm::FrameStats& f, const rm::FilmRegion& film) {
        const rm::RenderJob single = rm::wholeImageJob(orbit(f.time));
        EXPECT_EQ(differingPixels(film, cpuFilm(single)), 0) << "frame " << f.frame;
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
      });
  ASSERT_EQ(frames.size(), 5u);
  for (size_t k = 0; k < frames.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(frames[k].frame, static_cast<int>(k));
    EXPECT_EQ(frames[k].inFlight, k == 0 ? 1 : 2);
    EXPECT_EQ(frames[k].costsFrom, k < 2 ? -1 : static_cast<int>(k) - 2);
    EXPECT_LE(frames[k].submitted, frames[k].finished);
    EXPECT_LE(frames[k].finished, frames[k].delivered);
    if (k + 1 < frames.size()) {
      EXPECT_LT(frames[k + 1].submitted, frames[k].finished) << "submitted before k was done";
      EXPECT_GE(frames[k].deliverOverlapSeconds, 0.025);
    }
  }
  // Without the pipeline, nothing overlaps.
  spec.pipelined = false;
  for (const rm::FrameStats& f : rm::renderSequence(*renderer, spec, {})) {
    EXPECT_EQ(f.inFlight, 1);
    EXPECT_EQ(f.deliverOverlapSeconds, 0.0);
  }
}

// CPU threads and a (slow, emulated) GPU on one queue: both render, the GPU from the largest
// estimate down and the CPU from the smallest up; the image is the CPU renderer's.
TEST(HybridRenderer, CpuAndGpuShareOneQueueFromBothEnds) {
  rm::gpu::HostRuntimeOptions h;
  h.threads = 1;
  rm::HybridRenderer hybrid(std::make_unique<rm::CpuRenderer>(rm::CpuMode::Packet, 1),
                            emulated(GpuSchedule::Persistent, 1, h));
  EXPECT_EQ(hybrid.threads(), 2);
  rm::schedule::DecomposeOptions d;
  d.strategy = rm::schedule::Strategy::Guided;
  d.tileSize = 8;
  const rm::RenderJob job = rm::wholeImageJob(smallScene(96, 64, 1), d);
  for (int run = 0; run < 2; ++run) {
    SCOPED_TRACE("render " + std::to_string(run));
    rm::FilmRegion film = rm::filmFor(job);
    const rm::RenderStats stats = hybrid.render(job, film);
    EXPECT_EQ(differingPixels(film, cpuFilm(job)), 0);
    EXPECT_FALSE(stats.cancelled);
    std::set<int> workers;
    double gpuMin = INFINITY, cpuMax = 0.0;
    for (const rm::TaskRecord& t : stats.tasks) {
      EXPECT_TRUE(t.done);
      workers.insert(t.worker);
      if (t.worker == 1) gpuMin = std::min(gpuMin, t.estimate);
      if (t.worker == 0) cpuMax = std::max(cpuMax, t.estimate);
    }
    EXPECT_EQ(workers, (std::set<int>{0, 1})) << "both sides rendered";
    EXPECT_GE(gpuMin, cpuMax) << "the GPU took the big tasks, the CPU the small ones";
    EXPECT_GT(hybrid.gpuRate(), 0.0);
    EXPECT_GT(hybrid.cpuRate(), 0.0);
  }
}

TEST(Backends, AutoIsCudaWhereThereIsADeviceElseCpu) {
  const bool cuda = rm::unavailableReason(rm::Backend::Cuda).empty();
  EXPECT_EQ(rm::resolveBackend(rm::Backend::Auto), cuda ? rm::Backend::Cuda : rm::Backend::Cpu);
  if (!cuda) {
    EXPECT_THROW(rm::makeRenderer(rm::Backend::Cuda, 1), rm::BackendUnavailable);
    EXPECT_THROW(rm::makeRenderer(rm::Backend::Hybrid, 1), rm::BackendUnavailable);
    EXPECT_FALSE(rm::unavailableReason(rm::Backend::Hybrid).empty());
  }
  EXPECT_STREQ(rm::makeRenderer(rm::Backend::CudaEmulated, 1)->name(), "cuda-emulated");
}

}  // namespace
