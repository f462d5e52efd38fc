// Sample patterns and pixel filters (core/sampling.h) against independent references: the Sobol
// sequence's published first points, the (0, 2)-sequence stratification that Owen scrambling
// keeps, the filters' own distributions (Kolmogorov-Smirnov against their CDFs, integrated here
// numerically), and whole renders: low-discrepancy samples give less noise than white noise at the
// same count, against a high-sample reference of the depth-of-field example.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include "backends/backends.h"
#include "core/sampling.h"
#include "scene/overrides.h"
#include "scene/scene.h"
#include "source_dir.h"

namespace {

using namespace rm::sampling;

TEST(Sampling, SobolIsTheSobolSequence) {
  // The first points of Sobol's first two dimensions in natural (not Gray-code) index order:
  // dimension 0 is van der Corput's radical inverse in base 2, dimension 1 the polynomial x + 1
  // with direction numbers m = 1, 3, 5, 15, 17 (Bratley and Fox 1988; Joe and Kuo's tables).
  const double x[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  const double y[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(sobol0(i) / 4294967296.0, x[i]) << i;
    EXPECT_DOUBLE_EQ(sobol1(i) / 4294967296.0, y[i]) << i;
  }
  const double dir[] = {0.5, 0.75, 0.625, 0.9375, 0.53125};
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(sobol1(1u << k) / 4294967296.0, dir[k]) << k;
}

// The five-step form of the second dimension against its definition (a loop XOR-ing the
// direction numbers of i's set bits), and sobol2 against its definition through owenScramble,
// on every index below 2^16 and a sweep of hashed 32-bit indices.
TEST(Sampling, FastSobolEqualsItsDefinition) {
  auto loop = [](uint32_t i) {
    uint32_t r = 0, v = 1u << 31;
    for (; i != 0; i >>= 1, v ^= v >> 1)
      if (i & 1u) r ^= v;
    return r;
  };
  for (uint32_t k = 0; k < (1u << 17); ++k) {
    const uint32_t i = k < (1u << 16) ? k : rm::hash32(k);
    ASSERT_EQ(sobol1(i), loop(i)) << i;
    const uint32_t key = rm::hash32(k * 7u + 1u), pattern = k % 5u;
    float u, v;
    sobol2(key, pattern, i, u, v);
    const uint32_t s = rm::hash32(key ^ rm::hash32(pattern + 0x3c6ef372u));
    const uint32_t index = owenScramble(i, rm::hash32(s ^ 0xa511e9b3u));
    ASSERT_EQ(u, toUnit(owenScramble(reverseBits(index), rm::hash32(s ^ 0x63d83595u)))) << i;
    ASSERT_EQ(v, toUnit(owenScramble(loop(index), rm::hash32(s ^ 0x9e3779b9u)))) << i;
  }
}

TEST(Sampling, OwenScramblingIsAPermutationThatKeepsPrefixes) {
  // A nested uniform scramble permutes the 2^k-point blocks of its argument among themselves: the
  // top k bits of the output depend only on the top k bits of the input.
  for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
    std::set<uint32_t> out;
    for (uint32_t i = 0; i < 256; ++i) out.insert(owenScramble(i << 24, seed) >> 24);
    EXPECT_EQ(out.size(), 256u);
    for (uint32_t i = 0; i < 64; ++i)
      EXPECT_EQ(owenScramble((i << 26) | 0x12345u, seed) >> 26, owenScramble(i << 26, seed) >> 26);
  }
}

// Every pixel's first 2^m samples put exactly one sample in every elementary interval of area
// 2^-m (a (0, m, 2)-net), whatever the pixel; white noise fails this.
TEST(Sampling, EveryPixelsSamplesAreStratifiedInEveryElementaryInterval) {
  auto stratified = [](const std::function<void(uint32_t, float&, float&)>& point, int m) {
    const int n = 1 << m;
    for (int a = 0; a <= m; ++a) {  // 2^a columns, 2^(m - a) rows
      std::vector<int> count(n, 0);
      for (int i = 0; i < n; ++i) {
        float u, v;
        point(static_cast<uint32_t>(i), u, v);
        if (!(u >= 0.0f && u < 1.0f && v >= 0.0f && v < 1.0f)) return false;
        const int cx = static_cast<int>(u * static_cast<float>(1 << a));
        const int cy = static_cast<int>(v * static_cast<float>(1 << (m - a)));
        if (++count[static_cast<size_t>(cy * (1 << a) + cx)] > 1) return false;
      }
    }
    return true;
  };
  int pixels = 0;
  for (uint32_t key = 0; key < 2000; key += 7) {
    for (uint32_t pattern = 0; pattern < 3; ++pattern)
      for (int m : {2, 4, 6})
        ASSERT_TRUE(
            stratified([&](uint32_t i, float& u, float& v) { sobol2(key, pattern, i, u, v); }, m))
            << "key " << key << ", pattern " << pattern << ", " << (1 << m) << " samples";
    ++pixels;
  }
  EXPECT_GT(pixels, 200);
  // Different pixels and patterns get different points.
  float a, b, c, d;
  sobol2(1, 0, 3, a, b);
  sobol2(2, 0, 3, c, d);
  EXPECT_NE(a, c);
  sobol2(1, 1, 3, c, d);
  EXPECT_NE(a, c);
  // The white-noise stream is not stratified (the check can fail).
  EXPECT_FALSE(stratified(
      [](uint32_t i, float& u, float& v) {
        rm::SampleStream s(0, 17, i);
        u = s.next(), v = s.next();
      },
      4));
}

// The largest gap between the empirical CDF of `n` offsets and `cdf` (Kolmogorov-Smirnov).
double ksDistance(std::vector<double> xs, const std::function<double(double)>& cdf) {
  std::sort(xs.begin(), xs.end());
  double d = 0.0;
  const double n = static_cast<double>(xs.size());
  for (size_t i = 0; i < xs.size(); ++i) {
    const double f = cdf(xs[i]);
    d = std::max({d, std::fabs(f - static_cast<double>(i) / n),
                  std::fabs(f - static_cast<double>(i + 1) / n)});
  }
  return d;
}

// A filter's CDF on [-r, r], by the midpoint rule on its weight function (an independent
// reference for the closed forms and the inversions in sampling.h).
std::function<double(double)> numericCdf(const std::function<double(double)>& w, double r) {
  constexpr int kN = 20000;
  auto cumulative = std::make_shared<std::vector<double>>(kN + 1, 0.0);
  for (int i = 0; i < kN; ++i)
    (*cumulative)[i + 1] = (*cumulative)[i] + w(-r + (i + 0.5) * 2.0 * r / kN);
  const double total = (*cumulative)[kN];
  return [cumulative, total, r](double x) {
    const double t = std::clamp((x + r) / (2.0 * r), 0.0, 1.0) * kN;
    const int i = std::min(static_cast<int>(t), kN - 1);
    const double f = (*cumulative)[i] + (t - i) * ((*cumulative)[i + 1] - (*cumulative)[i]);
    return f / total;
  };
}

TEST(Sampling, FilterOffsetsFollowTheirFilters) {
  constexpr double kPi = 3.14159265358979323846;
  for (const double r : {0.5, 1.5, 2.5}) {
    SCOPED_TRACE(r);
    const auto gauss = numericCdf(
        [r](double x) {
          const double s = r / 3.0;
          return std::exp(-0.5 * x * x / (s * s));
        },
        r);
    const auto bh = numericCdf(
        [r](double x) {
          const double t = (x + r) / (2.0 * r);
          return 0.35875 - 0.48829 * std::cos(2 * kPi * t) + 0.14128 * std::cos(4 * kPi * t) -
                 0.01168 * std::cos(6 * kPi * t);
        },
        r);
    const auto box = [r](double x) { return std::clamp((x + r) / (2 * r), 0.0, 1.0); };
    std::vector<double> g, b, u;
    constexpr int kN = 4096;
    for (int i = 0; i < kN; ++i) {
      // Stratified inputs: the offsets' empirical CDF is then within about 1 / kN of the
      // filter's, where a wrong inversion is off by much more.
      const float in = (static_cast<float>(i) + 0.5f) / kN;
      const float rr = static_cast<float>(r);
      g.push_back(filterOffset(rm::PixelFilter::Gaussian, in, rr));
      b.push_back(filterOffset(rm::PixelFilter::BlackmanHarris, in, rr));
      u.push_back(filterOffset(rm::PixelFilter::Box, in, rr));
      EXPECT_LE(std::fabs(g.back()), r * 1.0001);
      EXPECT_LE(std::fabs(b.back()), r * 1.0001);
    }
    EXPECT_LT(ksDistance(g, gauss), 2e-3);
    EXPECT_LT(ksDistance(b, bh), 2e-3);
    EXPECT_LT(ksDistance(u, box), 2e-3);
    // And they are different filters (the test can tell them apart).
    EXPECT_GT(ksDistance(g, box), 0.05);
    EXPECT_GT(ksDistance(b, gauss), 0.005);
  }
  // The box filter of radius 0.5 is the old jitter exactly: centre + offset = u, for the 24-bit
  // fractions the sample patterns give.
  for (uint32_t k : {0u, 1u, 1677721u, 4194304u, 11744051u, 16777215u}) {
    const float in = static_cast<float>(k) / 16777216.0f;
    EXPECT_EQ(0.5f + filterOffset(rm::PixelFilter::Box, in, 0.5f), in) << k;
  }
}

// Whole renders of the depth-of-field example, small: the Sobol pattern's error against a
// 512-sample reference is below white noise's at 16 samples, and at 8 no worse than white noise
// at 16 (same filter; the RMSE of display values).
TEST(Sampling, LowDiscrepancySamplesGiveLessNoiseThanWhiteNoise) {
  auto render = [](const char* sampler, int spp, uint32_t seed = 0) {
    rm::Scene scene =
        rm::loadScene((rm::test::sourceDir() / "examples" / "depth_of_field.yaml").string());
    rm::SceneOverrides o;
    o.width = 64;
    o.height = 40;
    o.spp = spp;
    rm::applyOverrides(scene, o);
    scene.settings.sampler =
        std::string(sampler) == "sobol" ? rm::Sampler::Sobol : rm::Sampler::Random;
    scene.settings.seed = seed;
    const std::shared_ptr<const rm::CompiledScene> compiled = rm::compileScene(scene);
    const rm::RenderJob job = rm::wholeImageJob(compiled);
    rm::FilmRegion film = rm::filmFor(job);
    rm::makeRenderer(rm::Backend::Cpu, 0)->render(job, film);
    return film.displayRgb(rm::displayOf(scene.settings));
  };
  // The reference: white noise with another seed, independent of every image compared with it
  // (a Sobol reference would share the first points of the Sobol images).
  const std::vector<float> ref = render("random", 512, 4242);
  auto rmse = [&](const std::vector<float>& a) {
    double se = 0;
    for (size_t i = 0; i < a.size(); ++i) se += (a[i] - ref[i]) * double(a[i] - ref[i]);
    return std::sqrt(se / static_cast<double>(a.size()));
  };
  const double white16 = rmse(render("random", 16));
  const double sobol16 = rmse(render("sobol", 16));
  const double sobol8 = rmse(render("sobol", 8));
  RecordProperty("rmse_white16", std::to_string(white16));
  RecordProperty("rmse_sobol16", std::to_string(sobol16));
  RecordProperty("rmse_sobol8", std::to_string(sobol8));
  EXPECT_LT(sobol16, 0.85 * white16) << "white " << white16 << ", sobol " << sobol16;
  EXPECT_LT(sobol8, white16) << "white 16 " << white16 << ", sobol 8 " << sobol8;
}

}  // namespace
