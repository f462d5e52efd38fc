#include "engine/field.h"

#include <algorithm>

#include "core/twin_lanes.h"
#include "schedule/parallel_for.h"
#include "sdf/evaluate.h"

namespace rm {

void distanceField(const Program& program, const float* x, const float* y, const float* z, size_t n,
                   float* out, int threads) {
  constexpr size_t kLanes = kTwinWidth;
  const size_t packets = (n + kLanes - 1) / kLanes;
  // A few thousand points a thread-task, so that small calls stay on one thread.
  constexpr size_t kPerTask = 256;
  const size_t tasks = (packets + kPerTask - 1) / kPerTask;
  schedule::parallelFor(static_cast<int64_t>(tasks), threads, [&](int64_t task) {
    alignas(64) float px[kLanes], py[kLanes], pz[kLanes], d[kLanes];
    const size_t end = std::min(packets, static_cast<size_t>(task + 1) * kPerTask);
    for (size_t k = static_cast<size_t>(task) * kPerTask; k < end; ++k) {
      const size_t i0 = k * kLanes, m = std::min(kLanes, n - i0);
      for (size_t j = 0; j < kLanes; ++j) {  // the tail's spare lanes repeat the last point
        const size_t i = i0 + std::min(j, m - 1);
        px[j] = x[i], py[j] = y[i], pz[j] = z[i];
      }
      const Vec3<TwinPack> p(TwinPack::load(px), TwinPack::load(py), TwinPack::load(pz));
      distanceAt(program, p).store(d);
      std::copy(d, d + m, out + i0);
    }
  });
}

void distanceFieldScalar(const Program& program, const float* x, const float* y, const float* z,
                         size_t n, float* out) {
  for (size_t i = 0; i < n; ++i) out[i] = distanceAt(program, Vec3<float>(x[i], y[i], z[i]));
}

}  // namespace rm
