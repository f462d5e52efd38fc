// The renderer's overhead: distance-estimator throughput inside a real render against the same
// estimator evaluated alone, over a dense batch of the very points that render evaluates.
//
// 1. Trace the scene's primary and shadow rays with the kernel's own step functions (scalar),
//    recording every point the estimator is asked about (normals included).
// 2. Evaluate those points alone, FloatPack-wide from structure-of-arrays memory, on one thread.
// 3. Render the scene with the CPU backend on one thread and count its evaluations per second.
// In-render / estimator-only is the fraction of the estimator's speed the renderer keeps.
//
// Usage: raymarch_overhead_bench [SCENE.yaml] [WIDTH] [REPEATS]
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "core/lanes.h"
#include "render/sample.h"
#include "scene/scene.h"

namespace {

using namespace rm;
using Clock = std::chrono::steady_clock;

struct Points {
  std::vector<float> x, y, z;
  void add(const Vec3f& p) { x.push_back(p.x), y.push_back(p.y), z.push_back(p.z); }
};

// Records the points sphere tracing visits, mirroring traceSample's use of the step functions.
Points recordPoints(const CompiledScene& f) {
  Points pts;
  const float angle = pixelAngle(f);
  for (int py = 0; py < f.settings.height; ++py)
    for (int px = 0; px < f.settings.width; ++px) {
      const Ray ray = primaryRay(f, px, py, 0);
      MarchState<float> st;
      marchBegin(f, st, ray.origin, ray.direction, true);
      uint64_t evals = 0;
      while (st.active) {
        pts.add(st.ro + st.rd * st.t);
        marchStep(f, angle, st, evals);
      }
      if (!st.hit) continue;
      const Vec3f p = st.ro + st.rd * st.t;
      const float h = st.eps > f.settings.normalEpsilon ? st.eps : f.settings.normalEpsilon;
      for (const Vec3f o : {Vec3f(h, -h, -h), Vec3f(-h, -h, h), Vec3f(-h, h, -h), Vec3f(h, h, h)})
        pts.add(p + o);
      const Vec3f n = surfaceNormal(f.program, p, h);
      for (int li = 0; li < f.numLights; ++li) {
        const Light& light = f.lights[li];
        if (light.shadows == ShadowMode::None || light.type != LightType::Directional) continue;
        if (dot(n, light.vector) <= 0.0f) continue;
        ShadowState<float> ss;
        shadowBegin(f, light, ss, p + n * (2.0f * st.eps), light.vector, 2.0f * st.eps,
                    f.settings.maxDistance, true);
        while (ss.active) {
          pts.add(ss.ro + ss.rd * ss.t);
          shadowStep(f, light, angle, ss, evals);
        }
      }
    }
  return pts;
}

double estimatorOnly(const Program& prog, const Points& pts, int repeats, double& sink) {
  const size_t n = pts.x.size() / kPackWidth * kPackWidth;
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    FloatPack acc(0.0f);
    const auto t0 = Clock::now();
    for (size_t i = 0; i < n; i += kPackWidth) {
      const Vec3<FloatPack> p(FloatPack::load_unaligned(&pts.x[i]),
                              FloatPack::load_unaligned(&pts.y[i]),
                              FloatPack::load_unaligned(&pts.z[i]));
      acc = acc + distanceAt(prog, p);
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    sink += xsimd::hadd(acc);
    if (s < best) best = s;
  }
  return static_cast<double>(n) / best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scenePath = argc > 1 ? argv[1] : "";
  const int width = argc > 2 ? std::stoi(argv[2]) : 512;
  const int repeats = argc > 3 ? std::stoi(argv[3]) : 5;
  Scene scene = scenePath.empty() ? defaultScene() : loadScene(scenePath);
  const float aspect = static_cast<float>(scene.settings.height) / scene.settings.width;
  scene.settings.width = width;
  scene.settings.height = static_cast<int>(width * aspect + 0.5f);
  scene.settings.spp = 1;
  const std::shared_ptr<const CompiledScene> frame = compileScene(scene);

  const Points pts = recordPoints(*frame);
  double sink = 0.0;
  const double alone = estimatorOnly(frame->program, pts, repeats, sink);
  // The same points in random order: packets of unrelated points diverge inside the estimator's
  // iteration loop the way packets of unrelated rays can.
  Points shuffled = pts;
  std::mt19937 rng(7);
  for (size_t i = shuffled.x.size(); i > 1; --i) {
    const size_t j = rng() % i;
    std::swap(shuffled.x[i - 1], shuffled.x[j]);
    std::swap(shuffled.y[i - 1], shuffled.y[j]);
    std::swap(shuffled.z[i - 1], shuffled.z[j]);
  }
  const double aloneShuffled = estimatorOnly(frame->program, shuffled, repeats, sink);

  double inRender = 0.0, renderSeconds = 1e30;
  RayCounters counters{};
  const RenderJob job = wholeImageJob(frame);
  const std::unique_ptr<Renderer> renderer = makeRenderer(Backend::Cpu, 1);
  for (int r = 0; r < repeats; ++r) {
    FilmRegion film = filmFor(job);
    const RenderStats s = renderer->render(job, film);
    const double rate = static_cast<double>(s.counters.evaluations()) / s.seconds;
    if (rate > inRender) inRender = rate, renderSeconds = s.seconds, counters = s.counters;
  }
  std::printf("scene                 %s (%d x %d, 1 spp, 1 thread)\n",
              scenePath.empty() ? "<built-in default>" : scenePath.c_str(), frame->settings.width,
              frame->settings.height);
  std::printf("recorded points       %zu\n", pts.x.size());
  std::printf(
      "estimator alone       %.1f M evaluations/s in ray order, %.1f M/s shuffled "
      "(best of %d)\n",
      alone / 1e6, aloneShuffled / 1e6, repeats);
  std::printf(
      "in render             %.1f M evaluations/s (%.3f s, %llu evaluations, lane "
      "utilisation %.1f%%)\n",
      inRender / 1e6, renderSeconds, static_cast<unsigned long long>(counters.evaluations()),
      counters.laneSlots ? 100.0 * counters.evaluations() / counters.laneSlots : 100.0);
  std::printf("in render / alone     %.1f%% (ray order), %.1f%% (shuffled)\n",
              100.0 * inRender / alone, 100.0 * inRender / aloneShuffled);
  return sink == 12345.678 ? 1 : 0;
}
