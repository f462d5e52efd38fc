// --preview keeps the picture: on fractal examples the preview (half the width and height, one
// sample per pixel, the full render's surface threshold) shows what the full render shows,
// downscaled, for at most a quarter of the distance evaluations.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "backends/backends.h"
#include "engine/job.h"
#include "scene/presets.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

using namespace rm;

struct Rendered {
  FilmRegion film;
  RenderStats stats;
};

Rendered renderWith(const SceneSource& source, const ScenePresets& presets) {
  const RenderJob job = wholeImageJob(compileScene(readScene(source, presets)));
  Rendered r{filmFor(job), {}};
  r.stats = makeRenderer(Backend::Cpu, 2)->render(job, r.film, {});
  return r;
}

// The fraction of a pixel's samples that hit a surface, and its mean colour's luminance (linear,
// clamped to 1 as a display would).
double coverage(const FilmPixel& p) { return p.weight > 0 ? p.hits / p.weight : 0.0; }
double luminance(const FilmPixel& p) {
  if (p.weight <= 0) return 0.0;
  const double y = (0.2126 * p.color[0] + 0.7152 * p.color[1] + 0.0722 * p.color[2]) / p.weight;
  return std::min(1.0, std::max(0.0, y));
}

// Each preview pixel against the mean of the 2 x 2 full-render pixels it stands for.
struct Agreement {
  double coverageMismatch = 0;  // fraction of pixels where surface and sky disagree
  double meanLuminanceError = 0;
};

Agreement compare(const FilmRegion& full, const FilmRegion& preview) {
  Agreement a;
  const int w = preview.width(), h = preview.height();
  int mismatched = 0;
  double error = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double c = 0, l = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const FilmPixel& p = full.at(2 * x + dx, 2 * y + dy);
          c += coverage(p) / 4;
          l += luminance(p) / 4;
        }
      const FilmPixel& q = preview.at(x, y);
      if (std::abs(c - coverage(q)) > 0.5) ++mismatched;
      error += std::abs(l - luminance(q));
    }
  a.coverageMismatch = static_cast<double>(mismatched) / (w * h);
  a.meanLuminanceError = error / (w * h);
  return a;
}

TEST(Preview, ShowsTheFullRendersStructuresForAQuarterOfTheWork) {
  for (const char* name : {"mandelbox", "mandelbulb", "menger", "apollonian"}) {
    SCOPED_TRACE(name);
    std::ifstream in(test::examplePath(name));
    std::stringstream text;
    text << in.rdbuf();
    const SceneSource source{text.str(), test::examplePath(name).string()};
    ScenePresets full;
    // The size as the scene's own (a size given on the command line would be kept as given).
    full.user = {{"render.width", "320", "test"}, {"render.height", "240", "test"}};
    ScenePresets quick = full;
    quick.preview = true;
    const Rendered a = renderWith(source, full);
    const Rendered b = renderWith(source, quick);
    ASSERT_EQ(b.film.width() * 2, a.film.width());
    ASSERT_EQ(b.film.height() * 2, a.film.height());
    const Agreement g = compare(a.film, b.film);
    // The bounds: surface and sky agree on all but 1 % of the pixels, and the luminance is within
    // 0.03 on average (measured: at most 0.1 % and 0.019; the old preview, a 4x coarser
    // threshold, disagreed on 8.8 % of the Mandelbox's pixels and 5.7 % of the Mandelbulb's,
    // with a luminance error of 0.087 on the Mandelbulb).
    EXPECT_LT(g.coverageMismatch, 0.01);
    EXPECT_LT(g.meanLuminanceError, 0.03);
    const double work = static_cast<double>(a.stats.counters.evaluations()) /
                        static_cast<double>(b.stats.counters.evaluations());
    EXPECT_GE(work, 4.0);
    std::printf("%s: coverage mismatch %.4f, luminance error %.4f, work ratio %.2f\n", name,
                g.coverageMismatch, g.meanLuminanceError, work);
  }
}

}  // namespace
