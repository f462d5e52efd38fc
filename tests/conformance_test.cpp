// The conformance suite: what every lane type and every renderer must compute, checked against the
// scalar reference. Two parts:
//   LaneConformance (typed on the lane type: float, the xsimd packet, the two-packet group the
//     packet tracer uses): the transcendental functions, the distance of every shape and operator
//     with its material and surface info, marching hit distances and whole small images, lane by
//     lane against the scalar evaluation. Expected: the same bits (one math implementation, no
//     implicit FMA contraction); the tolerance is zero.
//   RendererConformance (one instance per renderer): every example, rendered small, pixel by
//     pixel and PNG byte for byte against the per-pixel pipeline call a CUDA thread makes; tiles
//     and sample ranges merged into the same film; cancellation. The GPU renderer runs on its
//     CPU emulation everywhere (each launch strategy, and in the hybrid renderer), and on a CUDA
//     device where there is one (skipped with the reason elsewhere); there the tolerance is the
//     one docs/PERFORMANCE.md states for GPUs, and the exact-match count is printed.
// Adding a lane type or a backend means adding it to a list below, nothing more.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "backends/backends.h"
#include "backends/cpu/cpu_renderer.h"
#include "backends/gpu/gpu_renderer.h"
#include "backends/gpu/host_runtime.h"
#include "backends/hybrid/hybrid_renderer.h"
#include "core/twin_lanes.h"
#include "engine/renderer.h"
#include "engine/still.h"
#include "engine/tasks.h"
#include "film_compare.h"
#include "io/image_output.h"
#include "render/pixel.h"
#include "scene/scene.h"
#include "sdf/shape_table.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Lane types.

template <class F>
struct LaneIo;
template <>
struct LaneIo<float> {
  static constexpr int kWidth = 1;
  static float load(const float* p) { return *p; }
  static void store(float v, float* p) { *p = v; }
};
template <>
struct LaneIo<rm::FloatPack> {
  static constexpr int kWidth = rm::kPackWidth;
  static rm::FloatPack load(const float* p) { return rm::FloatPack::load_aligned(p); }
  static void store(const rm::FloatPack& v, float* p) { v.store_aligned(p); }
};
template <>
struct LaneIo<rm::TwinPack> {
  static constexpr int kWidth = rm::kTwinWidth;
  static rm::TwinPack load(const float* p) { return rm::TwinPack::load(p); }
  static void store(const rm::TwinPack& v, float* p) { v.store(p); }
};

template <class F>
void storeMask(const rm::MaskOf<F>& m, float* p) {
  LaneIo<F>::store(rm::select(m, F(1.0f), F(0.0f)), p);
}

constexpr int kMaxWidth = 64;
struct alignas(64) Lanes {
  float v[kMaxWidth];
};

bool sameBits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

std::shared_ptr<rm::CompiledScene> compileText(const std::string& text) {
  return rm::compileScene(rm::parseScene(text, "conformance"));
}

// Every registered shape with its default parameters, and every operator and transform around a
// pair of shapes: what the scene language can express, one node each.
std::vector<std::string> shapeAndOperatorNodes() {
  std::vector<std::string> nodes;
  for (const rm::ShapeEntry& e : rm::kShapeTable)
    nodes.push_back("{" + std::string(e.name) + ": {}}");
  const std::string pair =
      "[{sphere: {radius: 0.7}, translate: [0.3, 0, 0]}, {box: {size: [0.5, 0.6, 0.4]}}]";
  for (const char* op : {"union", "intersection", "subtraction"}) {
    nodes.push_back("{" + std::string(op) + ": " + pair + "}");
    nodes.push_back("{" + std::string(op) + ": " + pair + ", blend: 0.3}");
  }
  nodes.push_back("{torus: {}, translate: [0.2, -0.3, 0.1], rotate: [20, 30, 40], scale: 0.8}");
  nodes.push_back("{capsule: {}, rotate: {axis: [1, 1, 0], angle: 33}}");
  nodes.push_back("{cylinder: {}, mirror: [x, z], translate: [0.4, 0, 0.3]}");
  nodes.push_back("{sphere: {radius: 0.3}, repeat: {period: [1, 1, 0]}}");
  nodes.push_back("{sphere: {radius: 0.2}, repeat: {period: [0.5, 0.5, 0.5], limit: [2, 1, 2]}}");
  // The shaping operators (every shape above is in the table already).
  nodes.push_back("{box: {size: [0.4, 0.2, 0.7]}, twist: 70, elongate: [0.1, 0, 0.2]}");
  nodes.push_back("{capsule: {}, bend: 40, scale: [1.2, 0.8, 0.9]}");
  nodes.push_back("{union: [{sphere: {radius: 0.2}, translate: [0.7, 0, 0]}], circular_array: 5}");
  nodes.push_back("{torus: {}, offset: 0.05, shell: 0.08}");
  nodes.push_back("{text: {string: Ag, size: 0.8}, extrude: 0.2}");
  nodes.push_back("{polygon: {points: [[0, 0], [0.8, 0.1], [0.3, 0.7]]}, revolve: 0.4}");
  nodes.push_back("{mix: " + pair + ", amount: 0.35}");
  nodes.push_back("{mandelbulb: {power: 5.5}}");  // the trig form
  nodes.push_back("{menger: {iterations: 3}, scale: 1.3, rotate: [0, 0, 45]}");
  nodes.push_back("{union: [{julia: {}}, {mandelbox: {}, scale: 0.25}], blend: 0.1}");
  // Mandelbulber's formulas as steps (src/sdf/fractals/mandelbulber/).
  for (const char* steps :
       {"{menger_sponge: {}}",
        "{abs_fold: {axes: [x]}}, {ifs_fold: {direction: [1, 1, 0], "
        "rotation: [10, 0, 5]}}, {kaleidoscopic_ifs: {scale: 2.5, offset: [1, 1, 1], edge: [0.9, "
        "0, 0], rotation: [0, 20, 0], menger_sponge_mode: true}}",
        "{mandelbulb_latitude: {alpha_angle_offset: 10}}, {add_c: {derivative: false}}",
        "{mandelbulb_power2: {}}, {add_c: {derivative: false}}",
        "{hypercomplex: {}}, {add_c: {derivative: false}}",
        "{quaternion: {}}, {add_c: {derivative: false}}",
        "{box_fold_bulb_pow2: {analytic: true}}, {add_c: {derivative: false}}",
        "{xenodreambuie: {power: 5}}, {add_c: {derivative: false}}", "{aexion: {}}",
        "{generalized_fold_box: {type: 5, melt: 0.05}}, {add_c: {derivative: false}}",
        "{menger_mod1: {rotation: [0, 0, 20], box_offset_enabled: true, box_offset: [0.1, 0, "
        "0], final_scale: true}}",
        "{mandelbox_rotated_fold: {rotation_neg_1: [5, 0, 0], rotation_pos_2: [0, 0, 9]}}, "
        "{mandelbox: {box_fold: false}}, {add_c: {derivative: false}}"})
    nodes.push_back(std::string("{fractal: {iterations: 6, bailout: 10, steps: [") + steps + "]}}");
  return nodes;
}

template <class F>
class LaneConformance : public ::testing::Test {};

using LaneTypes = ::testing::Types<float, rm::FloatPack, rm::TwinPack>;
class LaneName {
 public:
  template <class F>
  static std::string GetName(int) {
    if (std::is_same_v<F, float>) return "float";
    if (std::is_same_v<F, rm::FloatPack>) return "FloatPack";
    return "TwinPack";
  }
};
TYPED_TEST_SUITE(LaneConformance, LaneTypes, LaneName);

// fn applied to packets of random arguments, against fn on each lane's float, bit for bit.
template <class F, class Fn>
int mathMismatches(Fn fn, float lo, float hi, float lo2, float hi2, std::mt19937& rng) {
  constexpr int W = LaneIo<F>::kWidth;
  std::uniform_real_distribution<float> u(lo, hi), v(lo2, hi2);
  int bad = 0;
  for (int k = 0; k < 4000; ++k) {
    Lanes a, b, out;
    for (int i = 0; i < W; ++i) a.v[i] = u(rng), b.v[i] = v(rng);
    LaneIo<F>::store(fn(LaneIo<F>::load(a.v), LaneIo<F>::load(b.v)), out.v);
    for (int i = 0; i < W; ++i)
      if (!sameBits(out.v[i], fn(a.v[i], b.v[i])) && ++bad <= 3)
        ADD_FAILURE() << "arguments " << a.v[i] << ", " << b.v[i] << ": lane " << out.v[i]
                      << ", scalar " << fn(a.v[i], b.v[i]);
  }
  return bad;
}

TYPED_TEST(LaneConformance, MathFunctionsMatchTheScalarOnesBitForBit) {
  using F = TypeParam;
  std::mt19937 rng(7);
  auto log = [](auto x, auto) { return rm::log(x); };
  auto exp = [](auto x, auto) { return rm::exp(x); };
  auto sin = [](auto x, auto) { return rm::sin(x); };
  auto cos = [](auto x, auto) { return rm::cos(x); };
  auto acos = [](auto x, auto) { return rm::acos(x); };
  auto atan2 = [](auto y, auto x) { return rm::atan2(y, x); };
  auto pow = [](auto x, auto y) { return rm::pow(x, y); };
  EXPECT_EQ((mathMismatches<F>(log, 0.0f, 100.0f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(log, 0.0f, 1e-37f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(exp, -110.0f, 90.0f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(sin, -300.0f, 300.0f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(cos, -300.0f, 300.0f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(acos, -1.1f, 1.1f, 0, 0, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(atan2, -5.0f, 5.0f, -5.0f, 5.0f, rng)), 0);
  EXPECT_EQ((mathMismatches<F>(pow, 0.0f, 3.0f, -40.0f, 64.0f, rng)), 0);
}

TYPED_TEST(LaneConformance, EveryShapeAndOperatorMatchesTheScalarEvaluator) {
  using F = TypeParam;
  constexpr int W = LaneIo<F>::kWidth;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (const std::string& node : shapeAndOperatorNodes()) {
    SCOPED_TRACE(node);
    const auto scene = compileText("object: " + node + "\n");
    const rm::Program& prog = scene->program;
    int bad = 0;
    for (int k = 0; k < 300; ++k) {
      Lanes x, y, z, d, dd, mat, trap, it;
      for (int i = 0; i < W; ++i) x.v[i] = u(rng), y.v[i] = u(rng), z.v[i] = u(rng);
      const rm::Vec3<F> p(LaneIo<F>::load(x.v), LaneIo<F>::load(y.v), LaneIo<F>::load(z.v));
      LaneIo<F>::store(rm::distanceAt(prog, p), d.v);
      const rm::SdfSample<F> s = rm::evaluate<true>(prog, p);
      LaneIo<F>::store(s.distance, dd.v);
      LaneIo<F>::store(s.material, mat.v);
      LaneIo<F>::store(s.info.trap, trap.v);
      LaneIo<F>::store(s.info.iterations, it.v);
      for (int i = 0; i < W; ++i) {
        const rm::Vec3f q(x.v[i], y.v[i], z.v[i]);
        const rm::SdfSample<float> r = rm::evaluate<true>(prog, q);
        const bool ok = sameBits(d.v[i], rm::distanceAt(prog, q)) &&
                        sameBits(dd.v[i], r.distance) && sameBits(mat.v[i], r.material) &&
                        sameBits(trap.v[i], r.info.trap) && sameBits(it.v[i], r.info.iterations);
        if (!ok && ++bad <= 3)
          ADD_FAILURE() << "at (" << q.x << ", " << q.y << ", " << q.z << "): lane distance "
                        << d.v[i] << ", scalar " << r.distance;
      }
    }
    EXPECT_EQ(bad, 0);
  }
}

TYPED_TEST(LaneConformance, MarchingStopsWhereTheScalarMarchStops) {
  using F = TypeParam;
  constexpr int W = LaneIo<F>::kWidth;
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (const std::string& node : {std::string("{mandelbulb: {}}"), std::string("{menger: {}}"),
                                  std::string("{union: [{julia: {}}, {plane: {offset: -1}}]}"),
                                  std::string("{torus: {}, repeat: {period: [3, 3, 0]}}")}) {
    SCOPED_TRACE(node);
    const auto scene = compileText("object: " + node + "\n");
    const float angle = rm::pixelAngle(*scene);
    int bad = 0, hits = 0;
    for (int k = 0; k < 100; ++k) {
      Lanes ox, oy, oz, dx, dy, dz, t, hit, steps, eps;
      for (int i = 0; i < W; ++i) {
        // From a sphere of radius 4 towards a point near the origin.
        rm::Vec3f o = rm::normalize(rm::Vec3f(u(rng), u(rng), u(rng))) * 4.0f;
        const rm::Vec3f d = rm::normalize(rm::Vec3f(u(rng), u(rng), u(rng)) * 0.7f - o);
        ox.v[i] = o.x, oy.v[i] = o.y, oz.v[i] = o.z, dx.v[i] = d.x, dy.v[i] = d.y, dz.v[i] = d.z;
      }
      const rm::Vec3<F> o(LaneIo<F>::load(ox.v), LaneIo<F>::load(oy.v), LaneIo<F>::load(oz.v));
      const rm::Vec3<F> d(LaneIo<F>::load(dx.v), LaneIo<F>::load(dy.v), LaneIo<F>::load(dz.v));
      uint64_t evals = 0;
      const rm::MarchState<F> m = rm::march(*scene, o, d, F(0.0f) == F(0.0f), angle, evals);
      LaneIo<F>::store(m.t, t.v);
      LaneIo<F>::store(m.steps, steps.v);
      LaneIo<F>::store(m.eps, eps.v);
      storeMask<F>(m.hit, hit.v);
      for (int i = 0; i < W; ++i) {
        const rm::MarchState<float> r =
            rm::march(*scene, rm::Vec3f(ox.v[i], oy.v[i], oz.v[i]),
                      rm::Vec3f(dx.v[i], dy.v[i], dz.v[i]), true, angle, evals);
        hits += r.hit;
        const bool ok = (hit.v[i] != 0.0f) == r.hit && sameBits(t.v[i], r.t) &&
                        sameBits(steps.v[i], r.steps) && sameBits(eps.v[i], r.eps);
        if (!ok && ++bad <= 3)
          ADD_FAILURE() << "ray " << i << ": lane t " << t.v[i] << " hit " << hit.v[i]
                        << ", scalar t " << r.t << " hit " << r.hit;
      }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_GT(hits, 0) << "the rays should hit something";
  }
}

// The whole sample pipeline (traceSample) on lane groups of consecutive samples, without refill,
// against the per-pixel call, film pixel for film pixel.
TYPED_TEST(LaneConformance, SmallImagesMatchThePerPixelPipelinePixelByPixel) {
  using F = TypeParam;
  constexpr int W = LaneIo<F>::kWidth;
  for (const char* name :
       {"mandelbulb", "shadows", "depth_of_field", "csg", "materials", "glow_fog", "palette"}) {
    SCOPED_TRACE(name);
    const auto scene = rm::test::smallExample(name, 24, 16, 2);
    const int w = scene->settings.width, h = scene->settings.height, spp = scene->settings.spp;
    const float angle = rm::pixelAngle(*scene);
    std::vector<rm::FilmPixel> lanes(static_cast<size_t>(w) * h, rm::emptyFilmPixel());
    std::vector<rm::FilmPixel> reference = lanes;
    rm::RayCounters c{};
    const int total = w * h * spp;
    for (int base = 0; base < total; base += W) {
      Lanes ox, oy, oz, dx, dy, dz, start;
      for (int i = 0; i < W; ++i) {
        const int g = std::min(base + i, total - 1), px = (g / spp) % w, py = (g / spp) / w;
        const rm::Ray ray = rm::primaryRay(*scene, px, py, g % spp);
        ox.v[i] = ray.origin.x, oy.v[i] = ray.origin.y, oz.v[i] = ray.origin.z;
        dx.v[i] = ray.direction.x, dy.v[i] = ray.direction.y, dz.v[i] = ray.direction.z;
        start.v[i] = rm::blockStart(*scene, px, py, c.primaryEvals);
      }
      auto jitter = [&](int bounce, F& u, F& v) {
        Lanes ju, jv;
        for (int i = 0; i < W; ++i) {
          const int g = std::min(base + i, total - 1), px = (g / spp) % w, py = (g / spp) / w;
          rm::bounceJitter(*scene, px, py, g % spp, bounce, ju.v[i], jv.v[i]);
        }
        u = LaneIo<F>::load(ju.v), v = LaneIo<F>::load(jv.v);
      };
      const rm::SampleResult<F> s = rm::traceSample<F>(
          *scene, rm::Vec3<F>(LaneIo<F>::load(ox.v), LaneIo<F>::load(oy.v), LaneIo<F>::load(oz.v)),
          rm::Vec3<F>(LaneIo<F>::load(dx.v), LaneIo<F>::load(dy.v), LaneIo<F>::load(dz.v)),
          LaneIo<F>::load(start.v), angle, jitter, c);
      Lanes cr, cg, cb, nx, ny, nz, depth, steps, iter, hit;
      LaneIo<F>::store(s.color.x, cr.v), LaneIo<F>::store(s.color.y, cg.v);
      LaneIo<F>::store(s.color.z, cb.v), LaneIo<F>::store(s.normal.x, nx.v);
      LaneIo<F>::store(s.normal.y, ny.v), LaneIo<F>::store(s.normal.z, nz.v);
      LaneIo<F>::store(s.depth, depth.v), LaneIo<F>::store(s.steps, steps.v);
      LaneIo<F>::store(s.iterations, iter.v);
      storeMask<F>(s.hit, hit.v);
      for (int i = 0; i < W && base + i < total; ++i) {
        const int g = base + i;
        rm::SampleResult<float> r;
        r.color = rm::Vec3f(cr.v[i], cg.v[i], cb.v[i]);
        r.normal = rm::Vec3f(nx.v[i], ny.v[i], nz.v[i]);
        r.depth = depth.v[i], r.steps = steps.v[i], r.iterations = iter.v[i];
        r.hit = hit.v[i] != 0.0f;
        rm::addSample(lanes[g / spp], g % spp, r, c);
      }
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        rm::renderPixel(*scene, x, y, 0, spp, reference[static_cast<size_t>(y) * w + x], c);
    int bad = 0;
    for (size_t i = 0; i < lanes.size(); ++i)
      if (std::memcmp(&lanes[i], &reference[i], sizeof(rm::FilmPixel)) != 0) ++bad;
    EXPECT_EQ(bad, 0) << "film pixels differ";
  }
}

// ---------------------------------------------------------------------------------------------
// Renderers.

// The per-pixel pipeline call as a CUDA thread makes it (src/backends/gpu/work_item.h), one pixel
// at a time on one thread: the reference the other renderers are held to.
class PerPixelRenderer final : public rm::Renderer {
 public:
  const char* name() const override { return "per-pixel"; }
  int threads() const override { return 1; }
  rm::RenderStats render(const rm::RenderJob& job, rm::FilmRegion& film,
                         const rm::RenderControl& control = {}) override {
    rm::validateJob(job, film);
    rm::RenderStats stats;
    stats.backend = name();
    const rm::SampleRange s = rm::jobSamples(job);
    for (const rm::schedule::Task& t : rm::planTasks(job, 1)) {
      if (control.cancel && control.cancel->load()) {
        stats.cancelled = true;
        break;
      }
      for (int y = t.rect.y0; y < t.rect.y1; ++y)
        for (int x = t.rect.x0; x < t.rect.x1; ++x) {
          rm::FilmPixel px = rm::emptyFilmPixel();
          rm::PassPixel pp = rm::emptyPassPixel();
          rm::renderPixel(*job.scene, x, y, s.begin, s.end, px, stats.counters,
                          film.hasPasses() ? &pp : nullptr);
          rm::mergePixel(film.at(x, y), px);
          if (film.hasPasses()) rm::mergePasses(film.passAt(x, y), pp);
        }
      rm::TaskRecord rec;
      rec.rect = t.rect;
      rec.done = true;
      stats.tasks.push_back(rec);
    }
    return stats;
  }
};

struct RendererCase {
  std::string name;
  std::function<std::unique_ptr<rm::Renderer>()> make;
  rm::Backend backend = rm::Backend::Cpu;  // what must be available for it to run
  bool exact = true;  // false: a real GPU, held to the documented tolerance instead of bits
};
void PrintTo(const RendererCase& c, std::ostream* os) { *os << c.name; }

std::unique_ptr<rm::Renderer> emulatedGpu(rm::gpu::GpuSchedule schedule, int threads) {
  rm::gpu::HostRuntimeOptions h;
  h.threads = threads;
  rm::gpu::GpuOptions o;
  o.schedule = schedule;
  o.streams = 3;
  return std::make_unique<rm::gpu::GpuRenderer>(rm::gpu::makeHostRuntime(h), o, "cuda-emulated");
}

std::vector<RendererCase> rendererCases() {
  using rm::Backend;
  using rm::gpu::GpuSchedule;
  std::vector<RendererCase> cases;
  cases.push_back({"cpu", [] { return rm::makeRenderer(Backend::Cpu, 2); }});
  cases.push_back({"cpu-scalar", [] { return rm::makeRenderer(Backend::CpuScalar, 2); }});
  for (const GpuSchedule s : {GpuSchedule::Streams, GpuSchedule::Persistent, GpuSchedule::Whole}) {
    const std::string name = rm::gpu::gpuScheduleName(s);
    cases.push_back({"cuda-emulated-" + name, [s] { return emulatedGpu(s, 2); }});
    cases.push_back({"cuda-" + name,
                     [s] {
                       rm::RendererOptions o;
                       o.gpu.schedule = s;
                       return rm::makeRenderer(Backend::Cuda, o);
                     },
                     Backend::Cuda, false});
  }
  cases.push_back({"hybrid-emulated", [] {
                     return std::make_unique<rm::HybridRenderer>(
                         std::make_unique<rm::CpuRenderer>(rm::CpuMode::Packet, 1),
                         emulatedGpu(GpuSchedule::Persistent, 1));
                   }});
  cases.push_back(
      {"hybrid", [] { return rm::makeRenderer(Backend::Hybrid, 2); }, Backend::Hybrid, false});
  cases.push_back({"per-pixel", [] { return std::make_unique<PerPixelRenderer>(); }});
  return cases;
}

// The tolerance for a real GPU (docs/PERFORMANCE.md): 8-bit values within 2 levels on at least
// 99.9 % of the pixels, and at most 0.1 % of the pixels with a surface where the other has sky.
void expectWithinGpuTolerance(const rm::FilmRegion& got, const rm::FilmRegion& want,
                              const rm::CompiledScene& scene) {
  const std::vector<float> a = got.displayRgb(rm::displayOf(scene.settings));
  const std::vector<float> b = want.displayRgb(rm::displayOf(scene.settings));
  const rm::schedule::Rect& r = got.rect();
  int64_t far = 0, flips = 0, exact = 0;
  const int64_t n = r.area();
  for (int64_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(static_cast<int>(std::lround(a[3 * i + c] * 255.0f)) -
                                       static_cast<int>(std::lround(b[3 * i + c] * 255.0f))));
    far += worst > 2;
    const int x = r.x0 + static_cast<int>(i % r.width()),
              y = r.y0 + static_cast<int>(i / r.width());
    flips += (got.at(x, y).hits > 0.0f) != (want.at(x, y).hits > 0.0f);
    exact += std::memcmp(&got.at(x, y), &want.at(x, y), sizeof(rm::FilmPixel)) == 0;
  }
  std::printf("  %lld of %lld pixels bit-identical, %lld beyond 2/255, %lld sky/surface flips\n",
              static_cast<long long>(exact), static_cast<long long>(n), static_cast<long long>(far),
              static_cast<long long>(flips));
  EXPECT_LE(far, n / 1000);
  EXPECT_LE(flips, n / 1000);
}

using rm::test::exampleNames;

// An example at 64 x 48, with at most 4 samples a pixel.
std::shared_ptr<rm::CompiledScene> smallExample(const std::string& name) {
  return rm::test::smallExample(name, 64, 48, 4);
}

rm::FilmRegion renderWith(rm::Renderer& r, const rm::RenderJob& job) {
  rm::FilmRegion film = rm::filmFor(job);
  r.render(job, film);
  return film;
}

using rm::test::differingPixels;

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

class RendererConformance : public ::testing::TestWithParam<RendererCase> {
 protected:
  void SetUp() override {
    const std::string why = rm::unavailableReason(GetParam().backend);
    if (!why.empty()) GTEST_SKIP() << GetParam().name << " cannot run here: " << why;
  }
  static PerPixelRenderer& reference() {
    static PerPixelRenderer r;
    return r;
  }
  struct Comparison {
    rm::FilmRegion got, want;
    bool exact;  // held to the same bits (false: a real GPU, held to the tolerance)
  };
  // Renders the job with the case's renderer and with the per-pixel pipeline and compares them.
  Comparison compareWithReference(rm::Renderer& r, const rm::RenderJob& job) {
    Comparison c{renderWith(r, job), renderWith(reference(), job), GetParam().exact};
    if (c.exact) {
      EXPECT_EQ(differingPixels(c.got, c.want), 0);
    } else {
      expectWithinGpuTolerance(c.got, c.want, *job.scene);
    }
    return c;
  }
};

TEST_P(RendererConformance, EveryExampleMatchesThePerPixelPipelineBitForBit) {
  const auto renderer = GetParam().make();
  const fs::path dir = fs::temp_directory_path() / ("raymarch_conformance_" + GetParam().name +
                                                    "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string& name : exampleNames()) {
    SCOPED_TRACE(name);
    const rm::RenderJob job = rm::wholeImageJob(smallExample(name));
    const Comparison c = compareWithReference(*renderer, job);
    if (!c.exact) continue;
    const rm::FilmRegion& got = c.got;
    const rm::FilmRegion& want = c.want;
    // The files a user gets: identical 8-bit PNGs and EXRs.
    rm::io::ImageOptions opt;
    opt.display = rm::displayOf(job.scene->settings);
    for (const char* ext : {".png", ".exr"}) {
      rm::io::writeImage((dir / ("got" + std::string(ext))).string(), got, opt);
      rm::io::writeImage((dir / ("want" + std::string(ext))).string(), want, opt);
      EXPECT_EQ(fileBytes(dir / ("got" + std::string(ext))),
                fileBytes(dir / ("want" + std::string(ext))))
          << ext << " files differ";
    }
  }
  fs::remove_all(dir);
}

// The passes for compositing, on the examples that light with materials, an environment map and
// paths: every renderer keeps the per-pixel pipeline's pass film, bit for bit (and whole images
// assemble from tiles with their passes).
TEST_P(RendererConformance, PassesMatchThePerPixelPipelineBitForBit) {
  const auto renderer = GetParam().make();
  for (const char* name : {"materials", "studio", "path_traced", "glow_fog"}) {
    SCOPED_TRACE(name);
    const auto scene = smallExample(name);
    scene->settings.passes = 1;
    rm::schedule::DecomposeOptions d;
    d.tileSize = 16;
    const rm::RenderJob job = rm::wholeImageJob(scene, d);
    const Comparison c = compareWithReference(*renderer, job);
    ASSERT_TRUE(c.got.hasPasses());
    double light = 0.0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) light += c.want.passAt(x, y).light[0][0];
    EXPECT_GT(light, 0.0) << "no diffuse light: the passes were not rendered";
  }
}

// Camera motion blur (the camera moving and turning during the shutter), also with a lens: the
// same bits as the per-pixel pipeline, on every renderer.
TEST_P(RendererConformance, CameraMotionBlurMatchesThePerPixelPipelineBitForBit) {
  const auto renderer = GetParam().make();
  for (const char* name : {"mandelbulb", "depth_of_field"}) {
    SCOPED_TRACE(name);
    const auto scene = smallExample(name);
    rm::Scene moved = rm::loadScene(rm::test::examplePath(name).string(),
                                    {{"camera.position", "[0.5, -3, 1.5]", "test"}});
    const auto close = rm::compileScene(moved);
    scene->motionBlur = 1;
    scene->shutterClose = close->camera;
    const rm::RenderJob job = rm::wholeImageJob(scene);
    const Comparison c = compareWithReference(*renderer, job);
    scene->motionBlur = 0;
    EXPECT_GT(differingPixels(renderWith(reference(), job), c.want), 100)
        << "the blur changed nothing";
  }
}

// Tiles rendered as separate jobs into separate films, and the samples split into two ranges,
// merge into the film of one whole render, bit for bit.
TEST_P(RendererConformance, RegionsAndSampleRangesMergeIntoTheWholeImage) {
  const auto renderer = GetParam().make();
  for (const char* name : {"depth_of_field", "coloring"}) {
    SCOPED_TRACE(name);
    const auto scene = smallExample(name);
    ASSERT_GE(scene->settings.spp, 2);
    const rm::RenderJob whole = rm::wholeImageJob(scene);
    const rm::FilmRegion want = renderWith(*renderer, whole);

    rm::FilmRegion tiles(64, 48);
    for (const rm::schedule::Rect r :
         {rm::schedule::Rect{0, 0, 40, 30}, rm::schedule::Rect{40, 0, 64, 30},
          rm::schedule::Rect{0, 30, 64, 48}}) {
      rm::RenderJob part = whole;
      part.region = r;
      tiles.merge(renderWith(*renderer, part));
    }
    // Within one renderer, merges are exact on any device.
    EXPECT_EQ(differingPixels(tiles, want), 0) << "tiles";

    rm::FilmRegion ranges(64, 48);
    const int spp = scene->settings.spp;
    for (const rm::SampleRange s : {rm::SampleRange{spp / 2, spp}, rm::SampleRange{0, spp / 2}}) {
      rm::RenderJob part = whole;
      part.samples = s;
      ranges.merge(renderWith(*renderer, part));
    }
    // The colour sums are exact, so the order of the ranges does not matter either.
    EXPECT_EQ(differingPixels(ranges, want), 0) << "sample ranges";
  }
}

// Adaptive sampling (render.adaptive): the session's rounds of chosen blocks come out of every
// renderer as out of the per-pixel pipeline, bit for bit, whatever the decomposition, so its
// decisions are the same too; and some blocks stopped early, so the test is not of uniform films.
TEST_P(RendererConformance, AdaptiveStillsMatchThePerPixelPipelineBitForBit) {
  const auto renderer = GetParam().make();
  for (const auto& [name, noise] : {std::pair{"depth_of_field", 0.02f}, {"path_traced", 0.05f}}) {
    SCOPED_TRACE(name);
    const auto scene = rm::test::smallExample(name, 64, 48, 32);
    scene->settings.adaptive = 1;
    scene->settings.adaptiveNoise = noise;
    rm::schedule::DecomposeOptions d;
    d.tileSize = 12;
    const rm::RenderJob job = rm::wholeImageJob(scene, d);
    rm::FilmRegion got = rm::filmFor(job), want = rm::filmFor(job);
    const rm::StillResult r = rm::renderStill(*renderer, job, got, {});
    rm::renderStill(reference(), rm::wholeImageJob(scene), want, {});
    if (GetParam().exact) {
      EXPECT_EQ(differingPixels(got, want), 0);
    } else {
      expectWithinGpuTolerance(got, want, *scene);
    }
    EXPECT_EQ(r.stats.adaptive.fewest, 8);
    EXPECT_GT(r.stats.adaptive.most, 8);
    EXPECT_LT(r.stats.adaptive.meanSamples, 32.0);
  }
}

TEST_P(RendererConformance, ACancelledRenderStopsTakingTasks) {
  const auto renderer = GetParam().make();
  rm::schedule::DecomposeOptions d;
  d.tileSize = 4;
  const rm::RenderJob job = rm::wholeImageJob(smallExample("mandelbulb"), d);
  std::atomic<bool> cancel{true};
  rm::RenderControl control;
  control.cancel = &cancel;
  rm::FilmRegion film = rm::filmFor(job);
  const rm::RenderStats stats = renderer->render(job, film, control);
  EXPECT_TRUE(stats.cancelled);
  int done = 0;
  for (const rm::TaskRecord& t : stats.tasks) done += t.done;
  EXPECT_EQ(done, 0);
}

INSTANTIATE_TEST_SUITE_P(Renderers, RendererConformance, ::testing::ValuesIn(rendererCases()),
                         [](const auto& info) {
                           std::string s = info.param.name;
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

}  // namespace
