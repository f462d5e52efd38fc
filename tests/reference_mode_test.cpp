// The fast default against the reference mode (every optimisation that approximates off, as
// `raymarch render --reference`), on every example: rendered 96 pixels wide at 32 samples a pixel
// through the engine and compared as the 8-bit PNG values the program writes. The bound: at most
// 1 % of the pixels differ by more than 8 of 255 levels in a channel, and no channel's mean moves
// by more than 0.25 levels.
//
// A few fractals have sub-pixel detail that sphere tracing itself cannot pin down: whether a ray
// that passes a thin feature within the surface threshold stops there depends on where its steps
// happen to land, so any change of the steps moves some of their pixels. On those the reference
// mode moves by itself when its steps are made 20 % shorter (render.step_factor x 0.8) by about
// half as much as the default does (bench/reference-diff.py --self measures both). They have a
// bound of their own below, above what was measured (docs/PERFORMANCE.md, "Keeping the picture"),
// so that the test still catches an optimisation that moves them more.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "io/image_output.h"
#include "scene/overrides.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

constexpr int kWidth = 96;
constexpr int kSpp = 32;

struct Bound {
  double over8 = 1.0;   // % of pixels more than 8 levels off
  double shift = 0.25;  // the largest |mean difference| of a channel, in levels
};

// The examples whose sub-pixel detail moves with the steps (see above); measured 2026-12-24.
const std::map<std::string, Bound>& ownBounds() {
  static const std::map<std::string, Bound> kBounds = {
      {"amazing_box", {2.5, 0.25}},
      {"apollonian", {5.0, 0.3}},
      {"bulbbox", {5.5, 0.25}},
      {"juliabulb", {3.5, 0.25}},
      {"mandelbox_negative", {2.5, 0.25}},
      {"mandelbulb", {2.5, 0.25}},
      {"mandelbulb_orbit", {2.5, 0.25}},
      {"materials", {2.2, 0.4}},
      {"menger_mandelbox", {4.0, 0.3}},
      {"palette", {4.2, 0.25}},  // the Mandelbulb in contrasting colours: 3.11 %, self 2.25 %
      {"path_traced", {1.5, 0.25}},
      {"pseudo_kleinian", {10.0, 0.25}},
      {"quaternion_julia", {5.5, 0.35}},
      {"quaternion_mandelbrot", {6.5, 0.55}},
      {"sierpinski_tetrahedron", {1.6, 0.3}},
      {"sphere_menger_intersection", {2.0, 0.3}},
      {"studio", {3.0, 0.25}},
  };
  return kBounds;
}

std::vector<uint16_t> render8(const rm::Scene& scene) {
  const std::shared_ptr<const rm::CompiledScene> compiled = rm::compileScene(scene);
  const rm::RenderJob job = rm::wholeImageJob(compiled);
  rm::FilmRegion film = rm::filmFor(job);
  rm::makeRenderer(rm::Backend::Cpu, 0)->render(job, film);
  rm::io::ImageOptions options;
  options.display = rm::displayOf(compiled->settings);
  return rm::io::pngSamples(film, options);
}

class ReferenceMode : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceMode, DefaultStaysWithinTheBound) {
  const std::string name = GetParam();
#ifndef __OPTIMIZE__
  // The sanitizer build (-O0) renders 30-70 times slower: two examples there exercise the path;
  // the bound is checked on all of them by the optimised build.
  if (name != "mandelbulb" && name != "csg")
    GTEST_SKIP() << "unoptimised build: only mandelbulb and csg";
#endif
  rm::Scene scene = rm::loadScene(rm::test::examplePath(name).string());
  const int height = std::max(1, static_cast<int>(std::lround(1.0 * kWidth * scene.settings.height /
                                                              scene.settings.width)));
  scene = rm::test::shrunk(std::move(scene), kWidth, height, kSpp);
  rm::Scene reference = scene;
  rm::SceneOverrides all;
  all.disabledFeatures = rm::kFeatureAll;
  rm::applyOverrides(reference, all);
  const std::vector<uint16_t> a = render8(scene), b = render8(reference);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), static_cast<size_t>(kWidth) * height * 3);
  int over8 = 0;
  double sum[3] = {0.0, 0.0, 0.0};
  for (size_t p = 0; p < a.size(); p += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = static_cast<int>(a[p + c]) - static_cast<int>(b[p + c]);
      worst = std::max(worst, std::abs(d));
      sum[c] += d;
    }
    over8 += worst > 8;
  }
  const double pixels = static_cast<double>(a.size() / 3);
  const double share = 100.0 * over8 / pixels;
  double shift = 0.0;
  for (double s : sum) shift = std::max(shift, std::fabs(s / pixels));
  const auto own = ownBounds().find(name);
  const Bound bound = own == ownBounds().end() ? Bound{} : own->second;
  RecordProperty("over8_percent", std::to_string(share));
  RecordProperty("shift_levels", std::to_string(shift));
  EXPECT_LE(share, bound.over8) << name << ": " << share
                                << " % of the pixels differ from the reference mode by more "
                                   "than 8 levels";
  EXPECT_LE(shift, bound.shift) << name << ": a channel's mean moved by " << shift << " levels";
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Examples, ReferenceMode, ::testing::ValuesIn(rm::test::exampleNames()),
                         testName);

// Every example the list names exists (a renamed example would otherwise lose its bound).
TEST(ReferenceModeBounds, NameExamples) {
  const std::vector<std::string> names = rm::test::exampleNames();
  for (const auto& [name, bound] : ownBounds())
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

}  // namespace
