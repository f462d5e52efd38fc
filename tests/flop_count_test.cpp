// Flops per iteration of every built-in estimator, counted by instantiating the distance
// evaluator on the counting lane type (src/core/counting_lanes.h): the flops of a DE that runs
// N + 1 iterations at a point, less those of the same DE with N. The hand counts below are the
// formulas of docs/PERFORMANCE.md ("Flops per iteration of each estimator"); the table the test
// prints (flops per iteration and at the setup) is the one there.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/counting_lanes.h"
#include "scene/fractal_library.h"
#include "scene/scene.h"
#include "sdf/evaluate.h"
#include "sdf/shape_table.h"

namespace {

using rm::CountedFloat;
using rm::FlopCounts;

std::unique_ptr<rm::CompiledScene> compile(const std::string& object, uint32_t features) {
  rm::Scene scene = rm::parseScene("object: " + object + "\n", "<flops>");
  scene.settings.features = features;
  return rm::compileScene(scene);
}

FlopCounts countAt(const rm::Program& prog, const rm::Vec3f& p) {
  const FlopCounts before = rm::flopCounts;
  const CountedFloat d = rm::distanceAt(prog, rm::Vec3<CountedFloat>::from(p));
  (void)d;
  return rm::flopCounts - before;
}

// An estimator written with `%d` where its iteration count goes.
struct Case {
  std::string label;
  std::string object;
  uint32_t features = rm::kFeatureAll & ~rm::kFeatureBounds;  // iterate everywhere
};

std::string withIterations(const std::string& object, int n) {
  std::string s = object;
  const size_t at = s.find("%d");
  return s.replace(at, 2, std::to_string(n));
}

struct PerIteration {
  FlopCounts iteration;  // one iteration
  FlopCounts setup;      // everything else: the evaluator, the estimate after the loop
  rm::Vec3f point;
  bool found = false;
};

// The first N at which the per-iteration count is measured; programs with steps in ranges of the
// first iterations (menger_mandelbox, bulbbox, mandelbulb_morph) are past them by then.
constexpr int kFirst = 4, kLast = 8;

// A point whose orbit runs all kLast + 1 iterations (the scalar evaluation's iteration count),
// searched among a fixed set, the origin last (a fixed point of every "add the point" fractal).
PerIteration perIteration(const Case& c) {
  const auto deep = compile(withIterations(c.object, kLast + 1), c.features);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<rm::Vec3f> candidates;
  for (float scale : {1.0f, 0.5f, 0.25f, 0.1f, 0.03f})
    for (int i = 0; i < 64; ++i) candidates.push_back(rm::Vec3f(u(rng), u(rng), u(rng)) * scale);
  candidates.push_back(rm::Vec3f(0.0f));
  PerIteration out;
  for (const rm::Vec3f& p : candidates) {
    const auto s = rm::evaluate<true>(deep->program, p);
    if (s.info.iterations != static_cast<float>(kLast + 1)) continue;
    out.point = p;
    out.found = true;
    break;
  }
  if (!out.found) return out;
  std::vector<FlopCounts> at;
  for (int n = kFirst; n <= kLast + 1; ++n)
    at.push_back(countAt(compile(withIterations(c.object, n), c.features)->program, out.point));
  out.iteration = at[1] - at[0];
  for (size_t k = 1; k < at.size(); ++k) {
    const FlopCounts d = at[k] - at[k - 1];
    EXPECT_EQ(d.flops(), out.iteration.flops()) << c.label << ": iteration " << kFirst + k;
    EXPECT_EQ(d.others(), out.iteration.others()) << c.label << ": iteration " << kFirst + k;
  }
  out.setup = at[0];
  for (int k = 0; k < kFirst; ++k) out.setup -= out.iteration;
  return out;
}

std::vector<Case> builtinCases() {
  const uint32_t trig = rm::kFeatureAll & ~rm::kFeatureBounds & ~rm::kFeaturePolynomialBulb;
  return {
      {"mandelbulb (polynomial, power 8)", "{mandelbulb: {iterations: %d}}"},
      {"mandelbulb (trig, power 8)", "{mandelbulb: {iterations: %d}}", trig},
      {"mandelbulb (polynomial, power 5)", "{mandelbulb: {power: 5, iterations: %d}}"},
      {"menger", "{menger: {iterations: %d}}"},
      {"mandelbox", "{mandelbox: {iterations: %d}}"},
      {"julia", "{julia: {iterations: %d}}"},
  };
}

std::vector<Case> formulaCases() {
  std::vector<Case> cases;
  for (const rm::FractalFormula& f : rm::fractalFormulas())
    cases.push_back({std::string("fractal: ") + f.name,
                     std::string("{fractal: {formula: ") + f.name + ", iterations: %d}}"});
  return cases;
}

void print(const Case& c, const PerIteration& r) {
  const FlopCounts& i = r.iteration;
  std::printf(
      "%-38s %4llu flops/iteration (add %llu sub %llu mul %llu div %llu sqrt %llu fma %llu min "
      "%llu "
      "max %llu; non-flops %llu) setup %llu flops\n",
      c.label.c_str(), (unsigned long long)i.flops(), (unsigned long long)i.add,
      (unsigned long long)i.sub, (unsigned long long)i.mul, (unsigned long long)i.div,
      (unsigned long long)i.sqrt, (unsigned long long)i.fma, (unsigned long long)i.min,
      (unsigned long long)i.max, (unsigned long long)i.others(),
      (unsigned long long)r.setup.flops());
}

TEST(FlopCount, EveryEstimatorHasAConstantCountPerIteration) {
  std::vector<Case> cases = builtinCases();
  for (const Case& c : formulaCases()) cases.push_back(c);
  for (const Case& c : cases) {
    const PerIteration r = perIteration(c);
    ASSERT_TRUE(r.found) << c.label << ": no point runs " << kLast + 1 << " iterations";
    EXPECT_GT(r.iteration.flops(), 0u) << c.label;
    print(c, r);
  }
}

// The power-8 polynomial iteration, from its formula (docs/PERFORMANCE.md): |z| 6 (one mul, two
// fma, sqrt); rho^2 3 (mul, fma); sqrt; 1 / rho; (x + iy) / rho 2 mul; six complex squarings at 5
// (re^2 a mul, re^2 - im^2 an fnma, 2 re im two muls); r^7 = (r^2)^3 r 4 mul; x' = A_im B_re + p.x
// and y' two fma, z' = A_re + p.z an add; dr = r^7 8 dr + 1 a mul and an fma. 55 flops: the 56 of
// the formula less the max of 1 / max(rho, eps), which the code takes as a select.
TEST(FlopCount, PolynomialMandelbulbIterationIsTheHandCount) {
  const PerIteration r = perIteration(builtinCases()[0]);
  ASSERT_TRUE(r.found);
  const FlopCounts& i = r.iteration;
  EXPECT_EQ(i.mul, 27u);
  EXPECT_EQ(i.fma, 12u);
  EXPECT_EQ(i.add, 1u);
  EXPECT_EQ(i.sub, 0u);
  EXPECT_EQ(i.div, 1u);
  EXPECT_EQ(i.sqrt, 2u);
  EXPECT_EQ(i.min + i.max, 0u);
  EXPECT_EQ(i.flops(), 56u - 1u);
  // Not flops: the bailout and on-axis compares, the selects of br, bi, ai, r, dr and z.
  EXPECT_EQ(i.cmp, 2u);
  EXPECT_EQ(i.select, 9u);
}

// Menger: three abs, a sorting network of three min and three max, three fma (3 v - 2), the
// edge shift (a compare, an add, a select): 13 flops. Julia: z^2 + c in 8 (nr: a mul, three fma,
// a sub) + 1 (2 zr) + 6 (three fma), |z'|^2 4 |z|^2 2 mul, the next |z|^2 7: 24. Mandelbox: the box
// fold 3 x (clamp 2 + fms 2), r^2 5, the sphere fold's max and division 2, z f s + p 7 (a mul,
// three fma), dr 3, the bailout's |z|^2 5: 34.
TEST(FlopCount, MengerJuliaAndMandelboxIterationsAreTheHandCounts) {
  const std::vector<Case> cases = builtinCases();
  EXPECT_EQ(perIteration(cases[3]).iteration.flops(), 13u);
  EXPECT_EQ(perIteration(cases[5]).iteration.flops(), 24u);
  EXPECT_EQ(perIteration(cases[4]).iteration.flops(), 34u);
}

bool sameBits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

// The counting type computes what float computes: every shape and formula, distance and surface
// info, at random points, bit for bit.
TEST(FlopCount, CountingLaneGivesTheFloatLanesBits) {
  std::vector<std::string> objects;
  for (const rm::ShapeEntry& e : rm::kShapeTable)
    objects.push_back("{" + std::string(e.name) + ": {}}");
  objects.push_back("{mandelbulb: {power: 5.5}}");
  for (const rm::FractalFormula& f : rm::fractalFormulas())
    objects.push_back(std::string("{fractal: {formula: ") + f.name + "}}");
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.6f, 1.6f);
  for (const std::string& object : objects) {
    for (const uint32_t features :
         {uint32_t(rm::kFeatureAll), rm::kFeatureAll & ~rm::kFeaturePolynomialBulb}) {
      const auto frame = compile(object, features);
      int bad = 0;
      for (int k = 0; k < 200; ++k) {
        const rm::Vec3f p(u(rng), u(rng), u(rng));
        const auto f = rm::evaluate<true>(frame->program, p);
        const auto c = rm::evaluate<true>(frame->program, rm::Vec3<CountedFloat>::from(p));
        if (!sameBits(f.distance, c.distance.v) || !sameBits(f.material, c.material.v) ||
            !sameBits(f.info.trap, c.info.trap.v) ||
            !sameBits(f.info.iterations, c.info.iterations.v))
          ++bad;
      }
      EXPECT_EQ(bad, 0) << object;
    }
  }
}

}  // namespace
