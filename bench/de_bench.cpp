// Distance-estimator throughput over a dense batch of points (no marching), per shape, through the
// compiled program as the renderer calls it. Run: ./build/bench/raymarch_bench
// GCC 12 false positive in its own AVX-512 headers once the kernels are instantiated on 512-bit
// packets (the BM_Fractal packet cases below; _mm512_undefined_ps self-initialises, GCC bug
// 105593). It must precede the kernel headers, whose inlined call sites the check looks at.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "scene/scene.h"
#include "sdf/evaluate.h"

namespace {

std::unique_ptr<rm::CompiledScene> compile(const std::string& object) {
  return rm::compileScene(rm::parseScene("object: " + object + "\n", "<bench>"));
}

std::vector<rm::Vec3f> points(float radius) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-radius, radius);
  std::vector<rm::Vec3f> pts(4096);
  for (auto& p : pts) p = rm::Vec3f(u(rng), u(rng), u(rng));
  return pts;
}

void run(benchmark::State& state, const std::string& object, float radius) {
  const auto frame = compile(object);
  const auto pts = points(radius);
  for (auto _ : state) {
    float sum = 0.0f;
    for (const auto& p : pts) sum += rm::distanceAt(frame->program, p);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(pts.size()));
}

void BM_Mandelbulb(benchmark::State& s) { run(s, "{mandelbulb: {}}", 1.2f); }
void BM_Menger(benchmark::State& s) { run(s, "{menger: {}}", 1.2f); }
void BM_Mandelbox(benchmark::State& s) { run(s, "{mandelbox: {}}", 4.0f); }
void BM_Julia(benchmark::State& s) { run(s, "{julia: {}}", 1.2f); }
void BM_Sphere(benchmark::State& s) { run(s, "{sphere: {}}", 2.0f); }
void BM_CsgScene(benchmark::State& s) {
  run(s,
      "{union: [{box: {rounding: 0.1}}, {sphere: {radius: 0.5}, translate: [1, 0, 0]},"
      " {torus: {}, rotate: [90, 0, 0]}], blend: 0.1}",
      2.0f);
}

}  // namespace

BENCHMARK(BM_Mandelbulb);
BENCHMARK(BM_Menger);
BENCHMARK(BM_Mandelbox);
BENCHMARK(BM_Julia);
BENCHMARK(BM_Sphere);
BENCHMARK(BM_CsgScene);
BENCHMARK_MAIN();

// --- Fractal estimator variants (appended): trig vs polynomial Mandelbulb, bounding spheres on
// vs off, scalar floats vs SIMD packets (rm::FloatPack), over the same points as the cases above.
// Names: BM_Fractal/<shape>/<form>/<bounds|nobounds>/<scalar|packet>.
#include <algorithm>

#include "core/counting_lanes.h"
#include "core/simd_lanes.h"

namespace {

std::unique_ptr<rm::CompiledScene> compileWith(const std::string& object, uint32_t features) {
  rm::Scene scene = rm::parseScene("object: " + object + "\n", "<bench>");
  scene.settings.features = features;
  return rm::compileScene(scene);
}

// Morton order of a 32^3 grid over the cube: neighbouring points share packets, as neighbouring
// pixels' rays do (random order is the worst case for a per-packet early exit).
std::vector<rm::Vec3f> coherent(std::vector<rm::Vec3f> pts, float radius) {
  const auto key = [radius](const rm::Vec3f& p) {
    const auto cell = [radius](float v) {
      return static_cast<uint32_t>(
          std::min(31.0f, std::max(0.0f, (v + radius) / (2 * radius) * 32)));
    };
    uint32_t k = 0, c[3] = {cell(p.x), cell(p.y), cell(p.z)};
    for (int b = 4; b >= 0; --b)
      for (int a = 0; a < 3; ++a) k = k << 1 | ((c[a] >> b) & 1);
    return k;
  };
  std::stable_sort(pts.begin(), pts.end(),
                   [&](const rm::Vec3f& a, const rm::Vec3f& b) { return key(a) < key(b); });
  return pts;
}

// The useful work over a point set, counted once before timing (src/core/counting_lanes.h): the
// flops each point's scalar evaluation executes (what its lane does until it finishes; a packet's
// idle lanes count nothing) and its iterations (the surface info's count). Reported as rates,
// GFLOP (per second) and lane iterations per second (Glane-it), and per evaluation; for packets
// also the lane occupancy: useful lane iterations over those the packets run, each packet as long
// as its slowest lane.
void reportWork(benchmark::State& state, const rm::Program& prog, const float* x, const float* y,
                const float* z, size_t n, bool packet) {
  const rm::FlopCounts before = rm::flopCounts;
  double iterations = 0.0, packetIterations = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const rm::Vec3f p(x[i], y[i], z[i]);
    (void)rm::distanceAt(prog, rm::Vec3<rm::CountedFloat>::from(p));
    iterations += rm::evaluate<true>(prog, p).info.iterations;
  }
  for (size_t i = 0; packet && i < n; i += rm::kPackWidth) {
    float most = 0.0f;
    for (int k = 0; k < rm::kPackWidth; ++k)
      most = std::max(
          most, rm::evaluate<true>(prog, rm::Vec3f(x[i + k], y[i + k], z[i + k])).info.iterations);
    packetIterations += most * rm::kPackWidth;
  }
  const double flops = static_cast<double>((rm::flopCounts - before).flops());
  const double passes = static_cast<double>(state.iterations());
  using C = benchmark::Counter;
  state.counters["GFLOP"] = C(flops * passes * 1e-9, C::kIsRate);
  state.counters["Glane-it"] = C(iterations * passes * 1e-9, C::kIsRate);
  state.counters["flops/eval"] = C(flops / static_cast<double>(n));
  state.counters["it/eval"] = C(iterations / static_cast<double>(n));
  if (packet && packetIterations > 0.0)
    state.counters["lane_occ"] = C(iterations / packetIterations);
}

void BM_Fractal(benchmark::State& state, const std::string& object, float radius, bool poly,
                bool bounds, bool packet, bool sorted = false) {
  uint32_t features = rm::kFeatureAll;
  if (!poly) features &= ~rm::kFeaturePolynomialBulb;
  if (!bounds) features &= ~rm::kFeatureBounds;
  const auto frame = compileWith(object, features);
  const auto pts = sorted ? coherent(points(radius), radius) : points(radius);
  constexpr int W = rm::kPackWidth;
  const size_t n = pts.size() / W * W;
  std::vector<float, xsimd::aligned_allocator<float>> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) x[i] = pts[i].x, y[i] = pts[i].y, z[i] = pts[i].z;
  for (auto _ : state) {
    if (packet) {
      rm::FloatPack sum(0.0f);
      for (size_t i = 0; i < n; i += W) {
        const rm::Vec3<rm::FloatPack> p(rm::FloatPack::load_aligned(&x[i]),
                                        rm::FloatPack::load_aligned(&y[i]),
                                        rm::FloatPack::load_aligned(&z[i]));
        sum += rm::distanceAt(frame->program, p);
      }
      benchmark::DoNotOptimize(sum);
    } else {
      float sum = 0.0f;
      for (size_t i = 0; i < n; ++i)
        sum += rm::distanceAt(frame->program, rm::Vec3f(x[i], y[i], z[i]));
      benchmark::DoNotOptimize(sum);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  reportWork(state, frame->program, x.data(), y.data(), z.data(), n, packet);
}

}  // namespace

#define RM_FRACTAL_BENCH(label, object, radius, poly)                                           \
  BENCHMARK_CAPTURE(BM_Fractal, label / nobounds / scalar, object, radius, poly, false, false); \
  BENCHMARK_CAPTURE(BM_Fractal, label / bounds / scalar, object, radius, poly, true, false);    \
  BENCHMARK_CAPTURE(BM_Fractal, label / nobounds / packet, object, radius, poly, false, true);  \
  BENCHMARK_CAPTURE(BM_Fractal, label / bounds / packet, object, radius, poly, true, true)

RM_FRACTAL_BENCH(mandelbulb / trig, "{mandelbulb: {}}", 1.2f, false);
RM_FRACTAL_BENCH(mandelbulb / poly, "{mandelbulb: {}}", 1.2f, true);
RM_FRACTAL_BENCH(menger / -, "{menger: {}}", 1.2f, true);
RM_FRACTAL_BENCH(mandelbox / -, "{mandelbox: {}}", 4.0f, true);
RM_FRACTAL_BENCH(julia / -, "{julia: {}}", 1.2f, true);
// Packets of spatially coherent points (Morton order), the renderer's case.
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly / nobounds / packet - coherent, "{mandelbulb: {}}",
                  1.2f, true, false, true, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly / bounds / packet - coherent, "{mandelbulb: {}}",
                  1.2f, true, true, true, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / trig / nobounds / packet - coherent, "{mandelbulb: {}}",
                  1.2f, false, false, true, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / trig / bounds / packet - coherent, "{mandelbulb: {}}",
                  1.2f, false, true, true, true);
BENCHMARK_CAPTURE(BM_Fractal, julia / - / nobounds / packet - coherent, "{julia: {}}", 1.2f, true,
                  false, true, true);
BENCHMARK_CAPTURE(BM_Fractal, julia / - / bounds / packet - coherent, "{julia: {}}", 1.2f, true,
                  true, true, true);
// Points mostly beyond the bound (a cube of half width 3: 95% of them beyond the Mandelbulb's
// R + margin = 1.17), as along the first steps of rays that start away from the fractal.
RM_FRACTAL_BENCH(mandelbulb / poly - wide, "{mandelbulb: {}}", 3.0f, true);
RM_FRACTAL_BENCH(mandelbulb / trig - wide, "{mandelbulb: {}}", 3.0f, false);

// Iteration programs (scene-file fractals) against the built-ins they write out, bounds off so
// that both iterate at every point (issue 13: within 20 % of the built-in). Run:
//   ./build/bench/raymarch_bench --benchmark_filter='program|builtin'
#define RM_PROGRAM_BENCH(label, builtinObject, programObject, radius)                              \
  BENCHMARK_CAPTURE(BM_Fractal, label / builtin / packet - coherent, builtinObject, radius, false, \
                    false, true, true);                                                            \
  BENCHMARK_CAPTURE(BM_Fractal, label / program / packet - coherent, programObject, radius, false, \
                    false, true, true)
RM_PROGRAM_BENCH(mandelbox, "{mandelbox: {iterations: 12}}",
                 "{fractal: {iterations: 12, steps: [{box_fold: {}}, {sphere_fold: {}}, "
                 "{scale: {factor: 2}}, {add_c: {}}]}}",
                 4.0f);
RM_PROGRAM_BENCH(
    menger, "{menger: {iterations: 8}}",
    "{fractal: {iterations: 8, bailout: 1e9, estimate: box, steps: [{menger_fold: {}}]}}", 1.2f);
RM_PROGRAM_BENCH(mandelbulb, "{mandelbulb: {iterations: 22}}",
                 "{fractal: {iterations: 22, bailout: 2.5, estimate: log, steps: [{mandelbulb: "
                 "{power: 8}}, {add_c: {}}]}}",
                 1.2f);
RM_PROGRAM_BENCH(
    julia, "{julia: {}}",
    "{fractal: {iterations: 12, bailout: 4, estimate: log, steps: [{quaternion_square: "
    "{}}, {julia_c: {c: [-0.291, -0.399, 0.339, 0.437]}}]}}",
    1.2f);
