// The per-pixel pipeline call: every stage of sample.h for samples [begin, end) of one pixel,
// accumulated into its film pixel. A CUDA thread runs renderPixel() for its pixel; the CPU scalar
// renderer runs renderPixelFrom() with the block's pre-pass distance computed once per block (the
// same value renderPixel() computes for itself).
#pragma once

#include "render/film_pixel.h"

namespace rm {

// start: blockStart() of the pixel's block; passes: the pixel's pass sums (with render.passes;
// null: none kept).
RM_HD inline void renderPixelFrom(const CompiledScene& scene, int px, int py, int begin, int end,
                                  float start, FilmPixel& out, RayCounters& counters,
                                  PassPixel* passes = nullptr) {
  const float angle = pixelAngle(scene);
  for (int si = begin; si < end; ++si) {
    const Ray ray = primaryRay(scene, px, py, si);
    const SampleResult<float> r = traceSample<float>(
        scene, ray.origin, ray.direction, start, angle,
        [&](int bounce, float& u, float& v) { bounceJitter(scene, px, py, si, bounce, u, v); },
        counters);
    addSample(out, si, r, counters);
    if (passes) addPasses(*passes, si, r);
  }
}

RM_HD inline void renderPixel(const CompiledScene& scene, int px, int py, int begin, int end,
                              FilmPixel& out, RayCounters& counters, PassPixel* passes = nullptr) {
  renderPixelFrom(scene, px, py, begin, end, blockStart(scene, px, py, counters.primaryEvals), out,
                  counters, passes);
}

}  // namespace rm
