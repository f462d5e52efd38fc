// SIMD packet tracer for the CPU: renders a tile as a wavefront of samples. Primary and shadow
// rays are marched in lane groups of two xsimd packets, and a lane whose ray finishes is refilled
// with the next ray at once, so lanes stay busy; shading runs on packets of hits. It only
// schedules the stages of render/sample.h (each called with the packet lane type, or per ray with
// float where a stage is per ray), so its image is the scalar pipeline's, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "core/twin_lanes.h"
#include "engine/film.h"
#include "engine/job.h"

namespace rm {

// Lanes per group.
inline constexpr int kPacketLanes = kTwinWidth;

// Per-thread scratch memory, reused across tiles: nothing allocates per ray.
struct PacketWorkspace {
  std::vector<int32_t> order;  // the tile's pixels in tracing order
  std::vector<FilmPixel> acc;  // the tile's film pixels, row-major, added to the film at its end
  std::vector<PassPixel> passAcc;  // the same for its passes (render.passes)
  // One entry per sample of the tile chunk (structure of arrays).
  std::vector<float> ox, oy, oz, dx, dy, dz;
  std::vector<float> t, eps, steps, hit, closest, glow;
  std::vector<float> red, green, blue, nx, ny, nz, iterations;
  std::vector<int32_t> pixel;
  std::vector<float> tMin;  // where each ray starts (the pre-pass), -1: known to miss
  std::vector<SampleResult<float>> results;  // per sample: its colour so far, primary values
  // Reflections: per ray slot, the sample it belongs to, the weight of what it sees and where
  // its segment starts (the rays of one bounce are compacted into the slots above).
  std::vector<int32_t> slotSample;
  std::vector<float> wr, wg, wb, t0;
  std::vector<float> blockStart;  // per 4x4 block of the tile: the cone pre-pass result
  // Hit samples (indices into the above), and per hit where its secondary rays start.
  std::vector<int32_t> hits;
  std::vector<float> hox, hoy, hoz, hStart;
  // Per hit: the random numbers of its glossy reflection, its reflection's weight and direction.
  std::vector<float> ju, jv, rwr, rwg, rwb, rdx, rdy, rdz, rox, roy, roz, rStart;
  // Per (light, hit): unshadowed contribution, visibility (-1: light does not reach), direction
  // and length of the shadow ray.
  std::vector<float> cr, cg, cb, lvis, ldx, ldy, ldz, lEnd;
  // The shadow rays of one light, compacted.
  std::vector<float> sox, soy, soz, sdx, sdy, sdz, sStart, sEnd, sVis;
  std::vector<int32_t> sSample;
};

// Renders samples [samples.begin, samples.end) of every pixel of `rect` into `film`. With the
// scene's render.passes and a film that keeps them, the samples go through traceSample on lane
// groups of consecutive samples (no refill: the passes are its split of the colour), the same
// image bit for bit.
void renderTilePackets(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                       FilmRegion& film, RayCounters& counters, PacketWorkspace& ws);

}  // namespace rm
