// Reference-image tests of the whole renderer: every examples/*.yaml (listed at run time) is
// rendered small through the engine (the default CPU renderer), checked for non-finite values and
// compared with a stored 8-bit PNG in tests/reference/. Also: the thread count, decomposition and
// seed reproducibility guarantees. That every renderer draws the same image is
// conformance_test.cpp's.
//
// Updating the references after an intended change of the images:
//   RAYMARCH_UPDATE_REFERENCES=1 ./build/tests/raymarch_tests --gtest_filter='Examples/*'
// (then look at the new PNGs before committing them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "film_compare.h"
#include "io/image_io.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

// Size of the test renders: small enough that all examples render in a few seconds on two cores,
// large enough that the reference comparison sees shading, shadows and silhouettes.
constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr int kMaxSpp = 4;

// The comparison threshold, as PSNR over display values in [0, 1] (all 64 x 48 x 3 values).
// Measured on the examples against references made by a GCC -march=native build: GCC and Clang
// builds, native or portable (-DRAYMARCH_NATIVE=OFF), all give 56.8-59.6 dB, which is just the
// 8-bit rounding of the reference; the float results agree to the last bits. What a threshold
// must still tolerate is a libm, CPU or backend change that moves a few fractal hits across a
// silhouette: one pixel changing by half the range alone brings the image to about 41 dB, four
// such pixels to 35 dB. What it must catch, measured: exposure +10% gives 31.6 dB, the soft
// shadows of shadows.yaml made hard 34.6 dB (a lost or doubled light, wrong normals or a broken
// estimator are far lower). 35 dB, an RMS error of 1.8% of full scale, sits between the two.
constexpr double kMinPsnr = 35.0;

const fs::path kSourceDir = rm::test::sourceDir();

using rm::test::exampleNames;

std::shared_ptr<rm::CompiledScene> loadSmall(const std::string& name, int maxSpp = kMaxSpp) {
  return rm::test::smallExample(name, kWidth, kHeight, maxSpp);
}

struct Rendered {
  rm::FilmRegion film;
  rm::RenderStats stats;
};

Rendered render(const std::shared_ptr<const rm::CompiledScene>& scene, int threads,
                rm::schedule::DecomposeOptions d = {}, rm::Backend backend = rm::Backend::Cpu) {
  const rm::RenderJob job = rm::wholeImageJob(scene, d);
  Rendered out{rm::filmFor(job), {}};
  out.stats = rm::makeRenderer(backend, threads)->render(job, out.film);
  return out;
}

rm::schedule::DecomposeOptions tiles(int size) {
  rm::schedule::DecomposeOptions d;
  d.tileSize = size;
  return d;
}

double psnr(const std::vector<float>& a, const std::vector<float>& b) {
  double se = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - static_cast<double>(b[i]);
    se += d * d;
  }
  const double mse = se / static_cast<double>(a.size());
  return mse == 0.0 ? INFINITY : 10.0 * std::log10(1.0 / mse);
}

bool finite(const rm::Vec3f& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

using rm::test::differingPixels;

TEST(Examples, DirectoryHasTheGallery) {
  const std::vector<std::string> names = exampleNames();
  EXPECT_GE(names.size(), 12u) << "expected the gallery's examples in "
                               << (kSourceDir / "examples");
  EXPECT_NE(std::find(names.begin(), names.end(), "mandelbulb"), names.end());
}

class ExampleRender : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleRender, IsFiniteAndMatchesReference) {
  const std::string name = GetParam();
  const auto frame = loadSmall(name);
  const Rendered r = render(frame, 0);
  const rm::FilmRegion& film = r.film;

  // Every pixel: finite colour, a depth that is a distance or +inf, a finite normal that is unit
  // length wherever a surface was hit (a zero normal means the gradient degenerated).
  int bad = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const rm::PixelResult p = film.pixel(x, y);
      const bool depthOk = !std::isnan(p.depth) && p.depth >= 0.0f;
      bool ok = finite(p.color) && depthOk && finite(p.normal) && std::isfinite(p.steps) &&
                std::isfinite(p.iterations) && std::isfinite(p.alpha);
      if (ok && std::isfinite(p.depth)) {
        const float len =
            std::sqrt(p.normal.x * p.normal.x + p.normal.y * p.normal.y + p.normal.z * p.normal.z);
        ok = std::fabs(len - 1.0f) < 1e-3f;
      }
      if (!ok && ++bad <= 5)
        ADD_FAILURE() << name << ": pixel (" << x << ", " << y << ") colour (" << p.color.x << ", "
                      << p.color.y << ", " << p.color.z << "), depth " << p.depth << ", normal ("
                      << p.normal.x << ", " << p.normal.y << ", " << p.normal.z << ")";
    }
  EXPECT_EQ(bad, 0) << name << ": pixels with non-finite or degenerate values";
  EXPECT_EQ(r.stats.counters.nonFinite, 0u) << name << ": samples came out NaN or infinite";
  EXPECT_GT(r.stats.counters.primaryRays, 0u);

  const std::vector<float> rgb = film.displayRgb(rm::displayOf(frame->settings));
  const fs::path refDir = kSourceDir / "tests" / "reference";
  const fs::path ref = refDir / (name + ".png");
  const char* update = std::getenv("RAYMARCH_UPDATE_REFERENCES");
  if (update && std::string(update) == "1") {
    fs::create_directories(refDir);
    rm::io::writePng(ref.string(), kWidth, kHeight, rgb, 8);
    std::printf("wrote %s\n", ref.string().c_str());
    return;
  }
  if (!fs::exists(ref)) {
    FAIL() << "no reference image " << ref << " for examples/" << name
           << ".yaml; render it with\n  RAYMARCH_UPDATE_REFERENCES=1 ./build/tests/raymarch_tests "
              "--gtest_filter='Examples/ExampleRender.IsFiniteAndMatchesReference/"
           << name << "'\nlook at it, and commit it";
  }
  const rm::io::Image img = rm::io::readPng(ref.string());
  ASSERT_EQ(img.width, kWidth) << ref;
  ASSERT_EQ(img.height, kHeight) << ref;
  ASSERT_EQ(img.rgb.size(), rgb.size());
  const double p = psnr(rgb, img.rgb);
  RecordProperty("psnr_db", std::to_string(p));
  EXPECT_GE(p, kMinPsnr) << name << ": the render differs from " << ref << " (PSNR " << p
                         << " dB, threshold " << kMinPsnr
                         << " dB); if the change is intended, update the references with "
                            "RAYMARCH_UPDATE_REFERENCES=1";
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleRender, ::testing::ValuesIn(exampleNames()), testName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ExampleRender);

// The CPU renderer promises images independent of the thread count: each pixel has its own random
// stream and tiles only decide the order. Small tiles so that both threads really share the work.
TEST(Reproducibility, OneAndTwoThreadsGiveIdenticalPixels) {
  for (const char* name : {"mandelbulb", "depth_of_field"}) {
    SCOPED_TRACE(name);
    const auto frame = loadSmall(name);
    const Rendered one = render(frame, 1, tiles(4));
    const Rendered two = render(frame, 2, tiles(4));
    EXPECT_EQ(one.stats.threads, 1);
    EXPECT_EQ(two.stats.threads, 2);
    EXPECT_EQ(differingPixels(one.film, two.film), 0);
    EXPECT_EQ(one.stats.counters.primaryEvals, two.stats.counters.primaryEvals);
    EXPECT_EQ(one.stats.counters.shadowEvals, two.stats.counters.shadowEvals);
  }
}

// The decomposition changes which worker renders which pixels, and in which packets, never the
// pixels: every strategy (and both recursive split factors) gives the same image as 16x16 tiles.
TEST(Reproducibility, EveryDecompositionGivesIdenticalPixels) {
  for (const char* name : {"mandelbulb", "menger"}) {
    SCOPED_TRACE(name);
    const auto frame = loadSmall(name);
    const Rendered reference = render(frame, 2, tiles(16));
    for (const rm::schedule::Strategy s : rm::schedule::allStrategies())
      for (const int ways : {2, 4}) {
        SCOPED_TRACE(std::string(rm::schedule::strategyName(s)) + " split " + std::to_string(ways));
        rm::schedule::DecomposeOptions d;
        d.strategy = s;
        d.tileSize = 8;
        d.splitWays = ways;
        const Rendered r = render(frame, 2, d);
        EXPECT_GT(r.stats.tasks.size(), 0u);
        EXPECT_EQ(differingPixels(r.film, reference.film), 0);
        EXPECT_EQ(r.stats.counters.shadowEvals, reference.stats.counters.shadowEvals);
      }
  }
}

// Same seed, same image; another seed moves the jittered pixel and lens samples of a multi-sample
// image (the depth-of-field example, so both the anti-aliasing and the lens samples change).
TEST(Reproducibility, SeedDeterminesMultiSampleImage) {
  auto frame = loadSmall("depth_of_field");
  ASSERT_GT(frame->settings.spp, 1);
  ASSERT_GT(frame->camera.aperture, 0.0f);
  frame->settings.seed = 7;
  const Rendered a = render(frame, 2);
  const Rendered b = render(frame, 2);
  EXPECT_EQ(differingPixels(a.film, b.film), 0);
  frame->settings.seed = 8;
  const Rendered c = render(frame, 2);
  const int changed = differingPixels(a.film, c.film);
  EXPECT_GT(changed, kWidth * kHeight / 4) << "a new seed changed only " << changed << " pixels";
  // Different noise, same picture: the seeds differ only in the sampling pattern.
  const auto rgbA = a.film.displayRgb(rm::displayOf(frame->settings));
  const auto rgbC = c.film.displayRgb(rm::displayOf(frame->settings));
  EXPECT_GT(psnr(rgbA, rgbC), 20.0);
}

// A single-sample image has no random numbers in it at the pixel centre but the lens; with a
// pinhole camera the seed must not matter at all.
TEST(Reproducibility, SeedDoesNotChangeSingleSamplePinholeImage) {
  auto frame = loadSmall("mandelbulb", 1);
  ASSERT_EQ(frame->camera.aperture, 0.0f);
  frame->settings.seed = 1;
  const Rendered a = render(frame, 2);
  frame->settings.seed = 2;
  const Rendered b = render(frame, 2);
  EXPECT_EQ(differingPixels(a.film, b.film), 0);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Soft shadows against a reference: a sphere over a plane under a directional light whose soft
// shadows stand for a disc of angular radius atan(1 / softness). Along a line across the sphere's
// penumbra, the shadow ray's visibility (render/march.h) against the exact visible fraction of the
// disc, by 20000 hard rays a point spread evenly over it, each tested against the sphere in
// closed form; and the profile rises monotonically (no bands from the marching steps).
#include <random>

#include "render/march.h"

namespace {

struct D3s {
  double x, y, z;
};

// The fraction of the light's disc (axis l, angular radius a) seen from p past a sphere.
double visibleFraction(D3s p, D3s l, double a, D3s c, double radius, int n) {
  // An orthonormal frame around l.
  const D3s u = std::fabs(l.x) < 0.9 ? D3s{0, -l.z, l.y} : D3s{-l.z, 0, l.x};
  const double un = std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z);
  const D3s e1{u.x / un, u.y / un, u.z / un};
  const D3s e2{l.y * e1.z - l.z * e1.y, l.z * e1.x - l.x * e1.z, l.x * e1.y - l.y * e1.x};
  int lit = 0;
  const double golden = 2.39996322972865332;  // a Vogel spiral: even over the disc
  for (int i = 0; i < n; ++i) {
    const double rr = std::tan(a) * std::sqrt((i + 0.5) / n), phi = i * golden;
    D3s d{l.x + rr * (std::cos(phi) * e1.x + std::sin(phi) * e2.x),
          l.y + rr * (std::cos(phi) * e1.y + std::sin(phi) * e2.y),
          l.z + rr * (std::cos(phi) * e1.z + std::sin(phi) * e2.z)};
    const double dn = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    d = {d.x / dn, d.y / dn, d.z / dn};
    // The ray p + t d against the sphere: hit where the discriminant is positive, ahead of p.
    const D3s oc{p.x - c.x, p.y - c.y, p.z - c.z};
    const double b = oc.x * d.x + oc.y * d.y + oc.z * d.z;
    const double cc = oc.x * oc.x + oc.y * oc.y + oc.z * oc.z - radius * radius;
    const double disc = b * b - cc;
    lit += !(disc > 0.0 && -b - std::sqrt(disc) > 0.0);
  }
  return static_cast<double>(lit) / n;
}

TEST(SoftShadows, PenumbraMatchesADiscLightWithoutBands) {
  for (const double softness : {8.0, 20.0}) {
    SCOPED_TRACE(softness);
    const std::string text =
        "render: {epsilon_mode: absolute, epsilon: 1e-5, max_steps: 2000}\n"
        "lights: [{type: directional, direction: [0.3, 0, 1], shadows: soft, softness: " +
        std::to_string(softness) +
        "}]\n"
        "object: {sphere: {radius: 0.5}, translate: [0, 0, 1.5]}\n";
    const auto scene = rm::compileScene(rm::parseScene(text, "soft-shadow-test"));
    const rm::Light& light = scene->lights[0];
    const D3s l{light.vector.x, light.vector.y, light.vector.z};
    const double a = std::atan(1.0 / softness);
    // The sphere's shadow on the plane z = 0 is centred at x = -1.5 * 0.3 = -0.45 and about 0.52
    // wide: sample x from its centre outward past the penumbra.
    double worst = 0.0, rise = 0.0, last = -1.0;
    int samples = 0;
    for (double x = -0.45; x <= 0.6; x += 0.005) {
      const rm::Vec3f p(static_cast<float>(x), 0.0f, 0.0f);
      uint64_t evals = 0;
      const float vis =
          rm::shadowRay<float>(*scene, p, light.vector, 1e-3f, 100.0f, light, true, 1e-4f, evals);
      const double ref = visibleFraction({x, 0, 0}, l, a, {0, 0, 1.5}, 0.5, 20000);
      worst = std::max(worst, std::fabs(vis - ref));
      if (last >= 0.0) {
        EXPECT_GE(vis, last - 2e-3) << "x " << x << ": the penumbra darkens again";
        rise += std::max(0.0, last - vis);
      }
      last = vis;
      ++samples;
    }
    EXPECT_GT(samples, 150);
    EXPECT_NEAR(last, 1.0, 1e-3);
    // Measured: 0.068 (softness 8) and 0.049 (20); the estimate before the inner penumbra and
    // the grown bound was 0.45 off (no outer penumbra where rays missed the bound).
    EXPECT_LT(worst, 0.08) << "largest difference from the disc light's visible fraction";
    RecordProperty("worst_" + std::to_string(static_cast<int>(softness)), std::to_string(worst));
  }
}

// A blocker whose estimate never goes below 0 (the Mandelbox's |z| / |dr| inside the set, here
// sliced by a box so that it is solid) darkens its soft shadow's core as fully as a hard shadow:
// the ray's way below the surface threshold stands in for the depth (it stayed half lit).
TEST(SoftShadows, ANeverNegativeEstimateStillCastsAFullShadow) {
  for (const char* mode : {"soft, softness: 16", "hard"}) {
    SCOPED_TRACE(mode);
    const std::string text =
        std::string("lights: [{type: directional, direction: [0, 0, 1], shadows: ") + mode +
        "}]\nobject: {mandelbox: {scale: 2, iterations: 12}}\n";
    const auto scene = rm::compileScene(rm::parseScene(text, "never-negative-shadow-test"));
    const rm::Light& light = scene->lights[0];
    int dark = 0, n = 0;
    for (double x = -1.0; x <= 1.0; x += 0.25)
      for (double y = -1.0; y <= 1.0; y += 0.25, ++n) {
        // Under the box's middle, 3 below its bottom face (z = -6): in the core of its shadow.
        const rm::Vec3f p(static_cast<float>(x), static_cast<float>(y), -9.0f);
        uint64_t evals = 0;
        const float v =
            rm::shadowRay<float>(*scene, p, light.vector, 1e-3f, 100.0f, light, true, 1e-3f, evals);
        dark += v < 0.02f;
      }
    EXPECT_EQ(dark, n) << "points in the shadow's core that see the light";
  }
}

// A light's reach (Mandelbulber's penetrating lights): a blocker hides less the further along the
// shadow ray it is, nothing past reach times the point's distance from the camera. A slab (thick
// enough for a soft shadow to hide the whole light) at height h above the point, the light straight
// above, the camera 1 from the point: the way is `reach` long, and a hard shadow's visibility is
// the smooth step u^2 (3 - 2u) of u = t / way at the slab's lower face.
TEST(ShadowReach, ABlockerShadesLessAlongTheWayAndNotPastIt) {
  for (const char* mode : {"hard", "soft, softness: 16"}) {
    SCOPED_TRACE(mode);
    float last = -1.0f;
    bool partly = false;
    for (double h = 0.4; h <= 2.8; h += 0.2) {
      const auto scene = [&](double reach) {
        return rm::compileScene(rm::parseScene(
            std::string("render: {epsilon_mode: absolute, epsilon: 1e-4}\n"
                        "camera: {position: [0, -1, 0], target: [0, 0, 0]}\n"
                        "lights: [{type: directional, direction: [0, 0, 1], shadows: ") +
                mode + ", reach: " + std::to_string(reach) +
                "}]\nobject: {box: {size: [20, 20, 0.25]}, translate: [0, 0, " + std::to_string(h) +
                "]}\n",
            "shadow-reach-test"));
      };
      const auto faded = scene(2.0), whole = scene(0.0);
      uint64_t evals = 0;
      const rm::Vec3f p(0.0f), up(0.0f, 0.0f, 1.0f);
      const float v =
          rm::shadowRay<float>(*faded, p, up, 1e-3f, 100.0f, faded->lights[0], true, 1e-4f, evals);
      const float full =
          rm::shadowRay<float>(*whole, p, up, 1e-3f, 100.0f, whole->lights[0], true, 1e-4f, evals);
      EXPECT_LT(full, 1e-3f) << "h " << h << ": without a reach the slab hides the light";
      const double u = (h - 0.25) / 2.0;
      if (u >= 1.0) {
        EXPECT_NEAR(v, 1.0f, 1e-4) << "h " << h << ": past the reach";
      } else {
        // (A soft shadow's r runs below -1 inside a thick blocker: near ones hide it all.)
        EXPECT_GE(v, last) << "h " << h << ": lighter than a nearer blocker";
        if (std::string(mode) == "hard") EXPECT_NEAR(v, u * u * (3.0 - 2.0 * u), 0.01) << h;
        partly = partly || (v > 0.05f && v < 0.95f);
      }
      last = v;
    }
    EXPECT_TRUE(partly) << "no blocker within the reach lets part of the light through";
  }
}

}  // namespace
