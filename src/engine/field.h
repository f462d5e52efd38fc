// A compiled scene's distance field at arbitrary points, for drivers that want the field itself
// (the Python package's Scene.distance, tests): the kernel's evaluator (sdf/evaluate.h), a packet
// of SIMD lanes at a time as the CPU renderer marches, or one point at a time in float, the
// reference. The two give the same numbers (the kernel is one source for every lane type).
#pragma once

#include <cstddef>

#include "render/compiled_scene.h"

namespace rm {

// out[i] = the distance estimate at (x[i], y[i], z[i]), i < n; threads: 0 = all.
void distanceField(const Program& program, const float* x, const float* y, const float* z, size_t n,
                   float* out, int threads = 0);
void distanceFieldScalar(const Program& program, const float* x, const float* y, const float* z,
                         size_t n, float* out);

}  // namespace rm
