// SIMD packet tracer for the CPU: renders a tile as a wavefront of samples. Primary, reflected and
// shadow rays are marched in lane groups of two xsimd packets, and a lane whose ray finishes is
// refilled with the next ray at once, so lanes stay busy; shading runs on packets of hits. It only
// schedules the stages of render/sample.h and render/shade.h (which rays, in which lanes, when),
// each called with the packet lane type, or per ray with float, so its image and its passes are
// the scalar pipeline's, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "backends/cpu/lane_store.h"
#include "engine/film.h"
#include "engine/job.h"

namespace rm {

// Lanes per group.
inline constexpr int kPacketLanes = kTwinWidth;

// Per-thread scratch memory, reused across tiles: nothing allocates per ray. The stages' own
// states, kept by lane (LaneStore), are the whole of a wavefront's state.
struct PacketWorkspace {
  std::vector<int32_t> order;     // the tile's pixels in tracing order
  std::vector<FilmPixel> acc;     // the tile's film pixels, row-major, added to the film at its end
  std::vector<float> blockStart;  // per 4x4 block of the tile: the cone pre-pass result
  // Per sample of the tile chunk: its pixel (an index into acc) and what it has so far.
  std::vector<int32_t> pixel;
  std::vector<SampleResult<float>> results;
  // Per ray slot: the primary rays, then each bounce's reflected rays compacted into the first
  // slots; the ray, how its march ended, and the sample it belongs to.
  LaneStore<PathRay> rays;
  LaneStore<MarchState> marches;
  std::vector<int32_t> slotSample;
  // The slots of a bounce whose ray hit, and missed, in slot order (padded to whole lane groups);
  // per hit, while its lights wait for their shadow rays: its ray, march and surface; and its
  // reflection, the ray it sends on to the next bounce.
  std::vector<int32_t> hits, misses;
  LaneStore<PathRay> hitRays;
  LaneStore<MarchState> hitMarches;
  LaneStore<SurfacePoint> surfaces;
  LaneStore<PathRay> reflections;
  // Per light, per hit: its shadow ray and the visibility that found (lights that cast shadows).
  std::vector<LaneStore<ShadowRay>> shadowRays;
  std::vector<std::vector<LaneArray>> visibility;
  std::vector<int32_t> queued;  // the hits whose shadow rays for one light are marched
};

// Renders samples [samples.begin, samples.end) of every pixel of `rect` into `film`, and with the
// scene's render.passes and a film that keeps them, their passes.
void renderTilePackets(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                       FilmRegion& film, RayCounters& counters, PacketWorkspace& ws);

}  // namespace rm
