// The engine's own contracts: jobs are validated, films merge only what fits, tasks are planned as
// the job says, and the frame-sequence driver renders what single jobs render, prepares frame
// n + 1 while frame n renders and splits frames by the costs measured on earlier ones.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "assets/texture_store.h"
#include "backends/backends.h"
#include "cluster/cluster_render.h"
#include "cluster/transport.h"
#include "engine/field.h"
#include "engine/sequence.h"
#include "engine/tasks.h"
#include "film_compare.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

std::shared_ptr<rm::CompiledScene> smallScene(int w = 32, int h = 24, int spp = 2) {
  return rm::test::smallDefaultScene(w, h, spp);
}

using rm::test::differingPixels;

void expectInvalid(const rm::RenderJob& job, const std::string& words) {
  try {
    rm::validateJob(job);
    ADD_FAILURE() << "expected the job to be refused (" << words << ")";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(RenderJob, ValidationNamesWhatIsWrong) {
  rm::RenderJob job;
  expectInvalid(job, "no scene");
  job = rm::wholeImageJob(smallScene());
  EXPECT_NO_THROW(rm::validateJob(job));
  job.region = {0, 0, 33, 24};
  expectInvalid(job, "outside the 32x24 image");
  job.region = {8, 8, 16, 16};
  job.tasks = {{{0, 0, 8, 8}, 0.0}};
  expectInvalid(job, "outside the region");
  job.tasks.clear();
  job.samples = {1, 1};
  expectInvalid(job, "sample range [1, 1)");
  job.samples = {0, 3};
  expectInvalid(job, "the scene's 2 samples per pixel");
  job.samples = {};
  const rm::FilmRegion small(32, 24, {8, 8, 12, 12});
  EXPECT_THROW(rm::validateJob(job, small), std::invalid_argument);
  EXPECT_NO_THROW(rm::validateJob(job, rm::FilmRegion(32, 24)));
  // A renderer refuses a film that does not hold the job's region.
  rm::FilmRegion wrong(32, 24, {0, 0, 8, 8});
  EXPECT_THROW(rm::makeRenderer(rm::Backend::Cpu, 1)->render(job, wrong), std::invalid_argument);
}

// A renderer that cannot render films with passes, as a backend with a limit says so.
class NoPassesRenderer final : public rm::Renderer {
 public:
  const char* name() const override { return "no-passes"; }
  int threads() const override { return 1; }
  std::optional<std::string> refuses(const rm::RenderJob&,
                                     const rm::FilmRegion& film) const override {
    if (film.hasPasses()) return std::string("passes are not kept here; render without them");
    return std::nullopt;
  }
  rm::RenderStats render(const rm::RenderJob& job, rm::FilmRegion& film,
                         const rm::RenderControl& = {}) override {
    rm::checkJob(*this, job, film);
    ++rendered;
    return {};
  }
  int rendered = 0;
};

TEST(Renderer, ALimitIsStatedByTheRendererAndStopsTheJobBeforeAnyWork) {
  NoPassesRenderer r;
  const auto scene = smallScene(8, 8, 1);
  scene->settings.passes = 1;
  const rm::RenderJob job = rm::wholeImageJob(scene);
  rm::FilmRegion film = rm::filmFor(job);
  try {
    r.render(job, film);
    ADD_FAILURE() << "the job was rendered";
  } catch (const rm::UnsupportedJob& e) {
    EXPECT_EQ(std::string(e.what()), "no-passes: passes are not kept here; render without them");
  }
  EXPECT_EQ(r.rendered, 0);
  rm::FilmRegion plain(8, 8);
  EXPECT_NO_THROW(r.render(job, plain));
  EXPECT_EQ(r.rendered, 1);
  // A cluster renderer answers with its local renderer's limits (and the protocol's).
  std::vector<std::unique_ptr<rm::cluster::Transport>> t = rm::cluster::localCluster(1);
  rm::cluster::ClusterRenderer cluster(*t[0], std::make_unique<NoPassesRenderer>());
  ASSERT_TRUE(cluster.refuses(job, film).has_value());
  EXPECT_FALSE(cluster.refuses(job, plain).has_value());
  EXPECT_THROW(cluster.render(job, film), rm::UnsupportedJob);
  // The built-in backends keep passes.
  for (rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar})
    EXPECT_FALSE(rm::makeRenderer(b, 1)->refuses(job, film).has_value());
}

TEST(Assets, TexelsAreKeptOncePerContentAndFoundByTheirId) {
  const auto a = rm::assets::keepTexels(2, 1, 3, {1, 2, 3, 4, 5, 6});
  const auto b = rm::assets::keepTexels(2, 1, 3, {1, 2, 3, 4, 5, 6});
  const auto c = rm::assets::keepTexels(2, 1, 3, {1, 2, 3, 4, 5, 7});
  const auto d = rm::assets::keepTexels(1, 2, 3, {1, 2, 3, 4, 5, 6});  // another shape
  EXPECT_EQ(a, b);
  EXPECT_NE(a->id, c->id);
  EXPECT_NE(a->id, d->id);
  EXPECT_NE(a->id, 0u);
  EXPECT_EQ(rm::assets::findTexels(c->id), c);
  EXPECT_EQ(rm::assets::findTexels(a->id ^ c->id ^ d->id ^ 1), nullptr);
  EXPECT_THROW(rm::assets::keepTexels(2, 2, 3, {1, 2, 3}), std::invalid_argument);
}

TEST(RenderJob, PlanTasksCoversTheRegionOrKeepsTheJobsTasks) {
  rm::RenderJob job = rm::wholeImageJob(smallScene());
  job.region = {5, 3, 29, 21};
  for (const rm::schedule::Strategy s : rm::schedule::allStrategies()) {
    SCOPED_TRACE(rm::schedule::strategyName(s));
    job.decompose.strategy = s;
    job.decompose.tileSize = 7;
    std::vector<int> covered(32 * 24, 0);
    for (const rm::schedule::Task& t : rm::planTasks(job, 2))
      for (int y = t.rect.y0; y < t.rect.y1; ++y)
        for (int x = t.rect.x0; x < t.rect.x1; ++x) ++covered[y * 32 + x];
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x) {
        const bool inside = x >= 5 && x < 29 && y >= 3 && y < 21;
        ASSERT_EQ(covered[y * 32 + x], inside ? 1 : 0) << x << ", " << y;
      }
  }
  job.tasks = {{{5, 3, 10, 10}, 1.5}};
  const auto tasks = rm::planTasks(job, 2);
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].rect, (rm::schedule::Rect{5, 3, 10, 10}));
}

TEST(FilmRegion, MergeRefusesWhatDoesNotFit) {
  rm::FilmRegion whole(16, 8), part(16, 8, {4, 0, 12, 8}), other(8, 8);
  EXPECT_NO_THROW(whole.merge(part));
  EXPECT_THROW(part.merge(whole), std::invalid_argument);
  EXPECT_THROW(whole.merge(other), std::invalid_argument);
  EXPECT_THROW(rm::FilmRegion(16, 8, {0, 0, 17, 8}), std::invalid_argument);
  EXPECT_THROW(rm::FilmRegion(16, 8, {3, 3, 3, 5}), std::invalid_argument);
}

// The pipeline's last stage: a sample that is not finite is counted and drawn black, so NaN never
// reaches a pixel (raymarch render then exits with status 4 unless --allow-non-finite).
TEST(FilmRegion, NonFiniteSamplesAreCountedAndDrawnBlack) {
  rm::FilmPixel p = rm::emptyFilmPixel();
  rm::RayCounters c{};
  rm::SampleResult<float> s{};
  s.color = rm::Vec3f(NAN, 1.0f, 1.0f);
  s.normal = rm::Vec3f(0.0f, 0.0f, INFINITY);
  s.hit = true;
  rm::addSample(p, 0, s, c);
  s.color = rm::Vec3f(0.5f, INFINITY, 0.5f);
  rm::addSample(p, 1, s, c);
  EXPECT_EQ(c.nonFinite, 2u);
  const rm::PixelResult r = rm::resolvePixel(p);
  EXPECT_EQ(r.color.x, 0.0f);
  EXPECT_EQ(r.color.y, 0.0f);
  EXPECT_EQ(r.normal.z, 0.0f);  // a non-finite normal is dropped too
  EXPECT_EQ(r.alpha, 1.0f);
}

TEST(FilmRegion, AnEmptyPixelResolvesToBlackAndEscaped) {
  const rm::FilmRegion film(2, 2);
  const rm::PixelResult p = film.pixel(1, 1);
  EXPECT_EQ(p.color.x, 0.0f);
  EXPECT_EQ(p.alpha, 0.0f);
  EXPECT_EQ(p.depth, INFINITY);
}

// A scene that changes with time: the camera orbits the bulb, a little per frame.
std::shared_ptr<rm::CompiledScene> orbitScene(double time, int delayMs = 0) {
  if (delayMs) std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
  rm::Scene sc = rm::test::shrunk(rm::defaultScene(), 40, 30, 1);
  const float a = static_cast<float>(time);  // radians
  sc.camera.position = rm::Vec3f(3.0f * std::sin(a), -3.0f * std::cos(a), 1.0f);
  sc.camera.forward = rm::normalize(rm::Vec3f(0.0f) - sc.camera.position);
  return rm::compileScene(sc);
}

rm::SequenceSpec orbitSpec(bool pipelined, int delayMs = 0) {
  rm::SequenceSpec spec;
  spec.first = 3;
  spec.last = 9;
  spec.step = 2;
  spec.fps = 4.0;
  spec.sceneAt = [delayMs](int, double t) { return orbitScene(t, delayMs); };
  spec.base.decompose.strategy = rm::schedule::Strategy::Recursive;
  spec.pipelined = pipelined;
  return spec;
}

// The distance field at arbitrary points (the Python package's Scene.distance): the packet path
// gives the per-point reference's numbers for every example, and a sphere its closed form.
TEST(DistanceField, PacketsGiveTheReferenceNumbersAndASphereItsClosedForm) {
  std::vector<float> x, y, z;
  uint32_t s = 12345;
  auto next = [&s] { return (s = s * 1664525u + 1013904223u) / 4294967296.0f * 6.0f - 3.0f; };
  for (int i = 0; i < 1001; ++i) x.push_back(next()), y.push_back(next()), z.push_back(next());
  const size_t n = x.size();
  for (const char* name :
       {"mandelbulb", "menger", "mandelbox", "quaternion_julia", "csg", "repetition"}) {
    SCOPED_TRACE(name);
    const rm::Scene scene = rm::loadScene(
        (rm::test::sourceDir() / "examples" / (std::string(name) + ".yaml")).string());
    const auto c = rm::compileScene(scene);
    std::vector<float> packets(n), reference(n), oneThread(n);
    rm::distanceField(c->program, x.data(), y.data(), z.data(), n, packets.data());
    rm::distanceField(c->program, x.data(), y.data(), z.data(), n, oneThread.data(), 1);
    rm::distanceFieldScalar(c->program, x.data(), y.data(), z.data(), n, reference.data());
    EXPECT_EQ(std::memcmp(packets.data(), reference.data(), n * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(oneThread.data(), reference.data(), n * sizeof(float)), 0);
  }
  const auto sphere = rm::compileScene(rm::parseScene("object: {sphere: {radius: 1.5}}", "<test>"));
  std::vector<float> d(n);
  rm::distanceField(sphere->program, x.data(), y.data(), z.data(), n, d.data());
  for (size_t i = 0; i < n; ++i)
    ASSERT_NEAR(d[i], std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]) - 1.5f, 2e-6f) << i;
}

TEST(Sequence, AResumedSequenceRendersTheFramesNotFinishedInOrder) {
  const std::vector<int> frames = {7, 0, 2, 4, 6};
  EXPECT_EQ(rm::framesLeft(frames, [](int f) { return f % 4 == 0; }), (std::vector<int>{7, 2, 6}));
  EXPECT_EQ(rm::framesLeft(frames, [](int) { return false; }), frames);
  EXPECT_TRUE(rm::framesLeft(frames, [](int) { return true; }).empty());
}

TEST(Sequence, FramesAreWhatSingleJobsOfTheirTimesRender) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  for (const bool pipelined : {true, false}) {
    SCOPED_TRACE(pipelined ? "pipelined" : "one after another");
    std::vector<int> seen;
    const auto frames = rm::renderSequence(
        *renderer, orbitSpec(pipelined), [&](const rm::FrameStats& f, const rm::FilmRegion& film) {
          seen.push_back(f.frame);
          EXPECT_DOUBLE_EQ(f.time, f.frame / 4.0);
          rm::RenderJob single = rm::wholeImageJob(orbitScene(f.time));
          rm::FilmRegion want = rm::filmFor(single);
          renderer->render(single, want);
          EXPECT_EQ(differingPixels(film, want), 0) << "frame " << f.frame;
        });
    EXPECT_EQ(seen, (std::vector<int>{3, 5, 7, 9}));
    ASSERT_EQ(frames.size(), 4u);
  }
}

// Every frame after the first is split by the costs measured on the frame before it, with the
// pipeline or without; the first has only sampled estimates.
TEST(Sequence, FramesAreSplitByThePreviousFramesMeasuredCosts) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  for (const bool pipelined : {true, false}) {
    SCOPED_TRACE(pipelined ? "pipelined" : "one after another");
    const rm::SequenceSpec spec = orbitSpec(pipelined);
    const auto frames = rm::renderSequence(*renderer, spec, {});
    ASSERT_EQ(frames.size(), 4u);
    EXPECT_EQ(frames[0].costsFrom, -1);
    for (int k = 1; k < 4; ++k) {
      SCOPED_TRACE("frame " + std::to_string(frames[k].frame));
      const rm::FrameStats& source = frames[k - 1];
      ASSERT_EQ(frames[k].costsFrom, source.frame);
      // The same split, recomputed from that frame's measured task times.
      const auto want = rm::schedule::decompose(
          rm::schedule::Rect{0, 0, 40, 30}, spec.base.decompose,
          rm::schedule::estimatorFromMeasured(rm::measuredTasks(source.render)));
      ASSERT_EQ(frames[k].render.tasks.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) {
        EXPECT_EQ(frames[k].render.tasks[i].rect, want[i].rect);
        EXPECT_DOUBLE_EQ(frames[k].render.tasks[i].estimate, want[i].estimate);
      }
    }
  }
  // Without reuse, every frame has sampled estimates.
  rm::SequenceSpec sampled = orbitSpec(true);
  sampled.reuseMeasuredCosts = false;
  for (const rm::FrameStats& f : rm::renderSequence(*renderer, sampled, {}))
    EXPECT_EQ(f.costsFrom, -1);
}

// A renderer that, with the pipeline on, holds each frame's render until the next frame's
// preparation has begun (sceneAt was called for it), so that the two provably run at once
// whatever the machine's load; then renders with the real CPU renderer.
class WaitForNextPreparation final : public rm::Renderer {
 public:
  explicit WaitForNextPreparation(int lastFrame)
      : last_(lastFrame), cpu_(rm::makeRenderer(rm::Backend::Cpu, 1)) {}
  const char* name() const override { return "wait"; }
  int threads() const override { return 1; }
  rm::RenderStats render(const rm::RenderJob& job, rm::FilmRegion& film,
                         const rm::RenderControl& control) override {
    if (job.frame < last_) {
      std::unique_lock lock(mutex_);
      started_.wait_for(lock, std::chrono::seconds(10), [&] { return preparing_ > job.frame; });
    }
    return cpu_->render(job, film, control);
  }
  void preparing(int frame) {
    {
      std::lock_guard lock(mutex_);
      preparing_ = frame;
    }
    started_.notify_all();
  }

 private:
  int last_;
  std::unique_ptr<rm::Renderer> cpu_;
  std::mutex mutex_;
  std::condition_variable started_;
  int preparing_ = -1;
};

// With the pipeline, frame n + 1's preparation (slowed down here to 40 ms) runs while frame n
// renders, and the statistics say so; without it, it does not.
TEST(Sequence, PreparationOverlapsTheRenderOfThePreviousFrame) {
  for (const bool pipelined : {true, false}) {
    SCOPED_TRACE(pipelined ? "pipelined" : "one after another");
    rm::SequenceSpec spec = orbitSpec(pipelined);
    WaitForNextPreparation renderer(pipelined ? spec.last : spec.first - 1);
    spec.sceneAt = [&renderer](int frame, double t) {
      renderer.preparing(frame);
      return orbitScene(t, 40);
    };
    const auto frames = rm::renderSequence(renderer, spec, {});
    ASSERT_EQ(frames.size(), 4u);
    for (size_t k = 0; k < frames.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(frames[k].frame));
      EXPECT_GE(frames[k].prepareSeconds, 0.04);
      if (pipelined && k > 0) {
        EXPECT_GT(frames[k].overlapSeconds, 0.0);
        EXPECT_LE(frames[k].overlapSeconds, frames[k].prepareSeconds);
      } else {
        EXPECT_EQ(frames[k].overlapSeconds, 0.0);
      }
    }
  }
}

TEST(Sequence, StrategiesWithoutCostsSayTheyUseNone) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  rm::SequenceSpec spec = orbitSpec(true);
  spec.base.decompose.strategy = rm::schedule::Strategy::Dynamic;
  for (const rm::FrameStats& f : rm::renderSequence(*renderer, spec, {}))
    EXPECT_EQ(f.costsFrom, -2);
}

TEST(Sequence, ProgressCoversTheWholeSequenceAndCancelStopsIt) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 1);
  std::vector<double> progress;
  rm::RenderControl control;
  control.progress = [&](double f) { progress.push_back(f); };
  rm::renderSequence(*renderer, orbitSpec(true), {}, control);
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  std::atomic<bool> cancel{false};
  rm::RenderControl stop;
  stop.cancel = &cancel;
  int rendered = 0;
  const auto frames = rm::renderSequence(
      *renderer, orbitSpec(true),
      [&](const rm::FrameStats&, const rm::FilmRegion&) {
        ++rendered;
        cancel = true;
      },
      stop);
  EXPECT_EQ(rendered, 1);
  EXPECT_EQ(frames.size(), 1u);
}

}  // namespace
