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

#include <cmath>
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
#include <bit>
#include <type_traits>

#include "core/counting_lanes.h"
#include "core/simd_lanes.h"
#include "core/twin_lanes.h"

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

// The iterations an evaluation runs: the surface info's count, less the fraction the Mandelbulb
// adds to an escaped orbit's (its smooth count).
float iterationsAt(const rm::Program& prog, const rm::Vec3f& p) {
  return std::floor(rm::evaluate<true>(prog, p).info.iterations);
}

// The useful work over a point set, counted once before timing (src/core/counting_lanes.h): the
// flops each point's scalar evaluation executes (what its lane does until it finishes; a packet's
// idle lanes count nothing) and its iterations (the surface info's count). Reported as rates,
// GFLOP (per second) and lane iterations per second (Glane-it), and per evaluation; for packets
// also the lane occupancy: useful lane iterations over those the packets run, each packet as long
// as its slowest lane.
void reportWork(benchmark::State& state, const rm::Program& prog, const float* x, const float* y,
                const float* z, size_t n, int width, double extraPerIteration = 0.0) {
  const rm::FlopCounts before = rm::flopCounts;
  double iterations = 0.0, packetIterations = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const rm::Vec3f p(x[i], y[i], z[i]);
    (void)rm::distanceAt(prog, rm::Vec3<rm::CountedFloat>::from(p));
    iterations += iterationsAt(prog, p);
  }
  for (size_t i = 0; width > 1 && i < n; i += width) {
    float most = 0.0f;
    for (int k = 0; k < width; ++k)
      most = std::max(most, iterationsAt(prog, rm::Vec3f(x[i + k], y[i + k], z[i + k])));
    packetIterations += most * width;
  }
  const double flops =
      static_cast<double>((rm::flopCounts - before).flops()) + extraPerIteration * iterations;
  const double passes = static_cast<double>(state.iterations());
  using C = benchmark::Counter;
  state.counters["GFLOP"] = C(flops * passes * 1e-9, C::kIsRate);
  state.counters["Glane-it"] = C(iterations * passes * 1e-9, C::kIsRate);
  state.counters["flops/eval"] = C(flops / static_cast<double>(n));
  state.counters["it/eval"] = C(iterations / static_cast<double>(n));
  if (width > 1 && packetIterations > 0.0)
    state.counters["lane_occ"] = C(iterations / packetIterations);
}

// The sum of the distances at n points (SoA arrays), a lane group of type F at a time.
template <class F, int W>
float sumOver(const rm::Program& prog, const float* x, const float* y, const float* z, size_t n) {
  F sum(0.0f);
  alignas(64) float lanes[W];
  for (size_t i = 0; i < n; i += W) {
    const auto load = [](const float* p) {
      if constexpr (W == 1)
        return *p;
      else if constexpr (W == rm::kPackWidth)
        return rm::FloatPack::load_aligned(p);
      else
        return rm::TwinPack::load(p);
    };
    sum += rm::distanceAt(prog, rm::Vec3<F>(load(x + i), load(y + i), load(z + i)));
  }
  if constexpr (W == 1)
    return sum;
  else if constexpr (W == rm::kPackWidth)
    return xsimd::hadd(sum);
  else {
    sum.store(lanes);
    float s = 0.0f;
    for (float v : lanes) s += v;
    return s;
  }
}

// packet: one FloatPack at a time; twin: a TwinPack (two packets, two dependency chains).
void BM_Fractal(benchmark::State& state, const std::string& object, float radius, bool poly,
                bool bounds, bool packet, bool sorted = false, bool twin = false) {
  uint32_t features = rm::kFeatureAll;
  if (!poly) features &= ~rm::kFeaturePolynomialBulb;
  if (!bounds) features &= ~rm::kFeatureBounds;
  const auto frame = compileWith(object, features);
  const auto pts = sorted ? coherent(points(radius), radius) : points(radius);
  const int width = !packet ? 1 : twin ? rm::kTwinWidth : rm::kPackWidth;
  const size_t n = pts.size() / width * width;
  std::vector<float, xsimd::aligned_allocator<float>> x(n), y(n), z(n);
  for (size_t i = 0; i < n; ++i) x[i] = pts[i].x, y[i] = pts[i].y, z[i] = pts[i].z;
  const auto sum = width == 1                ? sumOver<float, 1>
                   : width == rm::kPackWidth ? sumOver<rm::FloatPack, rm::kPackWidth>
                                             : sumOver<rm::TwinPack, rm::kTwinWidth>;
  for (auto _ : state)
    benchmark::DoNotOptimize(sum(frame->program, x.data(), y.data(), z.data(), n));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  reportWork(state, frame->program, x.data(), y.data(), z.data(), n, packet ? width : 0);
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
// Two packets as one lane type (TwinPack): two dependency chains, 32 lanes waiting for the slowest.
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly / nobounds / twin, "{mandelbulb: {}}", 1.2f, true,
                  false, true, false, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly / nobounds / twin - coherent, "{mandelbulb: {}}",
                  1.2f, true, false, true, true, true);
BENCHMARK_CAPTURE(BM_Fractal, menger / - / nobounds / twin, "{menger: {}}", 1.2f, true, false, true,
                  false, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbox / - / nobounds / twin, "{mandelbox: {}}", 4.0f, true, false,
                  true, false, true);
BENCHMARK_CAPTURE(BM_Fractal, julia / - / nobounds / twin, "{julia: {}}", 1.2f, true, false, true,
                  false, true);
// Points inside the set (a cube of half width 0.3: every lane runs all 22 iterations), so that the
// packet loop's rate is the iteration's alone, without divergence.
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly - interior / nobounds / packet, "{mandelbulb: {}}",
                  0.3f, true, false, true);
BENCHMARK_CAPTURE(BM_Fractal, mandelbulb / poly - interior / nobounds / twin, "{mandelbulb: {}}",
                  0.3f, true, false, true, false, true);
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
// The named formulas not written out above, on the same kind of points (bounds off).
#define RM_FORMULA_BENCH(name, radius)                              \
  BENCHMARK_CAPTURE(BM_Fractal, formula / name / nobounds / packet, \
                    "{fractal: {formula: " #name "}}", radius, true, false, true)
RM_FORMULA_BENCH(amazing_box, 4.0f);
RM_FORMULA_BENCH(menger_kifs, 1.5f);
RM_FORMULA_BENCH(sierpinski_tetrahedron, 1.5f);
RM_FORMULA_BENCH(octahedral_kifs, 1.2f);
RM_FORMULA_BENCH(icosahedral_kifs, 1.2f);
RM_FORMULA_BENCH(pseudo_kleinian, 2.0f);
RM_FORMULA_BENCH(apollonian, 2.0f);
RM_FORMULA_BENCH(quaternion_mandelbrot, 1.5f);

// --- Experiment: the polynomial Mandelbulb streamed (AVX-512 only). K packets of orbits are in
// flight; a lane whose orbit ends waits, frozen, until T lanes of its packet have ended; then their
// estimates are scattered to their points and the next points expanded into those lanes. So the
// lanes stay occupied after divergence (the packet loop above waits for a packet's slowest lane),
// and the K packets' iterations are K independent dependency chains. Each lane computes what the
// scalar evaluation computes for its point (the same functions of mandelbulb.h), checked bit for
// bit before timing. Names: BM_BulbStream/<K>/<T>.
#if defined(__AVX512F__) && defined(__BMI2__)
#include <immintrin.h>

#include "sdf/fractals/mandelbulb.h"

namespace {

using P = rm::FloatPack;

// rho and 1 / rho without the divider: rsqrt14 and one Newton step (about 2 ulp; not the
// estimator's bits), rho = rho2 / rho.
struct FastRho {
  void operator()(const P& rho2, P& rho, P& inv) const {
    const P y = _mm512_rsqrt14_ps(rho2);
    inv = y * rm::fnma(rho2 * P(0.5f), y * y, P(1.5f));
    rho = rho2 * inv;
  }
};

template <int K, class Rho = rm::Mandelbulb::ExactRho>
struct BulbStream {
  float power;
  int n, iterations, threshold;
  P px[K], py[K], pz[K], zx[K], zy[K], zz[K], dr[K], r[K], it[K];
  __m512i idx[K];
  __mmask16 active[K], pending[K];
  const float *x, *y, *z;
  float* out;
  int count, next;
  int64_t steps = 0;    // packet iterations run
  float *endR, *endDr;  // the ended orbits' r and dr, count of them, in the order they ended
  int* endIdx;          // and their points
  int ended;

  // The lanes `lanes` of packet k take the next points (as many as are left); the others of them
  // stay empty (orbit 0, a fixed point).
  void refill(int k, __mmask16 lanes) {
    const int take = std::min(__builtin_popcount(lanes), count - next);
    const __mmask16 load = static_cast<__mmask16>(_pdep_u32((1u << take) - 1u, lanes));
    const P zero(0.0f);
    px[k] = _mm512_mask_expandloadu_ps(_mm512_mask_mov_ps(px[k], lanes, zero), load, x + next);
    py[k] = _mm512_mask_expandloadu_ps(_mm512_mask_mov_ps(py[k], lanes, zero), load, y + next);
    pz[k] = _mm512_mask_expandloadu_ps(_mm512_mask_mov_ps(pz[k], lanes, zero), load, z + next);
    zx[k] = _mm512_mask_mov_ps(zx[k], lanes, px[k]);
    zy[k] = _mm512_mask_mov_ps(zy[k], lanes, py[k]);
    zz[k] = _mm512_mask_mov_ps(zz[k], lanes, pz[k]);
    dr[k] = _mm512_mask_mov_ps(dr[k], lanes, P(1.0f));
    it[k] = _mm512_mask_mov_ps(it[k], lanes, zero);
    const __m512i iota = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    idx[k] =
        _mm512_mask_expand_epi32(idx[k], load, _mm512_add_epi32(_mm512_set1_epi32(next), iota));
    active[k] = static_cast<__mmask16>((active[k] & ~lanes) | load);
    next += take;
  }

  // The top of an iteration in packet k: the bailout test of the lanes that go on; the ended
  // ones out and new points in once T have ended (or none goes on).
  void top(int k, const P& bailout) {
    for (;;) {
      const __mmask16 atMax =
          _mm512_cmp_ps_mask(it[k], P(static_cast<float>(iterations)), _CMP_GE_OQ);
      const __mmask16 test = static_cast<__mmask16>(active[k] & ~atMax);
      r[k] = _mm512_mask_mov_ps(r[k], test, rm::length(rm::Vec3<P>(zx[k], zy[k], zz[k])));
      const __mmask16 escaped = _mm512_mask_cmp_ps_mask(test, r[k], bailout, _CMP_NLE_UQ);
      const __mmask16 stopped = static_cast<__mmask16>(active[k] & (atMax | escaped));
      active[k] = static_cast<__mmask16>(active[k] & ~stopped);
      pending[k] = static_cast<__mmask16>(pending[k] | stopped);
      const bool flush = __builtin_popcount(pending[k]) >= threshold || (!active[k] && pending[k]);
      if (!flush) return;
      // The ended orbits' r and dr kept in order; their estimates are taken at the end (finish).
      const __mmask16 lanes = pending[k];
      _mm512_mask_compressstoreu_ps(endR + ended, lanes, r[k]);
      _mm512_mask_compressstoreu_ps(endDr + ended, lanes, dr[k]);
      _mm512_mask_compressstoreu_epi32(endIdx + ended, lanes, idx[k]);
      ended += __builtin_popcount(lanes);
      pending[k] = 0;
      if (next == count) return;
      refill(k, lanes);
    }
  }

  // The estimates of the ended orbits, whole packets at a time, to their points.
  void finish() {
    for (int j = 0; j < ended; j += rm::kPackWidth) {
      const __mmask16 m =
          static_cast<__mmask16>(ended - j >= 16 ? 0xffff : (1u << (ended - j)) - 1u);
      const P de = rm::Mandelbulb::logEstimate(P(_mm512_maskz_loadu_ps(m, endR + j)),
                                               P(_mm512_maskz_loadu_ps(m, endDr + j)));
      _mm512_mask_i32scatter_ps(out, m, _mm512_maskz_loadu_epi32(m, endIdx + j), de, 4);
    }
  }

  void run(const P& bailout) {
    next = 0;
    ended = 0;
    for (int k = 0; k < K; ++k) {
      active[k] = pending[k] = 0;
      refill(k, 0xffff);
    }
    for (;;) {
      bool any = false;
      for (int k = 0; k < K; ++k) {
        top(k, bailout);
        any = any || active[k] || pending[k];
      }
      if (!any) return finish();
      steps += K;
      for (int k = 0; k < K; ++k) {
        P rpm1;
        const rm::Vec3<P> zn = rm::Mandelbulb::polynomialMap<rm::Mandelbulb::kPower8>(
            rm::Vec3<P>(zx[k], zy[k], zz[k]), r[k], n, rm::Vec3<P>(px[k], py[k], pz[k]), rpm1,
            Rho());
        const __mmask16 a = active[k];
        dr[k] = _mm512_mask_mov_ps(dr[k], a, rm::Mandelbulb::derivative(rpm1, power, dr[k]));
        zx[k] = _mm512_mask_mov_ps(zx[k], a, zn.x);
        zy[k] = _mm512_mask_mov_ps(zy[k], a, zn.y);
        zz[k] = _mm512_mask_mov_ps(zz[k], a, zn.z);
        it[k] = _mm512_mask_add_ps(it[k], a, it[k], P(1.0f));
      }
    }
  }
};

// Exact (fast = false): every estimate the scalar one's bits. Fast (FastRho): all but 1 % within
// 1e-3 relative or 1e-5 absolute of it (chaotic boundary points differ more; counted as `off`), and
// 5 more flops an iteration (rsqrt14 as 1, the Newton step 5, rho 1, for the square root and the
// division).
template <int K, bool kFast>
void streamBulb(benchmark::State& state, int threshold, float radius) {
  const auto frame = compileWith("{mandelbulb: {}}", rm::kFeatureAll & ~rm::kFeatureBounds);
  const rm::Program& prog = frame->program;
  const float* prm = prog.params + prog.code[0].param;
  const auto pts = points(radius);
  const size_t n = pts.size();
  std::vector<float> x(n), y(n), z(n), out(n), endR(n), endDr(n);
  std::vector<int> endIdx(n);
  for (size_t i = 0; i < n; ++i) x[i] = pts[i].x, y[i] = pts[i].y, z[i] = pts[i].z;
  BulbStream<K, std::conditional_t<kFast, FastRho, rm::Mandelbulb::ExactRho>> s;
  s.power = prm[0], s.n = static_cast<int>(prm[0]), s.iterations = static_cast<int>(prm[1]);
  s.threshold = threshold;
  s.x = x.data(), s.y = y.data(), s.z = z.data(), s.out = out.data();
  s.endR = endR.data(), s.endDr = endDr.data(), s.endIdx = endIdx.data();
  s.count = static_cast<int>(n);
  const P bailout(prm[2]);
  s.run(bailout);
  int off = 0;
  for (size_t i = 0; i < n; ++i) {
    const float d = rm::distanceAt(prog, pts[i]);
    off += kFast ? !(std::fabs(out[i] - d) <= std::max(1e-3f * std::fabs(d), 1e-5f))
                 : std::bit_cast<uint32_t>(out[i]) != std::bit_cast<uint32_t>(d);
  }
  if (off > (kFast ? static_cast<int>(n) / 100 : 0)) {
    state.SkipWithError("streamed estimates differ from the scalar ones");
    return;
  }
  const int64_t steps = s.steps;
  for (auto _ : state) {
    s.run(bailout);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  // Useful lane iterations over those the packets run, and the packet iterations per second.
  double iterations = 0.0;
  for (size_t i = 0; i < n; ++i) iterations += iterationsAt(prog, pts[i]);
  state.counters["lane_occ"] = iterations / (static_cast<double>(steps) * rm::kPackWidth);
  state.counters["Gpacket-it"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(state.iterations()) * 1e-9,
      benchmark::Counter::kIsRate);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
  reportWork(state, prog, x.data(), y.data(), z.data(), n, 0, kFast ? 5.0 : 0.0);
  state.counters["off"] = off;
}

template <bool kFast>
void BM_BulbStream(benchmark::State& state, int k, int threshold, float radius) {
  if (k == 1) streamBulb<1, kFast>(state, threshold, radius);
  if (k == 2) streamBulb<2, kFast>(state, threshold, radius);
  if (k == 4) streamBulb<4, kFast>(state, threshold, radius);
  if (k == 6) streamBulb<6, kFast>(state, threshold, radius);
}
void BM_BulbStream(benchmark::State& state, int k, int threshold, float radius = 1.2f) {
  BM_BulbStream<false>(state, k, threshold, radius);
}
void BM_BulbStreamFast(benchmark::State& state, int k, int threshold, float radius = 1.2f) {
  BM_BulbStream<true>(state, k, threshold, radius);
}

}  // namespace

BENCHMARK_CAPTURE(BM_BulbStream, K1 / T1, 1, 1);
BENCHMARK_CAPTURE(BM_BulbStream, K1 / T8, 1, 8);
BENCHMARK_CAPTURE(BM_BulbStream, K2 / T1, 2, 1);
BENCHMARK_CAPTURE(BM_BulbStream, K2 / T8, 2, 8);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T1, 4, 1);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T4, 4, 4);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T6, 4, 6);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T8, 4, 8);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T10, 4, 10);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T12, 4, 12);
BENCHMARK_CAPTURE(BM_BulbStream, K6 / T8, 6, 8);
// T = 16: a packet takes new points only once all its lanes have ended, as the packet loop does;
// K such packets interleaved are the chains without the refill.
BENCHMARK_CAPTURE(BM_BulbStream, K1 / T16, 1, 16);
BENCHMARK_CAPTURE(BM_BulbStream, K2 / T16, 2, 16);
BENCHMARK_CAPTURE(BM_BulbStream, K4 / T16, 4, 16);
BENCHMARK_CAPTURE(BM_BulbStreamFast, K4 / T8, 4, 8);
// Inside the set (bench/de_bench.cpp's interior cases): every orbit runs 22 iterations, so the
// stream's own cost per iteration shows, without divergence to win back.
BENCHMARK_CAPTURE(BM_BulbStream, interior / K1 / T16, 1, 16, 0.3f);
BENCHMARK_CAPTURE(BM_BulbStream, interior / K2 / T16, 2, 16, 0.3f);
BENCHMARK_CAPTURE(BM_BulbStream, interior / K4 / T16, 4, 16, 0.3f);
BENCHMARK_CAPTURE(BM_BulbStreamFast, interior / K4 / T16, 4, 16, 0.3f);
#endif
