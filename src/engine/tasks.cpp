#include "engine/tasks.h"

#include <chrono>

#include "render/sample.h"

namespace rm {

schedule::CostEstimator sampledCostEstimator(const CompiledScene& scene, int samplesPerPixel,
                                             int samplesPerSide, bool timed) {
  return [&scene, samplesPerPixel, samplesPerSide, timed](const schedule::Rect& r) {
    const int nx = samplesPerSide < r.width() ? samplesPerSide : r.width();
    const int ny = samplesPerSide < r.height() ? samplesPerSide : r.height();
    RayCounters c{};
    const auto t0 = std::chrono::steady_clock::now();
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        // Centres of an nx x ny grid of cells over the rectangle.
        const int x = r.x0 + static_cast<int>((i + 0.5) * r.width() / nx);
        const int y = r.y0 + static_cast<int>((j + 0.5) * r.height() / ny);
        const Ray ray = primaryRay(scene, x, y, 0);
        traceSample<float>(
            scene, ray.origin, ray.direction, 0.0f, pixelAngle(scene),
            [&](int bounce, float& u, float& v) { bounceJitter(scene, x, y, 0, bounce, u, v); }, c);
      }
    const double cost =
        timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              : static_cast<double>(c.evaluations());
    return cost / static_cast<double>(nx * ny) * static_cast<double>(r.area()) * samplesPerPixel;
  };
}

std::vector<schedule::Task> planTasks(const RenderJob& job, int threads) {
  if (!job.tasks.empty()) return job.tasks;
  schedule::DecomposeOptions d = job.decompose;
  d.threads = threads;
  const SampleRange samples = jobSamples(job);
  return schedule::decompose(jobRegion(job), d,
                             sampledCostEstimator(*job.scene, samples.end - samples.begin));
}

}  // namespace rm
