// The explorer's engine and scene parts: the preview session's ladder of frames (a reduced frame,
// the whole image at one sample, rounds up to the scene's samples, the same image as a still
// render) and its cancelling; the reduced scene's threshold; the scene's fields as the parser and
// the shape registry give them; scene text edits that the parser reads back to the same scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "backends/backends.h"
#include "engine/job.h"
#include "engine/preview.h"
#include "engine/still.h"
#include "io/image_output.h"
#include "scene/fields.h"
#include "scene/scene_text.h"
#include "test_support.h"

namespace {

using namespace rm;
using rm::test::smallDefaultScene;

// The frame as its 8-bit display values, through the same code as a PNG's.
std::string displayBytes(const FilmRegion& film, const CompiledScene& scene) {
  io::ImageOptions o;
  o.display = displayOf(scene.settings);
  const std::vector<uint16_t> v = io::pngSamples(film, o);
  return std::string(v.begin(), v.end());
}

std::vector<PreviewFrame> framesUntilComplete(PreviewSession& p, uint64_t generation) {
  std::vector<PreviewFrame> frames;
  uint64_t after = 0;
  PreviewFrame f;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!p.waitFrame(after, std::chrono::milliseconds(100), f)) continue;
    after = f.seq;
    if (f.generation != generation) continue;
    frames.push_back(f);
    if (f.complete) break;
  }
  return frames;
}

TEST(ExplorePreview, ReducedSceneKeepsTheThresholdInSceneUnits) {
  auto scene = smallDefaultScene(120, 80, 4);
  const CompiledScene r = reducedScene(*scene, 4);
  EXPECT_EQ(r.settings.width, 30);
  EXPECT_EQ(r.settings.height, 20);
  EXPECT_EQ(r.settings.spp, 1);
  ASSERT_EQ(scene->settings.epsilonMode, EpsilonMode::Pixel);
  // epsilon x pixel angle (scene units per unit distance) is the same at both sizes.
  EXPECT_NEAR(r.settings.epsilon * 2.0f * r.camera.tanHalfFov / r.settings.height,
              scene->settings.epsilon * 2.0f * scene->camera.tanHalfFov / scene->settings.height,
              1e-9);
}

TEST(ExplorePreview, DivisorBringsTheFrameIntoTheBudget) {
  // 1 ms a pixel-sample over 100 pixels: 100 ms, a budget of 25 ms needs half of each side.
  EXPECT_EQ(previewDivisor(1.0, 100.0, 25.0, 8), 2);
  EXPECT_EQ(previewDivisor(0.001, 100.0, 25.0, 8), 1);  // fits whole
  EXPECT_EQ(previewDivisor(100.0, 1e6, 25.0, 8), 8);    // at most maxDivisor
  EXPECT_EQ(previewDivisor(0.0, 1e6, 25.0, 8), 4);      // nothing measured yet
}

TEST(ExplorePreview, LadderEndsInTheStillImage) {
  auto scene = smallDefaultScene(96, 64, 4);
  // Every frame the session makes, as it makes it (a waiter sees only the newest).
  std::mutex m;
  std::vector<std::pair<int, int>> made;  // width, samples
  PreviewSession p(
      makeRenderer(Backend::Cpu, 2), [&](const FilmRegion& film, const CompiledScene& s) {
        std::lock_guard<std::mutex> lock(m);
        made.emplace_back(film.width(),
                          static_cast<int>(film.at(film.rect().x0, film.rect().y0).weight));
        return displayBytes(film, s);
      });
  const std::vector<PreviewFrame> frames = framesUntilComplete(p, p.show(scene));
  ASSERT_FALSE(frames.empty());
  std::lock_guard<std::mutex> lock(m);
  ASSERT_GE(made.size(), 3u);
  EXPECT_LT(made.front().first, 96);  // the first frame is reduced, at one sample
  EXPECT_EQ(made.front().second, 1);
  int samples = 0;
  for (size_t i = 1; i < made.size(); ++i) {
    EXPECT_EQ(made[i].first, 96);
    EXPECT_GT(made[i].second, samples);  // then whole, with more samples each time
    samples = made[i].second;
  }
  const PreviewFrame& last = frames.back();
  EXPECT_TRUE(last.complete);
  EXPECT_EQ(last.samples, 4);
  ASSERT_EQ(last.depth.size(), size_t{96} * 64);
  EXPECT_TRUE(
      std::any_of(last.depth.begin(), last.depth.end(), [](float d) { return std::isfinite(d); }));
  // The still session's image of the same job, rendered apart: within one level everywhere.
  const RenderJob job = wholeImageJob(scene);
  FilmRegion film = filmFor(job);
  auto renderer = makeRenderer(Backend::Cpu, 2);
  renderStill(*renderer, job, film, {});
  const std::string still = displayBytes(film, *scene);
  ASSERT_EQ(still.size(), last.image.size());
  int worst = 0;
  for (size_t i = 0; i < still.size(); ++i)
    worst = std::max(worst, std::abs(static_cast<unsigned char>(still[i]) -
                                     static_cast<unsigned char>(last.image[i])));
  EXPECT_LE(worst, 1);
}

TEST(ExplorePreview, NewInputCancelsTheOneInFlight) {
  auto slow = smallDefaultScene(320, 240, 64);
  auto quick = smallDefaultScene(64, 48, 1);
  PreviewSession p(makeRenderer(Backend::Cpu, 2), &displayBytes);
  p.show(slow);
  const auto start = std::chrono::steady_clock::now();
  const uint64_t g = p.show(quick);
  const std::vector<PreviewFrame> frames = framesUntilComplete(p, g);
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(frames.back().complete);
  EXPECT_EQ(frames.back().width, 64);
  // Far less than the 64 samples of the slow scene would take.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  EXPECT_EQ(p.latest().generation, g);
}

TEST(ExplorePreview, ALargeSceneIsPreviewedAtTheCap) {
  auto scene = smallDefaultScene(400, 200, 2);
  PreviewOptions o;
  o.maxPixels = 100 * 50;  // the preview renders at most 100 x 50 of the 400 x 200
  PreviewSession p(makeRenderer(Backend::Cpu, 2), &displayBytes, o);
  const std::vector<PreviewFrame> frames = framesUntilComplete(p, p.show(scene));
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(frames.back().complete);
  EXPECT_EQ(frames.back().width, 100);
  EXPECT_EQ(frames.back().height, 50);
  EXPECT_EQ(frames.back().samples, 2);  // the scene's samples, at the capped size
  EXPECT_DOUBLE_EQ(frames.back().scale, 0.25);
}

TEST(ExploreScene, FieldsComeFromTheParserAndTheRegistry) {
  const std::string text =
      "render: {width: 64, height: 48}\n"
      "lights:\n  - {type: directional, direction: [1, 0, 1], color: [1, 0.9, 0.8]}\n"
      "object:\n  mandelbulb: {power: 7}\n";
  const std::vector<SceneField> fields = sceneFields(text, "t.yaml");
  auto find = [&](const std::string& key) -> const SceneField* {
    for (const SceneField& f : fields)
      if (f.key == key) return &f;
    return nullptr;
  };
  const SceneField* power = find("object.mandelbulb.power");
  ASSERT_TRUE(power);
  EXPECT_EQ(power->kind, SceneField::Float);
  EXPECT_EQ(power->value, "7");
  EXPECT_EQ(power->defaultValue, "8");
  EXPECT_TRUE(power->hasMin && power->hasMax);
  EXPECT_FALSE(power->doc.empty());
  const SceneField* iterations = find("object.mandelbulb.iterations");  // not in the text
  ASSERT_TRUE(iterations);
  EXPECT_EQ(iterations->kind, SceneField::Int);
  EXPECT_EQ(iterations->value, iterations->defaultValue);
  const SceneField* color = find("lights[0].color");
  ASSERT_TRUE(color);
  EXPECT_EQ(color->kind, SceneField::Color);
  const SceneField* type = find("lights[0].type");
  ASSERT_TRUE(type);
  EXPECT_EQ(type->kind, SceneField::Choice);
  EXPECT_NE(std::find(type->choices.begin(), type->choices.end(), "point"), type->choices.end());
  const SceneField* width = find("render.width");
  ASSERT_TRUE(width);
  EXPECT_EQ(width->kind, SceneField::Int);
  EXPECT_TRUE(width->given);
  // Keys the parser asks for that the text leaves out: not set, with what they would be read as.
  const SceneField* spp = find("render.spp");
  ASSERT_TRUE(spp);
  EXPECT_FALSE(spp->given);
  EXPECT_EQ(spp->kind, SceneField::Int);
  EXPECT_TRUE(spp->value.empty());
  const SceneField* tone = find("render.tone_map");
  ASSERT_TRUE(tone);
  EXPECT_EQ(tone->kind, SceneField::Choice);
  EXPECT_NE(std::find(tone->choices.begin(), tone->choices.end(), "aces"), tone->choices.end());
  const SceneField* intensity = find("lights[0].intensity");
  ASSERT_TRUE(intensity);
  EXPECT_FALSE(intensity->given);
  EXPECT_EQ(intensity->kind, SceneField::Float);
  EXPECT_TRUE(intensity->hasMin);
  EXPECT_FALSE(find("camera.aperture"));  // the text has no camera map to ask it of
  EXPECT_FALSE(find("object.mandelbulb.power") == nullptr);
}

TEST(ExploreScene, KeysNoEditCanNameAreLeftOut) {
  // Material names are any text; one with '[' (unclosed, not a number, too big) or '.' cannot be
  // reached by a --set path, so the panel leaves it out (and must not loop on it).
  for (const char* name : {"m[1", "m[x", "m[99999999999", "a.b", "m]"}) {
    const std::string text = std::string("object: {sphere: {radius: 1}}\nmaterials:\n  ") + name +
                             ":\n    color: [1, 0, 0]\n";
    const std::vector<SceneField> fields = sceneFields(text, "t.yaml");
    for (const SceneField& f : fields) EXPECT_NE(f.group, "materials") << name << ": " << f.key;
    EXPECT_FALSE(fields.empty()) << name;  // the sphere's radius
  }
}

TEST(ExploreScene, EditedTextReadsAsTheEditedScene) {
  const std::string text =
      "# a comment\ncamera: {position: [0, -4, 0], direction: [0, 1, 0]}\n"
      "object: {sphere: {radius: 1}}\n";
  SceneTextEdit e;
  e.remove.push_back("camera.direction");
  e.set.push_back({"camera.target", "[0, 0, 0.5]", "test"});
  e.set.push_back({"object.sphere.radius", "1.25", "test"});
  const std::string edited = editSceneText(text, "t.yaml", e);
  const Scene s = parseScene(edited, "t.yaml");
  EXPECT_FLOAT_EQ(s.camera.target.z, 0.5f);
  const Scene direct = parseScene(text, "t.yaml", {{"object.sphere.radius", "1.25", "x"}});
  auto a = compileScene(s), b = compileScene(direct);
  ASSERT_EQ(a->program.numParams, b->program.numParams);
  for (int i = 0; i < a->program.numParams; ++i)
    EXPECT_EQ(a->program.params[i], b->program.params[i]);
  // Written once more, the text stays the same.
  EXPECT_EQ(normalisedSceneText(edited, "t.yaml"), edited);
  // A bad edit names the edit.
  SceneTextEdit bad;
  bad.set.push_back({"camera.fov", "[1, 2", "the panel"});
  EXPECT_THROW(editSceneText(text, "t.yaml", bad), SceneError);
}

}  // namespace
