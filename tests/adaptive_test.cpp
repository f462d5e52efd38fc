// Adaptive sampling (render.adaptive, src/engine/adaptive.h): the session's determinism across
// threads, decompositions and backends, where the samples go, the exact uniform film with a noise
// target of 0, what it refuses, and its statistics. The scene key is tested in parser_test.cpp, the
// bit-for-bit match with the per-pixel pipeline on every renderer in the conformance suite.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "engine/adaptive.h"
#include "engine/sequence.h"
#include "engine/still.h"
#include "film_compare.h"
#include "io/render_report.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

using rm::test::differingPixels;

// A sphere far out of focus (a wide lens focused in front of it) on the left of the image, the
// plain sky on the right: blurred edges are noisy, the sky is flat.
std::shared_ptr<rm::CompiledScene> blurredSphere(int spp, const std::string& adaptive) {
  const std::string text = "render: {width: 64, height: 32, spp: " + std::to_string(spp) +
                           ", adaptive: " + adaptive +
                           "}\n"
                           "camera: {position: [0, -5, 0], target: [0, 0, 0], fov: 40, "
                           "aperture: 0.4, focus_distance: 2}\n"
                           "object: {sphere: {radius: 1}, translate: [-1.6, 0, 0]}\n";
  return rm::compileScene(rm::parseScene(text, "<test>"));
}

rm::FilmRegion still(rm::Renderer& r, const rm::RenderJob& job, rm::StillResult* result = nullptr) {
  rm::FilmRegion film = rm::filmFor(job);
  const rm::StillResult out = rm::renderStill(r, job, film, {});
  if (result) *result = out;
  return film;
}

float meanWeight(const rm::FilmRegion& f, const rm::schedule::Rect& r) {
  double sum = 0.0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) sum += f.at(x, y).weight;
  return static_cast<float>(sum / static_cast<double>(r.area()));
}

TEST(AdaptiveStill, NoisyBlocksGetMoreSamplesThanFlatOnes) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  rm::StillResult result;
  const rm::FilmRegion film =
      still(*renderer, rm::wholeImageJob(blurredSphere(64, "0.01")), &result);
  const float sky = meanWeight(film, {56, 0, 64, 8});   // the top right corner
  const float edge = meanWeight(film, {0, 8, 32, 24});  // across the blurred sphere
  EXPECT_EQ(sky, 8.0f) << "the flat sky stops after the first samples";
  EXPECT_GT(edge, 2.0f * sky);
  const rm::AdaptiveSummary& a = result.stats.adaptive;
  EXPECT_GE(a.rounds, 2);
  EXPECT_EQ(a.fewest, 8);
  EXPECT_LE(a.most, 64);
  EXPECT_GT(a.most, 8);
  EXPECT_GT(a.meanSamples, 8.0);
  EXPECT_LT(a.meanSamples, 64.0);
  EXPECT_FLOAT_EQ(a.noise, 0.01f);
  EXPECT_EQ(result.samplesDone, 64);
  EXPECT_FALSE(result.cancelled);
  // Samples the film holds are the samples rendered.
  double weights = 0.0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) weights += film.at(x, y).weight;
  EXPECT_DOUBLE_EQ(weights, a.meanSamples * 64 * 32);
  EXPECT_DOUBLE_EQ(static_cast<double>(result.stats.counters.primaryRays), weights);
  // The statistics say so.
  const std::string json = rm::io::statsJson(result.stats, *blurredSphere(64, "0.01"));
  EXPECT_NE(json.find("\"adaptive\": {\"noise\": 0.01, \"rounds\": "), std::string::npos) << json;
}

TEST(AdaptiveStill, ATargetOfZeroIsTheUniformFilm) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  const auto adaptive = blurredSphere(32, "0");
  const auto uniform = blurredSphere(32, "false");
  rm::StillResult result;
  const rm::FilmRegion a = still(*renderer, rm::wholeImageJob(adaptive), &result);
  rm::FilmRegion u = rm::filmFor(rm::wholeImageJob(uniform));
  renderer->render(rm::wholeImageJob(uniform), u);
  EXPECT_EQ(differingPixels(a, u), 0);
  EXPECT_EQ(result.stats.adaptive.fewest, 32);
  EXPECT_EQ(result.stats.adaptive.rounds, 3);  // 8, then 16, then 32
}

TEST(AdaptiveStill, FewerSamplesThanTheFirstRoundRenderUniformly) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  rm::StillResult result;
  const rm::FilmRegion a = still(*renderer, rm::wholeImageJob(blurredSphere(4, "true")), &result);
  const rm::FilmRegion u = still(*renderer, rm::wholeImageJob(blurredSphere(4, "false")));
  EXPECT_EQ(differingPixels(a, u), 0);
  EXPECT_EQ(result.stats.adaptive.rounds, 0);
  EXPECT_EQ(result.samplesDone, 4);
}

TEST(AdaptiveStill, TheSameBitsForASeedWhateverThreadsDecompositionAndBackend) {
  const auto scene = blurredSphere(32, "0.01");
  const auto cpu = rm::makeRenderer(rm::Backend::Cpu, 2);
  const rm::FilmRegion want = still(*cpu, rm::wholeImageJob(scene));
  EXPECT_EQ(differingPixels(still(*cpu, rm::wholeImageJob(scene)), want), 0) << "again";
  rm::schedule::DecomposeOptions tiles;
  tiles.strategy = rm::schedule::Strategy::Uniform;
  tiles.uniformGrid = 3;
  rm::schedule::DecomposeOptions guided;
  guided.strategy = rm::schedule::Strategy::Guided;
  guided.tileSize = 5;
  for (const rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar, rm::Backend::CudaEmulated})
    for (const int threads : {1, 3})
      for (const auto& d : {tiles, guided}) {
        SCOPED_TRACE(std::string(rm::backendName(b)) + " threads " + std::to_string(threads));
        const auto r = rm::makeRenderer(b, threads);
        EXPECT_EQ(differingPixels(still(*r, rm::wholeImageJob(scene, d)), want), 0);
      }
  // Another seed samples otherwise, so the comparison above could fail.
  auto reseeded = std::make_shared<rm::CompiledScene>(*scene);
  reseeded->settings.seed = 7;
  EXPECT_GT(differingPixels(still(*cpu, rm::wholeImageJob(reseeded)), want), 100);
}

TEST(AdaptiveStill, RefusesACheckpointsTasksAndFrameSequences) {
  const auto renderer = rm::makeRenderer(rm::Backend::Cpu, 2);
  const rm::RenderJob job = rm::wholeImageJob(blurredSphere(16, "true"));
  rm::FilmRegion film = rm::filmFor(job);
  rm::StillOptions resume;
  resume.tasks = {{{0, 0, 64, 32}, 0.0}};
  EXPECT_THROW(rm::renderStill(*renderer, job, film, resume), rm::UnsupportedJob);
  rm::StillOptions record;
  record.taskDone = [](int, const rm::FilmRegion&) {};
  try {
    rm::renderStill(*renderer, job, film, record);
    ADD_FAILURE() << "no refusal";
  } catch (const rm::UnsupportedJob& e) {
    EXPECT_NE(std::string(e.what()).find("--no-checkpoint"), std::string::npos) << e.what();
  }
  rm::SequenceSpec spec;
  spec.first = spec.last = 0;
  spec.sceneAt = [&](int, double) { return job.scene; };
  EXPECT_THROW(rm::renderSequence(*renderer, spec, [](const auto&, const auto&) {}),
               rm::UnsupportedJob);
}

TEST(AdaptiveBlocks, AlignedToTheImageAndRunsOfActiveBlocks) {
  rm::AdaptiveBlocks b({5, 3, 30, 17});
  EXPECT_EQ(b.x0, 0);
  EXPECT_EQ(b.y0, 0);
  EXPECT_EQ(b.columns, 4);
  EXPECT_EQ(b.rows, 3);
  EXPECT_EQ(b.block(0, 0), (rm::schedule::Rect{5, 3, 8, 8}));
  EXPECT_EQ(b.block(3, 2), (rm::schedule::Rect{24, 16, 30, 17}));
  b.active[1] = 0;  // row 0: blocks 0, 2, 3 active
  const std::vector<rm::schedule::Task> t = rm::activeTasks(b);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].rect, (rm::schedule::Rect{5, 3, 8, 8}));
  EXPECT_EQ(t[1].rect, (rm::schedule::Rect{16, 3, 30, 8}));
  EXPECT_EQ(t[2].rect, (rm::schedule::Rect{5, 8, 30, 16}));
  EXPECT_EQ(b.activeCount(), 11);
}

}  // namespace
