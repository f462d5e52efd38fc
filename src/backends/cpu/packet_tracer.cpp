#include "backends/cpu/packet_tracer.h"

#include <algorithm>

#include "render/pixel.h"

namespace rm {
namespace {

// Two packets per lane group: the estimators' loops are latency-bound on a single packet.
constexpr int W = kTwinWidth;
using P = TwinPack;
using M = TwinMask;

// Samples per wavefront; bounds scratch memory whatever the samples per pixel.
constexpr int kChunk = 4096;

inline P loadLanes(const float* v) { return P::load(v); }

// The lanes 0..count-1 of a group.
struct LaneIndex {
  alignas(64) float v[W];
  constexpr LaneIndex() : v{} {
    for (int i = 0; i < W; ++i) v[i] = static_cast<float>(i);
  }
};
inline M firstLanes(int count) {
  static constexpr LaneIndex kIndex;
  return loadLanes(kIndex.v) < P(static_cast<float>(count));
}

// The lane-resident states of a refill queue: moved by their zip lists (render/march.h) between
// the per-ray float state and the packet state; a step moves only what it changes, and the
// members of State::zipGlow only with Glow (a compile-time choice: no test per move).
template <template <class> class State, bool Glow>
struct alignas(64) Lanes {
  State<LaneArray> s;
  int32_t ray[W];

  void put(int i, const State<float>& x, int32_t r) {
    auto set = [i](auto& lanes, const auto& v) { lanes::setLane(lanes, i, v); };
    State<float>::zipFixed(s, x, set);
    State<float>::zipChanging(s, x, set);
    if constexpr (Glow) State<float>::zipGlow(s, x, set);
    ray[i] = r;
  }
  State<float> lane(int i) const {
    State<float> x;
    auto get = [i](auto& v, const auto& lanes) { lanes::getLane(v, lanes, i); };
    State<float>::zipFixed(x, s, get);
    State<float>::zipChanging(x, s, get);
    if constexpr (Glow) {
      State<float>::zipGlow(x, s, get);
    } else {
      State<float>::zipGlow(x, x, [](auto& v, const auto&) { v = {}; });
    }
    return x;
  }
  State<P> load() const {
    State<P> x;
    auto load = [](auto& v, const auto& lanes) { lanes::loadFrom(v, lanes); };
    State<P>::zipFixed(x, s, load);
    State<P>::zipChanging(x, s, load);
    if constexpr (Glow) State<P>::zipGlow(x, s, load);
    return x;
  }
  void store(const State<P>& x) {
    const auto store = [](auto& lanes, const auto& v) { lanes::storeTo(lanes, v); };
    State<P>::zipChanging(s, x, store);
    if constexpr (Glow) State<P>::zipGlow(s, x, store);
  }
  bool active(int i) const { return s.active.v[i] != 0.0f; }
};

// Marches rays 0..n-1 through lane groups with refill: begin(r, state) starts ray r (false: it
// finished without a step, begin has recorded it), step(packet state) advances every lane once,
// finish(state, r) records the state of ray r, which has just finished.
template <template <class> class State, bool Glow, class Begin, class Step, class Finish>
void marchQueue(int n, RayCounters& c, Begin begin, Step step, Finish finish) {
  Lanes<State, Glow> L;
  int next = 0, busy = 0;
  for (int i = 0; i < W; ++i) L.ray[i] = -1, L.s.active.v[i] = 0.0f;
  for (;;) {
    for (int i = 0; i < W && next < n; ++i) {
      if (L.ray[i] >= 0) continue;
      while (next < n) {
        const int r = next++;
        State<float> s;
        if (!begin(r, s)) continue;
        L.put(i, s, r);
        ++busy;
        break;
      }
    }
    if (busy == 0) break;
    State<P> s = L.load();
    const M wasActive = s.active;
    step(s);
    c.laneSlots += W;
    L.store(s);
    if (none(wasActive & !s.active)) continue;
    for (int i = 0; i < W; ++i) {
      if (L.ray[i] < 0 || L.active(i)) continue;
      finish(L.lane(i), L.ray[i]);
      L.ray[i] = -1;
      --busy;
    }
  }
}

// Stage 3 for the ray slots 0..n-1 (primary or reflected rays); rays that miss the scene bound
// (or whose pre-pass cone was empty, or that are not followed) finish without a step.
void marchRays(const CompiledScene& scene, float angle, PacketWorkspace& ws, int n, RayCounters& c,
               uint64_t& evals) {
  auto record = [&ws](const MarchState<float>& s, int r) { ws.marches.set(r, s); };
  auto begin = [&](int r, MarchState<float>& s) {
    beginSegment(scene, s, ws.rays.get(r));
    if (!s.active) record(s, r);
    return s.active;
  };
  // The marching loop specialised on glow, chosen once for the rays: without it, no glow
  // accumulators move and the step has no glow test.
  if (scene.env.glowIntensity > 0.0f)
    marchQueue<MarchState, true>(
        n, c, begin, [&](MarchState<P>& s) { marchStep<P, kGlowOn>(scene, angle, s, evals); },
        record);
  else
    marchQueue<MarchState, false>(
        n, c, begin, [&](MarchState<P>& s) { marchStep<P, kGlowOff>(scene, angle, s, evals); },
        record);
}

// Stage 5's shadow rays of one light, from the hits ws.queued[0..n-1]; leaves their visibility in
// ws.visibility[li].
void marchShadows(const CompiledScene& scene, int li, float angle, PacketWorkspace& ws, int n,
                  RayCounters& c) {
  const Light& light = scene.lights[li];
  std::vector<LaneArray>& vis = ws.visibility[static_cast<size_t>(li)];
  auto record = [&](const ShadowState<float>& s, int j) {
    const int h = ws.queued[static_cast<size_t>(j)];
    vis[static_cast<size_t>(h / W)].v[h % W] = shadowVisibility(s);
  };
  marchQueue<ShadowState, false>(
      n, c,
      [&](int j, ShadowState<float>& s) {
        shadowBegin(scene, light, s,
                    ws.shadowRays[static_cast<size_t>(li)].get(ws.queued[static_cast<size_t>(j)]));
        if (!s.active) record(s, j);
        return s.active;
      },
      [&](ShadowState<P>& s) { shadowStep(scene, light, angle, s, c.shadowEvals); }, record);
}

bool anyShadows(const CompiledScene& scene) {
  for (int li = 0; li < scene.numLights; ++li)
    if (castsShadows(scene.lights[li])) return true;
  return false;
}

// The slots 0..slots-1 whose ray hit (ws.hits) and missed (ws.misses), in slot order, each list
// padded to whole lane groups with copies of its first slot; returns the numbers of hits and
// misses.
void splitSlots(PacketWorkspace& ws, int slots, int& nh, int& nm) {
  ws.hits.clear(), ws.misses.clear();
  for (int r = 0; r < slots; ++r)
    (ws.marches.group(r / W).hit.v[r % W] != 0.0f ? ws.hits : ws.misses).push_back(r);
  nh = static_cast<int>(ws.hits.size()), nm = static_cast<int>(ws.misses.size());
  for (std::vector<int32_t>* v : {&ws.hits, &ws.misses})
    if (!v->empty()) v->resize((v->size() + W - 1) / W * W, (*v)[0]);
}

// Stage 6 for a lane group of the slots slot[0..count-1] of a bounce (their rays, marches and
// surfaces): at bounce 0 the samples' results (primaryResult), later what each reflected segment
// adds (bounceColor, addBounce), per sample; with more bounces to follow, the reflections of the
// hits (nextBounce) into hit group g of ws.reflections (g < 0: the group missed).
void composeGroup(const CompiledScene& scene, PacketWorkspace& ws, int bounce, const int32_t* slot,
                  int count, const PathRay<P>& ray, const MarchState<P>& m,
                  const SurfacePoint<P>& sp, int g) {
  if (bounce == 0) {
    const bool passes = scene.settings.passes != 0;
    SampleResult<LaneArray> lanes;
    lanes::storeTo<SampleResult>(lanes, primaryResult(scene, ray, m, sp), passes);
    for (int i = 0; i < count; ++i)
      lanes::getLane<SampleResult>(ws.results[static_cast<size_t>(ws.slotSample[slot[i]])], lanes,
                                   i, passes);
  } else {
    Vec3<LaneArray> reflected;
    LaneMaskArray go;
    lanes::storeTo(reflected, bounceColor(scene, ray, m, sp));
    lanes::storeTo(go, ray.go);
    for (int i = 0; i < count; ++i) {
      Vec3f c;
      bool follows;
      lanes::getLane(c, reflected, i), lanes::getLane(follows, go, i);
      addBounce(scene, ws.results[static_cast<size_t>(ws.slotSample[slot[i]])], follows, c);
    }
  }
  if (g >= 0 && followsBounce(scene, bounce + 1)) ws.reflections.store(g, nextBounce(ray, m, sp));
}

// Stages 4-6 for the hits among the ray slots of a bounce (ws.hits, nh of them), on lane groups of
// hits: the surfaces (shadeSurface); with lights that cast shadows, then each light's shadow rays,
// all of them in one refill queue, and the surfaces kept meanwhile; the lights in order
// (shadeLights), with the visibilities found; the group's composition. jitter(slot, u, v): the
// bounce's random numbers of a slot's sample.
template <class Jitter>
void shadeHits(const CompiledScene& scene, float angle, PacketWorkspace& ws, int nh, int bounce,
               Jitter&& jitter, RayCounters& c) {
  const int groups = (nh + W - 1) / W;
  const bool queue = anyShadows(scene);
  for (int g = 0; g < groups; ++g) {
    const int32_t* slot = &ws.hits[static_cast<size_t>(g) * W];
    const PathRay<P> ray = ws.rays.gather(slot);
    MarchState<P> m = ws.marches.gather(slot);
    m.hit = firstLanes(nh - g * W);
    refineHit(scene, angle, ray.origin, ray.dir, m, bounce == 0 ? c.primaryEvals : c.bounceEvals);
    c.laneSlots += static_cast<uint64_t>(W);
    alignas(64) float u[W], v[W];
    for (int i = 0; i < W; ++i) jitter(slot[i], u[i], v[i]);
    SurfacePoint<P> sp = shadeSurface(scene, hitPoint(ray.origin, ray.dir, m.t), ray.dir, m.eps,
                                      m.hit, loadLanes(u), loadLanes(v), bounce, c);
    c.laneSlots +=
        static_cast<uint64_t>(W) * (1 + normalEvaluations(scene.program) +
                                    (scene.env.aoStrength > 0.0f ? scene.env.aoSamples : 0));
    if (!queue) {
      shadeLights(scene, sp, ray.dir, m.hit, bounce, [](int, const ShadowRay<P>&) { return P(1); });
      composeGroup(scene, ws, bounce, slot, std::min(W, nh - g * W), ray, m, sp, g);
      continue;
    }
    for (int li = 0; li < scene.numLights; ++li) {
      const Light& light = scene.lights[li];
      if (castsShadows(light))
        ws.shadowRays[static_cast<size_t>(li)].store(
            g, shadowRayOf(sp, lightRay(light, sp, scene.settings.maxDistance, m.hit)));
    }
    ws.hitRays.store(g, ray), ws.hitMarches.store(g, m), ws.surfaces.store(g, sp);
  }
  if (!queue) return;
  for (int li = 0; li < scene.numLights; ++li) {
    if (!castsShadows(scene.lights[li])) continue;
    const LaneStore<ShadowRay>& rays = ws.shadowRays[static_cast<size_t>(li)];
    ws.queued.clear();
    for (int h = 0; h < nh; ++h)
      if (rays.group(h / W).lit.v[h % W] != 0.0f) ws.queued.push_back(h);
    const int n = static_cast<int>(ws.queued.size());
    c.shadowRays += static_cast<uint64_t>(n);
    marchShadows(scene, li, angle, ws, n, c);
  }
  for (int g = 0; g < groups; ++g) {
    const PathRay<P> ray = ws.hitRays.load(g);
    const MarchState<P> m = ws.hitMarches.load(g);
    SurfacePoint<P> sp = ws.surfaces.load(g);
    shadeLights(scene, sp, ray.dir, m.hit, bounce, [&](int li, const ShadowRay<P>&) {
      return loadLanes(ws.visibility[static_cast<size_t>(li)][static_cast<size_t>(g)].v);
    });
    composeGroup(scene, ws, bounce, &ws.hits[static_cast<size_t>(g) * W], std::min(W, nh - g * W),
                 ray, m, sp, g);
  }
}

// Stages 4-6 for the ray slots 0..slots-1 of a bounce; the next bounce's rays go to the first slots
// (the reflections of the hits, in slot order). Returns how many.
template <class Jitter>
int traceBounce(const CompiledScene& scene, float angle, PacketWorkspace& ws, int slots, int bounce,
                Jitter&& jitter, RayCounters& c) {
  int nh, nm;
  splitSlots(ws, slots, nh, nm);
  shadeHits(scene, angle, ws, nh, bounce, jitter, c);
  const SurfacePoint<P> noSurface = emptySurfacePoint<P>();
  for (int base = 0; base < nm; base += W) {
    const int32_t* slot = &ws.misses[static_cast<size_t>(base)];
    composeGroup(scene, ws, bounce, slot, std::min(W, nm - base), ws.rays.gather(slot),
                 ws.marches.gather(slot), noSurface, -1);
  }
  if (!followsBounce(scene, bounce + 1)) return 0;
  int next = 0;
  for (int h = 0; h < nh; ++h) {
    if (ws.reflections.group(h / W).go.v[h % W] == 0.0f) continue;
    ws.rays.set(next, ws.reflections.get(h));
    ws.slotSample[next++] = ws.slotSample[ws.hits[h]];
  }
  return next;
}

// Stage 2 for the blocks a tile overlaps, packet-wide: per lane the arithmetic of blockStart().
void conePrepass(const CompiledScene& scene, const ConeBlocks& blocks, PacketWorkspace& ws,
                 RayCounters& c) {
  const int nb = blocks.count();
  if (ws.blockStart.size() < static_cast<size_t>(nb)) ws.blockStart.resize(nb);
  if (!conePrepassOn(scene)) {
    for (int b = 0; b < nb; ++b) ws.blockStart[b] = 0.0f;
    return;
  }
  for (int base = 0; base < nb; base += W) {
    alignas(64) float ax[W], ay[W], az[W], out[W];
    for (int i = 0; i < W; ++i) {
      const int b = base + (i < nb - base ? i : 0);
      const Vec3f a = coneAxis(scene, blocks.pixelX(b), blocks.pixelY(b));
      ax[i] = a.x, ay[i] = a.y, az[i] = a.z;
    }
    int steps = 0;
    const P t = coneStart(scene, Vec3<P>(loadLanes(ax), loadLanes(ay), loadLanes(az)),
                          c.primaryEvals, steps);
    c.laneSlots += static_cast<uint64_t>(W) * static_cast<uint64_t>(steps);
    t.store(out);
    for (int i = 0; i < W && base + i < nb; ++i) ws.blockStart[base + i] = out[i];
  }
}

// Where a tile's samples are: sample i of a chunk is the tile's sample first + i, pixel-major in
// `order`, in sample order within a pixel.
struct TileSamples {
  const schedule::Rect& rect;
  SampleRange samples;
  const std::vector<int32_t>& order;
  int64_t first;
  int spp() const { return samples.end - samples.begin; }
  int pixel(int i) const { return order[static_cast<size_t>((first + i) / spp())]; }
  int x(int i) const { return rect.x0 + pixel(i) % rect.width(); }
  int y(int i) const { return rect.y0 + pixel(i) / rect.width(); }
  int sample(int i) const { return samples.begin + static_cast<int>((first + i) % spp()); }
};

// Stage 1 for the samples 0..n-1 of a chunk: positions per sample, the camera rays a lane group at
// a time, into the first ray slots.
void cameraRays(const CompiledScene& scene, const TileSamples& ts, const ConeBlocks& blocks, int n,
                PacketWorkspace& ws) {
  for (int base = 0; base < n; base += W) {
    alignas(64) float sx[W], sy[W], lu[W], lv[W], st[W], start[W];
    for (int i = 0; i < W; ++i) {
      const int s = base + i < n ? base + i : n - 1;
      const int x = ts.x(s), y = ts.y(s);
      const SamplePosition p = samplePosition(scene, x, y, ts.sample(s));
      sx[i] = p.x, sy[i] = p.y, lu[i] = p.lu, lv[i] = p.lv, st[i] = p.shutter;
      start[i] = ws.blockStart[blocks.of(x, y)];
    }
    const RayOf<P> ray =
        cameraRay(scene, loadLanes(sx), loadLanes(sy), loadLanes(lu), loadLanes(lv), loadLanes(st));
    ws.rays.store(base / W, primaryPath(ray.origin, ray.direction, loadLanes(start)));
  }
  for (int i = 0; i < n; ++i) ws.pixel[i] = ts.pixel(i), ws.slotSample[i] = i;
}

// Room for a chunk of n samples.
void reserve(const CompiledScene& scene, PacketWorkspace& ws, int n) {
  const bool passes = scene.settings.passes != 0, glow = scene.env.glowIntensity > 0.0f;
  ws.rays.reset(n, false), ws.marches.reset(n, glow);
  ws.hitRays.reset(n, false), ws.hitMarches.reset(n, glow), ws.surfaces.reset(n, passes);
  ws.reflections.reset(n, false);
  const size_t nl = static_cast<size_t>(scene.numLights);
  if (ws.shadowRays.size() < nl) ws.shadowRays.resize(nl), ws.visibility.resize(nl);
  for (size_t li = 0; li < nl; ++li) {
    ws.shadowRays[li].reset(n, false);
    if (ws.visibility[li].size() * W < static_cast<size_t>(n))
      ws.visibility[li].resize(static_cast<size_t>((n + W - 1) / W));
  }
  for (auto* v : {&ws.pixel, &ws.slotSample})
    if (v->size() < static_cast<size_t>(n)) v->resize(n);
  if (ws.results.size() < static_cast<size_t>(n)) ws.results.resize(n);
}

// The pixels of a tile in tracing order: 4x4 blocks, so that neighbouring lanes trace neighbouring
// rays.
void tileOrder(int tw, int th, std::vector<int32_t>& order) {
  order.clear();
  for (int by = 0; by < th; by += 4)
    for (int bx = 0; bx < tw; bx += 4)
      for (int y = by; y < by + 4 && y < th; ++y)
        for (int x = bx; x < bx + 4 && x < tw; ++x) order.push_back(y * tw + x);
}

// Stage 7 for the samples 0..n-1 of a chunk, in sample order: the colours into the tile's sums
// (ws.acc, which go to the film at the tile's end), the passes straight into the film's pass
// pixels (224 bytes each: a tile's worth would not stay in cache). Sums of the same samples give
// the same bits in any order (film_pixel.h), so the film holds what renderPixel's merge gives.
[[gnu::noinline]] void addSamples(const TileSamples& ts, int n, bool passes, FilmRegion& film,
                                  PacketWorkspace& ws, RayCounters& c) {
  for (int i = 0; i < n; ++i) addSample(ws.acc[ws.pixel[i]], ts.sample(i), ws.results[i], c);
  if (!passes) return;
  const int tw = ts.rect.width();
  auto at = [&](int i) -> PassPixel& {
    const int p = ws.pixel[i];
    return film.passAt(ts.rect.x0 + p % tw, ts.rect.y0 + p / tw);
  };
  // The film's pass pixels are seldom in cache (they are rows of the whole image apart): their
  // cache lines are fetched a few samples ahead (measured: 1.03x the beauty-only render on the
  // headline, against 1.11x without).
  constexpr int kAhead = 8;
  for (int i = 0; i < n; ++i) {
    if (i + kAhead < n) {
      const char* next = reinterpret_cast<const char*>(&at(i + kAhead));
      for (size_t b = 0; b < sizeof(PassPixel) + 63; b += 64) __builtin_prefetch(next + b, 1);
    }
    addPasses(at(i), ts.sample(i), ws.results[i]);
  }
}

}  // namespace

void renderTilePackets(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                       FilmRegion& film, RayCounters& c, PacketWorkspace& ws) {
  const bool passes = scene.settings.passes && film.hasPasses();
  const float angle = pixelAngle(scene);
  const int tw = rect.width(), th = rect.height();
  tileOrder(tw, th, ws.order);
  // The tile's pixels accumulate here, in cache, and go to the film once at the end: tiles next
  // to each other are usually rendered at the same time by different threads, and pixels of the
  // film at their border share cache lines.
  ws.acc.assign(ws.order.size(), emptyFilmPixel());
  const ConeBlocks blocks(rect.x0, rect.y0, rect.x1, rect.y1);
  conePrepass(scene, blocks, ws, c);

  const int64_t total = static_cast<int64_t>(ws.order.size()) * (samples.end - samples.begin);
  for (int64_t first = 0; first < total; first += kChunk) {
    const int n = static_cast<int>(total - first < kChunk ? total - first : kChunk);
    const TileSamples ts{rect, samples, ws.order, first};
    reserve(scene, ws, n);
    cameraRays(scene, ts, blocks, n, ws);
    c.primaryRays += static_cast<uint64_t>(n);
    marchRays(scene, angle, ws, n, c, c.primaryEvals);
    // Stages 4-6 for the primary rays, then for each bounce's reflected rays.
    int slots = n;
    for (int bounce = 0; slots > 0; ++bounce) {
      slots = traceBounce(
          scene, angle, ws, slots, bounce,
          [&](int slot, float& u, float& v) {
            const int i = ws.slotSample[slot];
            bounceJitter(scene, ts.x(i), ts.y(i), ts.sample(i), bounce, u, v);
          },
          c);
      c.bounceRays += static_cast<uint64_t>(slots);
      if (slots > 0) marchRays(scene, angle, ws, slots, c, c.bounceEvals);
    }
    addSamples(ts, n, passes, film, ws, c);
  }
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x)
      mergePixel(film.at(rect.x0 + x, rect.y0 + y), ws.acc[static_cast<size_t>(y) * tw + x]);
}

}  // namespace rm
