// Cluster rendering in one process: ranks as threads over the in-process transport, the same
// queue and workers as under MPI. Images are bit-identical to a single-process render for every
// decomposition and rank count; a failing or silent rank ends the job with its rank and host named.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>

#include "backends/backends.h"
#include "cluster/checkpoint.h"
#include "cluster/cluster_render.h"
#include "cluster/protocol.h"
#include "engine/sequence.h"
#include "engine/still.h"
#include "film_compare.h"
#include "io/image_output.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

using namespace rm;
using namespace rm::cluster;

std::shared_ptr<CompiledScene> small(const std::string& name, int w = 48, int h = 40, int spp = 2) {
  return compileScene(test::shrunk(loadScene(test::examplePath(name).string()), w, h, spp));
}

// Renders job on `ranks` in-process ranks (rank 0 keeps the queue and renders too).
ClusterStats renderLocally(const RenderJob& job, FilmRegion& film, int ranks,
                           const ClusterOptions& options = {}) {
  std::vector<std::unique_ptr<Transport>> t = localCluster(ranks);
  std::vector<std::thread> workers;
  for (int r = 1; r < ranks; ++r)
    workers.emplace_back([&, r] {
      const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
      serveTasks(*t[static_cast<size_t>(r)], *cpu, 30.0);
    });
  const std::unique_ptr<Renderer> cpu0 = makeRenderer(Backend::Cpu, 1);
  ClusterStats s;
  try {
    s = renderOnCluster(*t[0], *cpu0, job, film, options);
  } catch (...) {
    stopWorkers(*t[0]);
    for (std::thread& w : workers) w.join();
    throw;
  }
  stopWorkers(*t[0]);
  for (std::thread& w : workers) w.join();
  return s;
}

TEST(ClusterProtocol, TasksAndResultsRoundTripAndMalformedBytesAreRefused) {
  const TaskMessage t{2, 7, {4, 8, 20, 24}, 0.5};
  const TaskMessage u = decodeTask(encodeTask(t));
  EXPECT_EQ(u.job, 2);
  EXPECT_EQ(u.id, 7);
  EXPECT_EQ(u.rect, t.rect);
  EXPECT_EQ(u.estimate, 0.5);
  EXPECT_THROW(decodeTask({1, 2, 3}), ClusterError);

  JobMessage j;
  j.job = 5;
  j.samples = {1, 3};
  j.tileSize = 12;
  j.scene = small("mandelbulb");
  const JobMessage k = decodeJob(encodeJob(j));
  EXPECT_EQ(k.job, 5);
  EXPECT_EQ(k.samples.begin, 1);
  EXPECT_EQ(k.samples.end, 3);
  EXPECT_EQ(k.tileSize, 12);
  EXPECT_EQ(std::memcmp(k.scene.get(), j.scene.get(), sizeof(CompiledScene)), 0);
  EXPECT_THROW(decodeJob({1, 2, 3}), ClusterError);

  ResultMessage r;
  r.job = 5;
  r.id = 3;
  r.start = 1.0;
  r.end = 2.5;
  r.counters.primaryEvals = 42;
  r.film = FilmRegion(64, 48, {8, 4, 12, 6});
  r.film.at(9, 5).color[1] = 0.25;
  r.film.at(9, 5).weight = 2;
  std::vector<uint8_t> bytes = encodeResult(r);
  const ResultMessage back = decodeResult(bytes, 64, 48);
  EXPECT_EQ(back.id, 3);
  EXPECT_EQ(back.end, 2.5);
  EXPECT_EQ(back.counters.primaryEvals, 42u);
  EXPECT_EQ(back.film.rect(), r.film.rect());
  EXPECT_EQ(rm::test::differingPixels(back.film, r.film), 0);
  EXPECT_THROW(decodeResult(bytes, 10, 10), ClusterError);  // outside a smaller image
  bytes.pop_back();
  EXPECT_THROW(decodeResult(bytes, 64, 48), ClusterError);  // truncated
}

// A film whose columns need every code of the packed form: one value, bytes, 16-bit counts,
// floats held in doubles, and values only their own type holds (0.1, -0, NaN, infinity).
FilmRegion awkwardFilm() {
  FilmRegion f(64, 48, {3, 5, 40, 28});  // 851 pixels: more than one chunk, and a partial one
  int i = 0;
  for (int y = 5; y < 28; ++y)
    for (int x = 3; x < 40; ++x, ++i) {
      FilmPixel& p = f.at(x, y);
      p.color[0] = static_cast<float>(i) * 0.37f;   // exact in float
      p.color[1] = i == 400 ? 0.1 : 0.5 * (i % 7);  // one value that is not
      p.color[2] = i == 17 ? -0.0 : 0.0;            // -0 must stay -0
      p.steps = (i * 97) % 60000;                   // 16-bit counts
      p.weight = 4.0f;                              // one value
      p.hits = static_cast<float>(i % 5);           // bytes
      p.firstSample = i % 3 ? 0 : kNoSample;
      p.depth = i % 11 == 0 ? INFINITY : (i == 5 ? NAN : 0.01f * i);
      p.normal[0] = 1.0f / (1 + i), p.normal[1] = -0.5f, p.normal[2] = i == 9 ? -0.0f : 0.0f;
      p.iterations = 0.25f * (i % 40);
    }
  return f;
}

TEST(ClusterProtocol, PackedFilmsGiveBackEveryBitAndLeaveOutWhatTheOutputDoesNotUse) {
  ResultMessage r;
  r.job = 1;
  r.id = 2;
  r.film = awkwardFilm();
  const std::vector<uint8_t> bytes = encodeResult(r);
  EXPECT_LT(bytes.size(), 851 * sizeof(FilmPixel));
  const ResultMessage back = decodeResult(bytes, 64, 48);
  EXPECT_EQ(rm::test::differingPixels(back.film, r.film), 0);
  // Merged straight into a film, as the queue does: the same as merging the decoded film.
  FilmRegion whole(64, 48), viaFilm(64, 48);
  whole.at(3, 5).color[0] = 1.0;  // pixels already there add up
  viaFilm.at(3, 5).color[0] = 1.0;
  const ResultHead head = mergeResult(bytes, whole);
  viaFilm.merge(back.film);
  EXPECT_EQ(head.rect, r.film.rect());
  EXPECT_EQ(head.id, 2);
  EXPECT_EQ(rm::test::differingPixels(whole, viaFilm), 0);
  FilmRegion tooSmall(64, 48, {0, 0, 20, 20});
  EXPECT_THROW(mergeResult(bytes, tooSmall), ClusterError);

  // Without the auxiliary fields: colour, weight and hits exact, the rest an empty pixel's.
  const ResultMessage lean = decodeResult(encodeResult(r, false), 64, 48);
  const FilmPixel empty = emptyFilmPixel();
  int wrong = 0;
  for (int y = 5; y < 28; ++y)
    for (int x = 3; x < 40; ++x) {
      const FilmPixel &a = lean.film.at(x, y), &b = r.film.at(x, y);
      wrong += std::memcmp(a.color, b.color, sizeof a.color) != 0 || a.weight != b.weight ||
               a.hits != b.hits || a.firstSample != empty.firstSample || a.steps != 0.0 ||
               !std::isinf(a.depth) || a.normal[0] != 0.0f || a.iterations != 0.0f;
    }
  EXPECT_EQ(wrong, 0);

  // Malformed: an unknown column code, bytes left over, bytes missing.
  std::vector<uint8_t> bad = bytes;
  bad.push_back(0);
  EXPECT_THROW(decodeResult(bad, 64, 48), ClusterError);
  bad = bytes;
  bad.resize(bad.size() - 3);
  EXPECT_THROW(decodeResult(bad, 64, 48), ClusterError);
  EXPECT_THROW(mergeResult(bad, whole), ClusterError);
  // A one-pixel film: every column is one value, so the message ends with the 12 fields' codes
  // and values (4 doubles, 8 four-byte fields); an unknown code in the first is refused.
  ResultMessage one;
  one.film = FilmRegion(64, 48, {1, 1, 2, 2});
  bad = encodeResult(one);
  ASSERT_NO_THROW(decodeResult(bad, 64, 48));
  const size_t firstCode = bad.size() - 12 - (4 * 8 + 8 * 4);
  EXPECT_EQ(bad[firstCode], 1);  // one value
  bad[firstCode] = 0xee;
  EXPECT_THROW(decodeResult(bad, 64, 48), ClusterError);
}

TEST(ClusterProtocol, AOneSampleFrameForAPngTravelsInUnderAQuarterOfItsFilm) {
  const auto scene = small("mandelbulb", 64, 64);
  RenderJob job = wholeImageJob(scene);
  job.samples = {0, 1};
  FilmRegion film = filmFor(job);
  makeRenderer(Backend::Cpu, 1)->render(job, film);
  ResultMessage r;
  r.film = film;
  const size_t lean = encodeResult(r, false).size(), full = encodeResult(r).size();
  const size_t raw = film.width() * film.height() * sizeof(FilmPixel);
  EXPECT_LT(lean, raw / 4);  // colour in floats, alpha in bytes, weight one value
  EXPECT_LT(full, raw * 2 / 3);
  EXPECT_EQ(rm::test::differingPixels(decodeResult(encodeResult(r), 64, 64).film, film), 0);
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// What a rank sends for a PNG, each pixel collapsed to its mean: the PNG has the same bytes (8 and
// 16 bits, with and without alpha), for 16 samples a pixel with depth of field.
TEST(ClusterProtocol, CollapsedFilmsWriteTheSamePng) {
  const auto scene = small("depth_of_field", 40, 32, 16);
  RenderJob job = wholeImageJob(scene);
  FilmRegion film = filmFor(job);
  makeRenderer(Backend::Cpu, 1)->render(job, film);
  ResultMessage r;
  r.film = film;
  r.film.collapseSamples();
  const FilmRegion lean = decodeResult(encodeResult(r, false), 40, 32).film;
  EXPECT_GT(rm::test::differingPixels(lean, film), 0);  // the sums are not what travelled
  const std::string dir = ::testing::TempDir();
  int compared = 0;
  for (int bits : {8, 16})
    for (bool alpha : {false, true}) {
      io::ImageOptions o;
      o.bitDepth = bits;
      o.alpha = alpha;
      o.display.gamma = 2.2f;
      io::writeImage(dir + "/full.png", film, o);
      io::writeImage(dir + "/lean.png", lean, o);
      EXPECT_EQ(fileBytes(dir + "/full.png"), fileBytes(dir + "/lean.png"))
          << bits << " bits, alpha " << alpha;
      ++compared;
    }
  EXPECT_EQ(compared, 4);
  // And the encoded size: colour and coverage in floats (bytes where every pixel is covered or
  // not), weight one value.
  EXPECT_LE(encodeResult(r, false).size(), 40u * 32u * 16u + 256u);
}

TEST(ClusterRender, EveryStrategyAndRankCountGivesTheSingleProcessImage) {
  for (const char* name : {"mandelbulb", "depth_of_field"}) {
    SCOPED_TRACE(name);
    const auto scene = small(name);
    const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 2);
    const RenderJob single = wholeImageJob(scene);
    FilmRegion want = filmFor(single);
    cpu->render(single, want);
    for (schedule::Strategy st : schedule::allStrategies())
      for (int ranks : {1, 2, 3}) {
        SCOPED_TRACE(std::string(schedule::strategyName(st)) + " on " + std::to_string(ranks));
        schedule::DecomposeOptions d;
        d.strategy = st;
        d.tileSize = 16;
        d.uniformGrid = 3;
        const RenderJob job = wholeImageJob(scene, d);
        FilmRegion got = filmFor(job);
        const ClusterStats s = renderLocally(job, got, ranks);
        EXPECT_EQ(rm::test::differingPixels(got, want), 0);
        int tasks = 0;
        for (const RankStats& r : s.ranks) tasks += r.tasks;
        EXPECT_EQ(tasks, static_cast<int>(s.render.tasks.size()));
        for (const TaskRecord& t : s.render.tasks) EXPECT_TRUE(t.done);
        EXPECT_EQ(s.render.counters.primaryRays, 48u * 40u * 2u);
      }
  }
}

// An environment map's texels travel to each rank with its first job, and the passes come back
// with every task: the single-process film, passes included, on 2 and 3 ranks.
TEST(ClusterRender, MapsAndPassesGiveTheSingleProcessFilm) {
  for (const char* name : {"studio", "materials"}) {
    SCOPED_TRACE(name);
    const auto scene = small(name, 40, 32, 2);
    scene->settings.passes = 1;
    const RenderJob job = wholeImageJob(scene);
    FilmRegion want = filmFor(job);
    ASSERT_TRUE(want.hasPasses());
    makeRenderer(Backend::Cpu, 2)->render(job, want);
    for (int ranks : {2, 3}) {
      FilmRegion got = filmFor(job);
      renderLocally(job, got, ranks);
      EXPECT_EQ(rm::test::differingPixels(got, want), 0) << ranks << " ranks";
    }
  }
}

TEST(ClusterProtocol, AJobBringsTheTexelsItNeedsAndNamesThoseItLacks) {
  JobMessage j;
  j.job = 3;
  j.scene = small("studio", 16, 8, 1);
  ASSERT_NE(j.scene->env.mapAsset, 0u);
  // The texels come along: the decoded scene reads this process's copy of them.
  j.texels = {assets::findTexels(j.scene->env.mapAsset)};
  const std::vector<uint8_t> with = encodeJob(j);
  const JobMessage back = decodeJob(with);
  EXPECT_EQ(back.scene->env.mapTexels, j.texels[0]->values.data());
  // A scene naming an asset that neither came nor is kept here is refused, naming it.
  auto unknown = std::make_shared<CompiledScene>(*j.scene);
  unknown->env.mapAsset ^= 0x5a5a5a5a5a5a5a5aull;
  j.scene = unknown;
  j.texels.clear();
  try {
    decodeJob(encodeJob(j));
    ADD_FAILURE() << "a job whose map did not come was accepted";
  } catch (const ClusterError& e) {
    EXPECT_NE(std::string(e.what()).find("not loaded in this process"), std::string::npos)
        << e.what();
  }
  // Texels whose content is not their id (damaged on the way) are refused.
  std::vector<uint8_t> damaged = with;
  damaged[damaged.size() - 5] ^= 0x40;
  EXPECT_THROW(decodeJob(damaged), ClusterError);
  damaged = with;
  damaged.resize(damaged.size() - 4);
  EXPECT_THROW(decodeJob(damaged), ClusterError);
}

TEST(ClusterProtocol, PassFilmsTravelBitForBit) {
  const auto scene = small("materials", 24, 16, 2);
  scene->settings.passes = 1;
  const RenderJob job = wholeImageJob(scene);
  ResultMessage r;
  r.film = filmFor(job);
  makeRenderer(Backend::Cpu, 1)->render(job, r.film);
  const std::vector<uint8_t> bytes = encodeResult(r);
  const ResultMessage back = decodeResult(bytes, 24, 16);
  ASSERT_TRUE(back.film.hasPasses());
  EXPECT_EQ(rm::test::differingPixels(back.film, r.film), 0);
  FilmRegion merged = filmFor(job);
  mergeResult(bytes, merged);
  EXPECT_EQ(rm::test::differingPixels(merged, r.film), 0);
  // A result with passes for a film without them (and the reverse) is refused.
  FilmRegion plain(24, 16);
  EXPECT_THROW(mergeResult(bytes, plain), ClusterError);
  std::vector<uint8_t> cut = bytes;
  cut.resize(cut.size() - 1);
  EXPECT_THROW(decodeResult(cut, 24, 16), ClusterError);
}

// In-process ranks whose workers (ranks 1..) serve tasks on one CPU thread each until the object
// goes: t[0] is rank 0's transport, for a ClusterRenderer.
struct ServingRanks {
  std::vector<std::unique_ptr<Transport>> t;
  std::vector<std::thread> workers;
  explicit ServingRanks(int ranks) : t(localCluster(ranks)) {
    for (int r = 1; r < ranks; ++r)
      workers.emplace_back([this, r] {
        const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
        serveTasks(*t[static_cast<size_t>(r)], *cpu, 30.0);
      });
  }
  ~ServingRanks() {
    stopWorkers(*t[0]);
    for (std::thread& w : workers) w.join();
  }
};

// The same workers serve job after job (a sequence's frames through the engine's sequence driver,
// sample ranges): every frame is the single-process one.
TEST(ClusterRender, ASequenceOnTheClusterRendererGivesTheSingleProcessFrames) {
  ServingRanks ranks(3);
  std::vector<std::unique_ptr<Transport>>& t = ranks.t;
  ClusterRenderer cluster(*t[0], makeRenderer(Backend::Cpu, 1));
  const std::unique_ptr<Renderer> single = makeRenderer(Backend::Cpu, 2);
  const std::string path = (rm::test::sourceDir() / "examples" / "mandelbulb.yaml").string();
  SequenceSpec spec;
  spec.first = 0;
  spec.last = 3;
  spec.sceneAt = [&](int frame, double) -> std::shared_ptr<const CompiledScene> {
    Scene s = loadScene(path, {{"object.mandelbulb.power", std::to_string(6 + frame), "t"},
                               {"render.width", "40", "t"},
                               {"render.height", "32", "t"}});
    return compileScene(s);
  };
  spec.base.decompose.strategy = schedule::Strategy::Guided;
  spec.base.decompose.tileSize = 8;
  std::vector<FilmRegion> got, want;
  renderSequence(cluster, spec, [&](const FrameStats&, const FilmRegion& f) { got.push_back(f); });
  renderSequence(*single, spec, [&](const FrameStats&, const FilmRegion& f) { want.push_back(f); });
  ASSERT_EQ(got.size(), 4u);
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(rm::test::differingPixels(got[i], want[i]), 0);
  EXPECT_EQ(cluster.lastRanks().size(), 3u);
  // A sample range of a job: the samples [1, 2) only.
  RenderJob part = wholeImageJob(spec.sceneAt(2, 0.0));
  part.samples = {1, 2};
  FilmRegion a = filmFor(part), b = filmFor(part);
  cluster.render(part, a);
  single->render(part, b);
  EXPECT_EQ(rm::test::differingPixels(a, b), 0);
}

// Adaptive sampling through the cluster renderer, for a PNG (films without auxiliary fields,
// collapsed only when a task holds all of a pixel's samples): the single-process film, bit for
// bit, so the ranks' rounds add up and the same blocks stop.
TEST(ClusterRender, AnAdaptiveStillGivesTheSingleProcessFilm) {
  ServingRanks ranks(3);
  std::vector<std::unique_ptr<Transport>>& t = ranks.t;
  ClusterOptions png;
  png.auxiliary = false;
  ClusterRenderer cluster(*t[0], makeRenderer(Backend::Cpu, 1), png);
  const auto scene = small("depth_of_field", 48, 40, 32);
  scene->settings.adaptive = 1;
  scene->settings.adaptiveNoise = 0.02f;
  const RenderJob job = wholeImageJob(scene);
  FilmRegion got = filmFor(job), want = filmFor(job);
  const StillResult r = renderStill(cluster, job, got, {});
  renderStill(*makeRenderer(Backend::Cpu, 2), job, want, {});
  int differing = 0;  // in what a PNG film keeps: the colour sums, samples and hits
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x) {
      const FilmPixel &a = got.at(x, y), &b = want.at(x, y);
      differing += std::memcmp(a.color, b.color, sizeof a.color) != 0 || a.weight != b.weight ||
                   a.hits != b.hits;
    }
  EXPECT_EQ(differing, 0);
  EXPECT_LT(r.stats.adaptive.meanSamples, 32.0);
  EXPECT_GT(r.stats.adaptive.most, 8);
}

// Messages of different tags keep no order under MPI: a task that arrives before its job waits.
TEST(ClusterRender, ATaskThatOvertakesItsJobWaitsForIt) {
  std::vector<std::unique_ptr<Transport>> t = localCluster(2);
  const auto scene = small("mandelbulb", 16, 16);
  JobMessage j;
  j.job = 9;
  j.samples = {0, -1};
  j.scene = scene;
  t[0]->send(1, kTagTask, encodeTask({9, 0, {0, 0, 16, 16}, 0.0}));
  t[0]->send(1, kTagJob, encodeJob(j));
  std::thread worker([&] {
    const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
    serveTasks(*t[1], *cpu, 30.0);
  });
  std::optional<Message> m = t[0]->receive({kTagResult, kTagError}, 30.0);
  stopWorkers(*t[0]);
  worker.join();
  ASSERT_TRUE(m);
  ASSERT_EQ(m->tag, kTagResult) << std::string(m->data.begin(), m->data.end());
  const ResultMessage r = decodeResult(m->data, 16, 16);
  const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
  const RenderJob whole = wholeImageJob(scene);
  FilmRegion want = filmFor(whole);
  cpu->render(whole, want);
  EXPECT_EQ(rm::test::differingPixels(r.film, want), 0);
}

// Frame-parallel: every frame is dealt once, to ranks as they become free; a rank's failure ends
// the sequence with its name.
TEST(ClusterFrames, EveryFrameIsRenderedOnceAndAFailureNamesItsRank) {
  for (bool fail : {false, true}) {
    std::vector<std::unique_ptr<Transport>> t = localCluster(3);
    std::mutex m;
    std::vector<int> rendered;
    auto handler = [&](const FrameMessage& f) {
      if (fail && f.frame == 5) throw std::runtime_error("the disk is full");
      std::lock_guard<std::mutex> lock(m);
      rendered.push_back(f.frame);
      FrameReport r;
      r.frame = f.frame;
      r.text = "frame " + std::to_string(f.frame);
      return r;
    };
    std::vector<std::thread> workers;
    for (int r = 1; r < 3; ++r)
      workers.emplace_back([&, r] {
        const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
        serveTasks(*t[static_cast<size_t>(r)], *cpu, 30.0, nullptr, handler);
      });
    const auto scene = small("mandelbulb", 8, 8);
    std::vector<int> frames;
    for (int f = 0; f < 12; ++f) frames.push_back(f);
    std::vector<int> reported, ranks;
    const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
    auto run = [&] {
      dealFrames(
          *t[0], frames,
          [&](int f) {
            return FrameMessage{f, f / 24.0, scene, {}};
          },
          *cpu, handler,
          [&](const FrameReport& r) {
            reported.push_back(r.frame);
            ranks.push_back(r.rank);
            EXPECT_EQ(r.text, "frame " + std::to_string(r.frame));
          },
          {}, nullptr);
    };
    if (fail) {
      try {
        run();
        ADD_FAILURE() << "no error";
      } catch (const ClusterError& e) {
        EXPECT_NE(std::string(e.what()).find("the disk is full"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("rank "), std::string::npos);
      }
    } else {
      run();
      std::sort(reported.begin(), reported.end());
      EXPECT_EQ(reported, frames);
      std::sort(rendered.begin(), rendered.end());
      EXPECT_EQ(rendered, frames);
    }
    stopWorkers(*t[0]);
    for (std::thread& w : workers) w.join();
  }
}

TEST(ClusterRender, ARankThatStopsAnsweringEndsTheJobWithItsName) {
  const auto scene = small("mandelbulb", 32, 32);
  const RenderJob job = wholeImageJob(scene);
  FilmRegion film = filmFor(job);
  std::vector<std::unique_ptr<Transport>> t = localCluster(2);  // rank 1 never answers
  const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
  ClusterOptions o;
  o.timeoutSeconds = 0.5;
  o.rankZeroRenders = false;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    renderOnCluster(*t[0], *cpu, job, film, o);
    FAIL() << "no error";
  } catch (const ClusterError& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 on local-1 sent nothing for"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(ClusterRender, AWorkersErrorReachesRankZero) {
  const auto scene = small("mandelbulb", 32, 32);
  const RenderJob job = wholeImageJob(scene);
  FilmRegion film = filmFor(job);
  std::vector<std::unique_ptr<Transport>> t = localCluster(2);
  // Rank 1 answers its first task with garbage.
  std::thread bad([&] {
    std::optional<Message> m = t[1]->receive({kTagTask}, 10.0);
    if (m) t[1]->send(0, kTagResult, {1, 2, 3, 4});
    t[1]->receive({kTagStop}, 10.0);
  });
  const std::unique_ptr<Renderer> cpu = makeRenderer(Backend::Cpu, 1);
  ClusterOptions o;
  o.rankZeroRenders = false;
  EXPECT_THROW(renderOnCluster(*t[0], *cpu, job, film, o), ClusterError);
  stopWorkers(*t[0]);
  bad.join();
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One task of the whole image, about `seconds` long on one thread of this build (its samples per
// pixel set from a small render's speed), so that a job cut short shows in the time.
RenderJob oneLongTask(double seconds) {
  const RenderJob probe = wholeImageJob(small("mandelbulb", 64, 64, 4));
  FilmRegion f = filmFor(probe);
  const auto t0 = std::chrono::steady_clock::now();
  makeRenderer(Backend::Cpu, 1)->render(probe, f, {});
  const double perSample = secondsSince(t0) / (64 * 64 * 4);
  const int spp = std::clamp(static_cast<int>(seconds / (320 * 320 * perSample)) + 1, 1, 4096);
  RenderJob job = wholeImageJob(small("mandelbulb", 320, 320, spp));
  job.tasks = {schedule::Task{jobRegion(job), 1.0}};
  return job;
}

// A worker rank serving on a thread, with `signal` as its interrupt flag.
std::thread serveOnThread(Transport& t, const std::atomic<bool>* signal) {
  return std::thread([&t, signal] { serveTasks(t, *makeRenderer(Backend::Cpu, 1), 30.0, signal); });
}

// `flag` set after `ms` milliseconds, as a signal handler would.
std::thread raiseLater(std::atomic<bool>& flag, int ms) {
  return std::thread([&flag, ms] {
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    flag = true;
  });
}

ClusterOptions workersOnly() {
  ClusterOptions o;
  o.rankZeroRenders = false;
  return o;
}

// A signal to one worker alone (its interrupt flag set mid-task): rank 0 hears of it and ends
// the job naming the rank, instead of waiting for ever for the task the worker dropped.
TEST(ClusterRender, ASignalToAWorkerEndsTheJobWithItsName) {
  const RenderJob job = oneLongTask(4.0);
  FilmRegion film = filmFor(job);
  std::vector<std::unique_ptr<Transport>> t = localCluster(2);
  std::atomic<bool> workerSignal{false};
  std::thread worker = serveOnThread(*t[1], &workerSignal);
  std::thread signal = raiseLater(workerSignal, 300);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    renderOnCluster(*t[0], *makeRenderer(Backend::Cpu, 1), job, film, workersOnly());
    ADD_FAILURE() << "no error";
  } catch (const ClusterError& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 on local-1: was stopped by a signal"),
              std::string::npos)
        << e.what();
  }
  EXPECT_LT(secondsSince(t0), 5.0);
  signal.join();
  stopWorkers(*t[0]);
  worker.join();
}

// A job interrupted on rank 0 (Ctrl-C, or another rank's failure) stops the task in hand on
// every rank at once: the workers do not render on for the rest of a long task.
TEST(ClusterRender, AnInterruptedJobStopsEveryRanksTaskAtOnce) {
  const RenderJob job = oneLongTask(4.0);  // the old behaviour: the worker rendered it all
  FilmRegion film = filmFor(job);
  std::vector<std::unique_ptr<Transport>> t = localCluster(2);
  std::thread worker = serveOnThread(*t[1], nullptr);
  std::atomic<bool> interrupt{false};
  RenderControl control;
  control.cancel = &interrupt;
  std::thread signal = raiseLater(interrupt, 200);
  const auto t0 = std::chrono::steady_clock::now();
  const ClusterStats s =
      renderOnCluster(*t[0], *makeRenderer(Backend::Cpu, 1), job, film, workersOnly(), control);
  EXPECT_TRUE(s.render.cancelled);
  stopWorkers(*t[0]);
  worker.join();  // the worker has stopped its task and served the stop
  EXPECT_LT(secondsSince(t0), 1.5);
  signal.join();
}

}  // namespace

// A checkpoint whose last record was cut short (a stopped run) and one damaged part way (bytes
// flipped in a middle record) both resume from the sound records before the fault, and tell the
// two apart: only the first is "a torn last record".
TEST(Checkpoint, ATornTailAndADamagedMiddleAreToldApart) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("raymarch_ckpt_" + std::to_string(::getpid())))
          .string();
  std::vector<schedule::Task> tasks;
  for (int i = 0; i < 4; ++i) tasks.push_back({schedule::Rect{i * 4, 0, i * 4 + 4, 4}, 1.0});
  {
    CheckpointWriter w(path, 42, tasks, false);
    for (int i = 0; i < 4; ++i) {
      FilmRegion f(16, 4, tasks[static_cast<size_t>(i)].rect);
      f.at(i * 4, 0).weight = 1.0f + static_cast<float>(i);
      w.record(i, f);
    }
  }
  std::ifstream in(path, std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), {});
  in.close();
  auto load = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    std::string why;
    auto l = loadCheckpoint(path, 42, 16, 4, &why);
    EXPECT_TRUE(l.has_value()) << why;
    return l ? *l : LoadedCheckpoint{};
  };
  const LoadedCheckpoint sound = load(whole);
  EXPECT_EQ(sound.done.size(), 4u);
  EXPECT_EQ(sound.ignoredBytes, 0u);
  const LoadedCheckpoint torn = load(whole.substr(0, whole.size() - 5));
  EXPECT_EQ(torn.done.size(), 3u);
  EXPECT_GT(torn.ignoredBytes, 0u);
  EXPECT_FALSE(torn.damaged);
  // A byte in the body of the second record (records start with "RMCK", as the file does).
  size_t second = whole.find("RMCK", 8);
  ASSERT_NE(second, std::string::npos);
  second = whole.find("RMCK", second + 4);
  ASSERT_NE(second, std::string::npos);
  std::string flipped = whole;
  flipped[second + 20] = static_cast<char>(flipped[second + 20] ^ 0x5a);
  const LoadedCheckpoint damaged = load(flipped);
  EXPECT_EQ(damaged.done.size(), 1u);
  EXPECT_TRUE(damaged.damaged);
  std::filesystem::remove(path);
}
