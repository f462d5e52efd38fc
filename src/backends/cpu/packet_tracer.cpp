#include "backends/cpu/packet_tracer.h"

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
inline void storeLanes(const P& p, float* v) { p.store(v); }
inline M maskOf(const float* v) { return loadLanes(v) != P(0.0f); }
inline void storeMask(const M& m, float* v) { storeLanes(select(m, P(1.0f), P(0.0f)), v); }

// One value per lane of a group, in memory: the "lane type" a refill queue keeps its states in, so
// that lanes can be refilled one at a time. A state's members (its zip lists, render/march.h) are
// moved between this, the per-ray float state and the packet state by the overloads below.
struct alignas(64) LaneArray {
  float v[W];
};
struct alignas(64) LaneMaskArray {
  float v[W];  // 1: set
};
// For MaskOf<LaneArray> only (a state's mask members); never called.
[[maybe_unused]] LaneMaskArray operator<(const LaneArray&, const LaneArray&) { return {}; }

inline void setLane(LaneArray& a, int i, float v) { a.v[i] = v; }
inline void setLane(LaneMaskArray& a, int i, bool m) { a.v[i] = m ? 1.0f : 0.0f; }
inline void setLane(Vec3<LaneArray>& a, int i, const Vec3f& v) {
  a.x.v[i] = v.x, a.y.v[i] = v.y, a.z.v[i] = v.z;
}
inline void getLane(float& out, const LaneArray& a, int i) { out = a.v[i]; }
inline void getLane(bool& out, const LaneMaskArray& a, int i) { out = a.v[i] != 0.0f; }
inline void getLane(Vec3f& out, const Vec3<LaneArray>& a, int i) {
  out = Vec3f(a.x.v[i], a.y.v[i], a.z.v[i]);
}
inline void loadFrom(P& out, const LaneArray& a) { out = loadLanes(a.v); }
inline void loadFrom(M& out, const LaneMaskArray& a) { out = maskOf(a.v); }
inline void loadFrom(Vec3<P>& out, const Vec3<LaneArray>& a) {
  out = Vec3<P>(loadLanes(a.x.v), loadLanes(a.y.v), loadLanes(a.z.v));
}
inline void storeTo(LaneArray& a, const P& v) { storeLanes(v, a.v); }
inline void storeTo(LaneMaskArray& a, const M& m) { storeMask(m, a.v); }

// The lane-resident states of a refill queue.
template <template <class> class State>
struct alignas(64) Lanes {
  State<LaneArray> s;
  int32_t ray[W];
  bool glow;  // the members of State::zipGlow change (glow is on)

  void put(int i, const State<float>& x, int32_t r) {
    auto set = [i](auto& lanes, const auto& v) { setLane(lanes, i, v); };
    State<float>::zipFixed(s, x, set);
    State<float>::zipChanging(s, x, set);
    if (glow) State<float>::zipGlow(s, x, set);
    ray[i] = r;
  }
  State<float> lane(int i) const {
    State<float> x;
    auto get = [i](auto& v, const auto& lanes) { getLane(v, lanes, i); };
    State<float>::zipFixed(x, s, get);
    State<float>::zipChanging(x, s, get);
    if (glow) {
      State<float>::zipGlow(x, s, get);
    } else {
      State<float>::zipGlow(x, x, [](auto& v, const auto&) { v = {}; });
    }
    return x;
  }
  State<P> load() const {
    State<P> x;
    auto load = [](auto& v, const auto& lanes) { loadFrom(v, lanes); };
    State<P>::zipFixed(x, s, load);
    State<P>::zipChanging(x, s, load);
    if (glow) State<P>::zipGlow(x, s, load);
    return x;
  }
  // Only what a step changes.
  void store(const State<P>& x) {
    const auto store = [](auto& lanes, const auto& v) { storeTo(lanes, v); };
    State<P>::zipChanging(s, x, store);
    if (glow) State<P>::zipGlow(s, x, store);
  }
  bool active(int i) const { return s.active.v[i] != 0.0f; }
};

// Marches rays 0..n-1 through lane groups with refill: begin(r, state) starts ray r (false: it
// finished without a step, begin has recorded it), step(packet state) advances every lane once,
// finish(state, r) records the state of ray r, which has just finished.
template <template <class> class State, class Begin, class Step, class Finish>
void marchQueue(int n, bool glow, RayCounters& c, Begin begin, Step step, Finish finish) {
  Lanes<State> L;
  L.glow = glow;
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

// Stage 3 for the rays 0..n-1 of the workspace (primary or reflected); rays that miss the scene
// bound (or whose pre-pass cone was empty) finish without a step.
void marchRays(const CompiledScene& scene, float angle, PacketWorkspace& ws, int n, RayCounters& c,
               uint64_t& evals) {
  auto record = [&ws](const MarchState<float>& s, int r) {
    ws.t[r] = s.t, ws.hit[r] = s.hit ? 1.0f : 0.0f, ws.steps[r] = s.steps, ws.eps[r] = s.eps;
    ws.closest[r] = s.closest, ws.glow[r] = s.glow;
  };
  marchQueue<MarchState>(
      n, scene.env.glowIntensity > 0.0f, c,
      [&](int r, MarchState<float>& s) {
        beginPrimary(scene, s, Vec3f(ws.ox[r], ws.oy[r], ws.oz[r]),
                     Vec3f(ws.dx[r], ws.dy[r], ws.dz[r]), ws.tMin[r]);
        if (!s.active) record(s, r);
        return s.active;
      },
      [&](MarchState<P>& s) { marchStep(scene, angle, s, evals); }, record);
}

// Stage 5's shadow rays 0..n-1 of the workspace for one light; leaves visibility in sVis.
void marchShadows(const CompiledScene& scene, const Light& light, float angle, PacketWorkspace& ws,
                  int n, RayCounters& c) {
  auto record = [&ws](const ShadowState<float>& s, int r) { ws.sVis[r] = shadowVisibility(s); };
  marchQueue<ShadowState>(
      n, false, c,
      [&](int r, ShadowState<float>& s) {
        shadowBegin(scene, light, s, Vec3f(ws.sox[r], ws.soy[r], ws.soz[r]),
                    Vec3f(ws.sdx[r], ws.sdy[r], ws.sdz[r]), ws.sStart[r], ws.sEnd[r], true);
        if (!s.active) record(s, r);
        return s.active;
      },
      [&](ShadowState<P>& s) { shadowStep(scene, light, angle, s, c.shadowEvals); }, record);
}

template <class V>
void ensure(V& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

// Stages 4 and 5 for the hits of the rays in the workspace (their random numbers in ju, jv):
// surface, lights, shadow rays; leaves the shaded colours in red/green/blue and the reflections
// per hit; bounce as for shadeHit.
void shadeHits(const CompiledScene& scene, float angle, PacketWorkspace& ws, int bounce,
               RayCounters& c) {
  const int nh = static_cast<int>(ws.hits.size());
  const int nl = scene.numLights;
  const size_t perLight = static_cast<size_t>(nh) * (nl > 0 ? nl : 1);
  for (auto* v : {&ws.hox, &ws.hoy, &ws.hoz, &ws.hStart, &ws.rwr, &ws.rwg, &ws.rwb, &ws.rdx,
                  &ws.rdy, &ws.rdz, &ws.rox, &ws.roy, &ws.roz, &ws.rStart})
    ensure(*v, static_cast<size_t>(nh));
  for (auto* v : {&ws.cr, &ws.cg, &ws.cb, &ws.lvis, &ws.ldx, &ws.ldy, &ws.ldz, &ws.lEnd})
    ensure(*v, perLight);
  for (auto* v :
       {&ws.sox, &ws.soy, &ws.soz, &ws.sdx, &ws.sdy, &ws.sdz, &ws.sStart, &ws.sEnd, &ws.sVis})
    ensure(*v, static_cast<size_t>(nh));
  ensure(ws.sSample, static_cast<size_t>(nh));

  for (int base = 0; base < nh; base += W) {
    const int count = nh - base < W ? nh - base : W;
    alignas(64) float px[W], py[W], pz[W], rx[W], ry[W], rz[W], ep[W], valid[W], u[W], v[W];
    for (int i = 0; i < W; ++i) {
      const int h = base + (i < count ? i : 0);
      const int r = ws.hits[h];
      u[i] = ws.ju[h], v[i] = ws.jv[h];
      const Vec3f q = hitPoint(Vec3f(ws.ox[r], ws.oy[r], ws.oz[r]),
                               Vec3f(ws.dx[r], ws.dy[r], ws.dz[r]), ws.t[r]);
      px[i] = q.x, py[i] = q.y, pz[i] = q.z;
      rx[i] = ws.dx[r], ry[i] = ws.dy[r], rz[i] = ws.dz[r];
      ep[i] = ws.eps[r];
      valid[i] = i < count ? 1.0f : 0.0f;
    }
    const M mask = maskOf(valid);
    const Vec3<P> p(loadLanes(px), loadLanes(py), loadLanes(pz));
    const Vec3<P> rd(loadLanes(rx), loadLanes(ry), loadLanes(rz));
    SurfacePoint<P> sp =
        surfaceAt(scene, p, rd, loadLanes(ep), mask, loadLanes(u), loadLanes(v), c);
    c.laneSlots +=
        static_cast<uint64_t>(W) * (1 + normalEvaluations(scene.program) +
                                    (scene.env.aoStrength > 0.0f ? scene.env.aoSamples : 0));
    // As in shadeHit: the last bounce's reflection (the sky's), then the lights.
    if (scene.reflective && bounce == scene.settings.bounces)
      sp.color = sp.color + skyReflection(scene, sp);
    alignas(64) float lane[21][W];
    const P fields[21] = {sp.color.x,         sp.color.y,         sp.color.z,
                          sp.normal.x,        sp.normal.y,        sp.normal.z,
                          sp.iterations,      sp.origin.x,        sp.origin.y,
                          sp.origin.z,        sp.rayStart,        sp.reflectWeight.x,
                          sp.reflectWeight.y, sp.reflectWeight.z, sp.reflectDir.x,
                          sp.reflectDir.y,    sp.reflectDir.z,    sp.reflectOrigin.x,
                          sp.reflectOrigin.y, sp.reflectOrigin.z, sp.reflectStart};
    for (int k = 0; k < 21; ++k) storeLanes(fields[k], lane[k]);
    for (int i = 0; i < count; ++i) {
      const int r = ws.hits[base + i];
      ws.red[r] = lane[0][i], ws.green[r] = lane[1][i], ws.blue[r] = lane[2][i];
      ws.nx[r] = lane[3][i], ws.ny[r] = lane[4][i], ws.nz[r] = lane[5][i];
      ws.iterations[r] = lane[6][i];
      ws.hox[base + i] = lane[7][i], ws.hoy[base + i] = lane[8][i], ws.hoz[base + i] = lane[9][i];
      ws.hStart[base + i] = lane[10][i];
      ws.rwr[base + i] = lane[11][i], ws.rwg[base + i] = lane[12][i];
      ws.rwb[base + i] = lane[13][i];
      ws.rdx[base + i] = lane[14][i], ws.rdy[base + i] = lane[15][i];
      ws.rdz[base + i] = lane[16][i];
      ws.rox[base + i] = lane[17][i], ws.roy[base + i] = lane[18][i];
      ws.roz[base + i] = lane[19][i], ws.rStart[base + i] = lane[20][i];
    }
    for (int li = 0; li < nl; ++li) {
      const LightSample<P> ls =
          lightSample(scene.lights[li], sp, rd, scene.settings.maxDistance, mask, bounce);
      alignas(64) float out[8][W];
      storeMask(ls.lit, out[0]);
      const P lf[7] = {ls.dir.x,          ls.dir.y,          ls.dir.z,         ls.tMax,
                       ls.contribution.x, ls.contribution.y, ls.contribution.z};
      for (int k = 0; k < 7; ++k) storeLanes(lf[k], out[k + 1]);
      for (int i = 0; i < count; ++i) {
        const size_t k = static_cast<size_t>(li) * nh + base + i;
        ws.lvis[k] = out[0][i] != 0.0f ? 1.0f : -1.0f;  // -1: the light does not reach the hit
        ws.ldx[k] = out[1][i], ws.ldy[k] = out[2][i], ws.ldz[k] = out[3][i];
        ws.lEnd[k] = out[4][i];
        ws.cr[k] = out[5][i], ws.cg[k] = out[6][i], ws.cb[k] = out[7][i];
      }
    }
  }
  // Lights in order, as shadeHit adds them.
  for (int li = 0; li < nl; ++li) {
    const Light& light = scene.lights[li];
    const size_t off = static_cast<size_t>(li) * nh;
    if (light.shadows != ShadowMode::None) {
      int ns = 0;
      for (int h = 0; h < nh; ++h) {
        const size_t k = off + h;
        if (ws.lvis[k] < 0.0f) continue;
        ws.sox[ns] = ws.hox[h], ws.soy[ns] = ws.hoy[h], ws.soz[ns] = ws.hoz[h];
        ws.sdx[ns] = ws.ldx[k], ws.sdy[ns] = ws.ldy[k], ws.sdz[ns] = ws.ldz[k];
        ws.sStart[ns] = ws.hStart[h], ws.sEnd[ns] = ws.lEnd[k];
        ws.sSample[ns] = h;
        ++ns;
      }
      c.shadowRays += static_cast<uint64_t>(ns);
      marchShadows(scene, light, angle, ws, ns, c);
      for (int j = 0; j < ns; ++j) ws.lvis[off + ws.sSample[j]] = ws.sVis[j];
    }
    for (int h = 0; h < nh; ++h) {
      const size_t k = off + h;
      const int r = ws.hits[h];
      const Vec3f color =
          addLight<float>(Vec3f(ws.red[r], ws.green[r], ws.blue[r]), ws.lvis[k] >= 0.0f,
                          Vec3f(ws.cr[k], ws.cg[k], ws.cb[k]), ws.lvis[k]);
      ws.red[r] = color.x, ws.green[r] = color.y, ws.blue[r] = color.z;
    }
  }
}

// Stage 2 for the blocks a tile overlaps, packet-wide: per lane the arithmetic of blockStart().
void conePrepass(const CompiledScene& scene, const ConeBlocks& blocks, PacketWorkspace& ws,
                 RayCounters& c) {
  const int nb = blocks.count();
  ensure(ws.blockStart, static_cast<size_t>(nb));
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
    storeLanes(t, out);
    for (int i = 0; i < W && base + i < nb; ++i) ws.blockStart[base + i] = out[i];
  }
}

// Lanes of a packet as floats: load from / store to memory.
struct alignas(64) LaneValues {
  float v[W];
};
inline Vec3<P> loadVec(const LaneValues (&a)[3]) {
  return Vec3<P>(loadLanes(a[0].v), loadLanes(a[1].v), loadLanes(a[2].v));
}
inline void storeVec(const Vec3<P>& p, LaneValues (&a)[3]) {
  storeLanes(p.x, a[0].v), storeLanes(p.y, a[1].v), storeLanes(p.z, a[2].v);
}

// The tile with its passes: traceSample on lane groups of W consecutive samples (pixel-major),
// each group's lanes read back into per-sample results.
void renderTileLanes(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                     FilmRegion& film, RayCounters& c, PacketWorkspace& ws) {
  const int spp = samples.end - samples.begin;
  const float angle = pixelAngle(scene);
  const int tw = rect.width(), th = rect.height();
  ws.acc.assign(static_cast<size_t>(tw) * th, emptyFilmPixel());
  ws.passAcc.assign(static_cast<size_t>(tw) * th, emptyPassPixel());
  const ConeBlocks blocks(rect.x0, rect.y0, rect.x1, rect.y1);
  conePrepass(scene, blocks, ws, c);
  const int64_t total = static_cast<int64_t>(tw) * th * spp;
  for (int64_t base = 0; base < total; base += W) {
    int px[W], py[W], si[W];
    LaneValues o[3], d[3], start;
    for (int i = 0; i < W; ++i) {
      const int64_t g = base + i < total ? base + i : total - 1;
      const int local = static_cast<int>(g / spp);
      px[i] = rect.x0 + local % tw, py[i] = rect.y0 + local / tw;
      si[i] = samples.begin + static_cast<int>(g % spp);
      const Ray ray = primaryRay(scene, px[i], py[i], si[i]);
      o[0].v[i] = ray.origin.x, o[1].v[i] = ray.origin.y, o[2].v[i] = ray.origin.z;
      d[0].v[i] = ray.direction.x, d[1].v[i] = ray.direction.y, d[2].v[i] = ray.direction.z;
      start.v[i] = ws.blockStart[blocks.of(px[i], py[i])];
    }
    auto jitter = [&](int bounce, P& u, P& v) {
      LaneValues ju, jv;
      for (int i = 0; i < W; ++i)
        bounceJitter(scene, px[i], py[i], si[i], bounce, ju.v[i], jv.v[i]);
      u = loadLanes(ju.v), v = loadLanes(jv.v);
    };
    const SampleResult<P> s =
        traceSample<P>(scene, loadVec(o), loadVec(d), loadLanes(start.v), angle, jitter, c);
    // (Lane slots are not counted here: the lane utilisation is the refilling tracer's figure.)
    // Each vector field of the result, then each scalar one, as lanes.
    const Vec3<P>* vecs[] = {&s.color,           &s.normal,
                             &s.passes.diffuse,  &s.passes.specular,
                             &s.passes.ambient,  &s.passes.reflection,
                             &s.passes.emission, &s.passes.background,
                             &s.passes.fog,      &s.passes.shadow,
                             &s.passes.position};
    constexpr int kVecs = sizeof vecs / sizeof vecs[0];
    LaneValues vl[kVecs][3];
    for (int k = 0; k < kVecs; ++k) storeVec(*vecs[k], vl[k]);
    const P scalars[] = {
        s.depth,     s.steps,           s.iterations, select(s.hit, P(1.0f), P(0.0f)),
        s.passes.ao, s.passes.material, s.passes.trap};
    constexpr int kScalars = sizeof scalars / sizeof scalars[0];
    LaneValues sl[kScalars];
    for (int k = 0; k < kScalars; ++k) storeLanes(scalars[k], sl[k].v);
    for (int i = 0; i < W && base + i < total; ++i) {
      auto vec = [&](int k) { return Vec3f(vl[k][0].v[i], vl[k][1].v[i], vl[k][2].v[i]); };
      SampleResult<float> r;
      r.color = vec(0), r.normal = vec(1);
      SamplePasses<float>& q = r.passes;
      q.diffuse = vec(2), q.specular = vec(3), q.ambient = vec(4), q.reflection = vec(5);
      q.emission = vec(6), q.background = vec(7), q.fog = vec(8), q.shadow = vec(9);
      q.position = vec(10);
      r.depth = sl[0].v[i], r.steps = sl[1].v[i], r.iterations = sl[2].v[i];
      r.hit = sl[3].v[i] != 0.0f;
      q.ao = sl[4].v[i], q.material = sl[5].v[i], q.trap = sl[6].v[i];
      const size_t at = static_cast<size_t>(py[i] - rect.y0) * tw + (px[i] - rect.x0);
      addSample(ws.acc[at], si[i], r, c);
      addPasses(ws.passAcc[at], si[i], r);
    }
  }
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) {
      const size_t at = static_cast<size_t>(y) * tw + x;
      mergePixel(film.at(rect.x0 + x, rect.y0 + y), ws.acc[at]);
      mergePasses(film.passAt(rect.x0 + x, rect.y0 + y), ws.passAcc[at]);
    }
}

}  // namespace

void renderTilePackets(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                       FilmRegion& film, RayCounters& c, PacketWorkspace& ws) {
  if (scene.settings.passes && film.hasPasses()) {
    renderTileLanes(scene, rect, samples, film, c, ws);
    return;
  }
  const int spp = samples.end - samples.begin;
  const float angle = pixelAngle(scene);
  const int x0 = rect.x0, y0 = rect.y0, tw = rect.width(), th = rect.height();
  // Pixels in 4x4 blocks so that neighbouring lanes trace neighbouring rays.
  std::vector<int32_t>& order = ws.order;
  order.clear();
  for (int by = 0; by < th; by += 4)
    for (int bx = 0; bx < tw; bx += 4)
      for (int y = by; y < by + 4 && y < th; ++y)
        for (int x = bx; x < bx + 4 && x < tw; ++x) order.push_back(y * tw + x);
  // The tile's pixels accumulate here, in cache, and go to the film once at the end: tiles next
  // to each other are usually rendered at the same time by different threads, and pixels of the
  // film at their border share cache lines.
  ws.acc.assign(order.size(), emptyFilmPixel());
  const ConeBlocks blocks(rect.x0, rect.y0, rect.x1, rect.y1);
  conePrepass(scene, blocks, ws, c);

  const int64_t total = static_cast<int64_t>(order.size()) * spp;
  for (int64_t begin = 0; begin < total; begin += kChunk) {
    const int n = static_cast<int>(total - begin < kChunk ? total - begin : kChunk);
    for (auto* v :
         {&ws.ox, &ws.oy, &ws.oz, &ws.dx, &ws.dy, &ws.dz, &ws.t, &ws.eps, &ws.steps, &ws.hit,
          &ws.red, &ws.green, &ws.blue, &ws.nx, &ws.ny, &ws.nz, &ws.iterations, &ws.tMin})
      ensure(*v, static_cast<size_t>(n));
    ensure(ws.pixel, static_cast<size_t>(n));
    // Stage 1. Samples pixel-major, in sample order within a pixel; positions per sample, the
    // camera rays a lane group at a time.
    for (int base = 0; base < n; base += W) {
      alignas(64) float sx[W], sy[W], lu[W], lv[W], st[W];
      for (int i = 0; i < W; ++i) {
        const int64_t g = begin + (base + i < n ? base + i : n - 1);
        const int local = order[static_cast<size_t>(g / spp)];
        const int x = x0 + local % tw, y = y0 + local / tw;
        const SamplePosition p =
            samplePosition(scene, x, y, samples.begin + static_cast<int>(g % spp));
        sx[i] = p.x, sy[i] = p.y, lu[i] = p.lu, lv[i] = p.lv, st[i] = p.shutter;
        if (base + i < n) {
          ws.tMin[base + i] = ws.blockStart[blocks.of(x, y)];
          ws.pixel[base + i] = local;
        }
      }
      const RayOf<P> ray = cameraRay(scene, loadLanes(sx), loadLanes(sy), loadLanes(lu),
                                     loadLanes(lv), loadLanes(st));
      alignas(64) float out[6][W];
      const P fields[6] = {ray.origin.x,    ray.origin.y,    ray.origin.z,
                           ray.direction.x, ray.direction.y, ray.direction.z};
      for (int k = 0; k < 6; ++k) storeLanes(fields[k], out[k]);
      for (int i = 0; i < W && base + i < n; ++i) {
        const int r = base + i;
        ws.ox[r] = out[0][i], ws.oy[r] = out[1][i], ws.oz[r] = out[2][i];
        ws.dx[r] = out[3][i], ws.dy[r] = out[4][i], ws.dz[r] = out[5][i];
      }
    }
    c.primaryRays += static_cast<uint64_t>(n);
    for (auto* v : {&ws.closest, &ws.glow, &ws.wr, &ws.wg, &ws.wb, &ws.t0})
      ensure(*v, static_cast<size_t>(n));
    ensure(ws.slotSample, static_cast<size_t>(n));
    ensure(ws.results, static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) ws.slotSample[i] = i, ws.t0[i] = 0.0f;
    marchRays(scene, angle, ws, n, c, c.primaryEvals);
    // Stages 4-6 for the primary rays, then for each bounce's reflected rays, compacted into the
    // first slots; the samples' colours add up in `results`.
    const int bounces = scene.settings.bounces;
    int slots = n;
    for (int bounce = 0; slots > 0; ++bounce) {
      ws.hits.clear();
      for (int r = 0; r < slots; ++r)
        if (ws.hit[r] != 0.0f) ws.hits.push_back(r);
      const size_t nh = ws.hits.size();
      ensure(ws.ju, nh), ensure(ws.jv, nh);
      for (size_t h = 0; h < nh; ++h) {
        if (!scene.reflective) {
          ws.ju[h] = ws.jv[h] = 0.5f;
          continue;
        }
        const int i = ws.slotSample[ws.hits[h]];
        const int local = ws.pixel[i];
        bounceJitter(scene, x0 + local % tw, y0 + local / tw,
                     samples.begin + static_cast<int>((begin + i) % spp), bounce, ws.ju[h],
                     ws.jv[h]);
      }
      shadeHits(scene, angle, ws, bounce, c);
      for (int r = 0; r < slots; ++r) {
        const bool hit = ws.hit[r] != 0.0f;
        const Vec3f ro(ws.ox[r], ws.oy[r], ws.oz[r]), rd(ws.dx[r], ws.dy[r], ws.dz[r]);
        const Vec3f color =
            segmentColor<float>(scene, ro, rd, ws.t0[r], hit, ws.t[r], ws.glow[r], ws.closest[r],
                                hit ? Vec3f(ws.red[r], ws.green[r], ws.blue[r]) : Vec3f(0.0f));
        SampleResult<float>& out = ws.results[ws.slotSample[r]];
        if (bounce == 0) {
          out.color = color;
          out.hit = hit;
          out.steps = ws.steps[r];
          out.depth = hit ? ws.t[r] : INFINITY;
          out.normal = hit ? Vec3f(ws.nx[r], ws.ny[r], ws.nz[r]) : Vec3f(0.0f);
          out.iterations = hit ? ws.iterations[r] : 0.0f;
        } else {
          out.color = out.color +
                      clampIndirect(scene.settings, Vec3f(ws.wr[r], ws.wg[r], ws.wb[r]) * color);
        }
      }
      if (bounce == bounces || !scene.reflective) break;
      // The next bounce's rays: hits whose reflection still weighs enough, in slot order (a slot
      // is rewritten only after it has been read).
      int next = 0;
      for (size_t h = 0; h < nh; ++h) {
        const int r = ws.hits[h];
        const Vec3f w = (bounce == 0 ? Vec3f(1.0f) : Vec3f(ws.wr[r], ws.wg[r], ws.wb[r])) *
                        Vec3f(ws.rwr[h], ws.rwg[h], ws.rwb[h]);
        if (!(maxComponent(w) > kMinReflection)) continue;
        const Vec3f dir(ws.rdx[h], ws.rdy[h], ws.rdz[h]);
        const Vec3f o = bounceOrigin(Vec3f(ws.rox[h], ws.roy[h], ws.roz[h]), dir, ws.t[r]);
        const float start = ws.t[r] + ws.rStart[h];
        const int j = next++;
        ws.slotSample[j] = ws.slotSample[r];
        ws.wr[j] = w.x, ws.wg[j] = w.y, ws.wb[j] = w.z;
        ws.ox[j] = o.x, ws.oy[j] = o.y, ws.oz[j] = o.z;
        ws.dx[j] = dir.x, ws.dy[j] = dir.y, ws.dz[j] = dir.z;
        ws.tMin[j] = start, ws.t0[j] = start;
      }
      slots = next;
      c.bounceRays += static_cast<uint64_t>(slots);
      if (slots > 0) marchRays(scene, angle, ws, slots, c, c.bounceEvals);
    }
    // Stage 7, in sample order.
    for (int i = 0; i < n; ++i)
      addSample(ws.acc[ws.pixel[i]], samples.begin + static_cast<int>((begin + i) % spp),
                ws.results[i], c);
  }
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) mergePixel(film.at(x0 + x, y0 + y), ws.acc[y * tw + x]);
}

}  // namespace rm
