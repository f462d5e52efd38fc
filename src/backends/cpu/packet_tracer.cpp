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

  void put(int i, const State<float>& x, int32_t r) {
    auto set = [i](auto& lanes, const auto& v) { setLane(lanes, i, v); };
    State<float>::zipFixed(s, x, set);
    State<float>::zipChanging(s, x, set);
    ray[i] = r;
  }
  State<float> lane(int i) const {
    State<float> x;
    auto get = [i](auto& v, const auto& lanes) { getLane(v, lanes, i); };
    State<float>::zipFixed(x, s, get);
    State<float>::zipChanging(x, s, get);
    return x;
  }
  State<P> load() const {
    State<P> x;
    auto load = [](auto& v, const auto& lanes) { loadFrom(v, lanes); };
    State<P>::zipFixed(x, s, load);
    State<P>::zipChanging(x, s, load);
    return x;
  }
  // Only what a step changes.
  void store(const State<P>& x) {
    State<P>::zipChanging(s, x, [](auto& lanes, const auto& v) { storeTo(lanes, v); });
  }
  bool active(int i) const { return s.active.v[i] != 0.0f; }
};

// Marches rays 0..n-1 through lane groups with refill: begin(r, state) starts ray r (false: it
// finished without a step, begin has recorded it), step(packet state) advances every lane once,
// finish(state, r) records the state of ray r, which has just finished.
template <template <class> class State, class Begin, class Step, class Finish>
void marchQueue(int n, RayCounters& c, Begin begin, Step step, Finish finish) {
  Lanes<State> L;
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

// Stage 3 for the primary rays 0..n-1 of the workspace; rays that miss the scene bound (or whose
// pre-pass cone was empty) finish without a step.
void marchPrimary(const CompiledScene& scene, float angle, PacketWorkspace& ws, int n,
                  RayCounters& c) {
  auto record = [&ws](const MarchState<float>& s, int r) {
    ws.t[r] = s.t, ws.hit[r] = s.hit ? 1.0f : 0.0f, ws.steps[r] = s.steps, ws.eps[r] = s.eps;
  };
  marchQueue<MarchState>(
      n, c,
      [&](int r, MarchState<float>& s) {
        beginPrimary(scene, s, Vec3f(ws.ox[r], ws.oy[r], ws.oz[r]),
                     Vec3f(ws.dx[r], ws.dy[r], ws.dz[r]), ws.tMin[r]);
        if (!s.active) record(s, r);
        return s.active;
      },
      [&](MarchState<P>& s) { marchStep(scene, angle, s, c.primaryEvals); }, record);
}

// Stage 5's shadow rays 0..n-1 of the workspace for one light; leaves visibility in sVis.
void marchShadows(const CompiledScene& scene, const Light& light, float angle, PacketWorkspace& ws,
                  int n, RayCounters& c) {
  auto record = [&ws](const ShadowState<float>& s, int r) { ws.sVis[r] = shadowVisibility(s); };
  marchQueue<ShadowState>(
      n, c,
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

// Stages 4 and 5 for the hit samples of the chunk: surface, lights, shadow rays; leaves the
// shaded colours in red/green/blue.
void shadeHits(const CompiledScene& scene, float angle, PacketWorkspace& ws, RayCounters& c) {
  const int nh = static_cast<int>(ws.hits.size());
  const int nl = scene.numLights;
  const size_t perLight = static_cast<size_t>(nh) * (nl > 0 ? nl : 1);
  for (auto* v : {&ws.hox, &ws.hoy, &ws.hoz, &ws.hStart}) ensure(*v, static_cast<size_t>(nh));
  for (auto* v : {&ws.cr, &ws.cg, &ws.cb, &ws.lvis, &ws.ldx, &ws.ldy, &ws.ldz, &ws.lEnd})
    ensure(*v, perLight);
  for (auto* v :
       {&ws.sox, &ws.soy, &ws.soz, &ws.sdx, &ws.sdy, &ws.sdz, &ws.sStart, &ws.sEnd, &ws.sVis})
    ensure(*v, static_cast<size_t>(nh));
  ensure(ws.sSample, static_cast<size_t>(nh));

  for (int base = 0; base < nh; base += W) {
    const int count = nh - base < W ? nh - base : W;
    alignas(64) float px[W], py[W], pz[W], rx[W], ry[W], rz[W], ep[W], valid[W];
    for (int i = 0; i < W; ++i) {
      const int r = ws.hits[base + (i < count ? i : 0)];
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
    const SurfacePoint<P> sp = surfaceAt(scene, p, loadLanes(ep), mask, c);
    c.laneSlots +=
        static_cast<uint64_t>(W) * (1 + normalEvaluations(scene.program) +
                                    (scene.env.aoStrength > 0.0f ? scene.env.aoSamples : 0));
    alignas(64) float lane[11][W];
    const P fields[11] = {sp.color.x,  sp.color.y,  sp.color.z,    sp.normal.x,
                          sp.normal.y, sp.normal.z, sp.iterations, sp.origin.x,
                          sp.origin.y, sp.origin.z, sp.rayStart};
    for (int k = 0; k < 11; ++k) storeLanes(fields[k], lane[k]);
    for (int i = 0; i < count; ++i) {
      const int r = ws.hits[base + i];
      ws.red[r] = lane[0][i], ws.green[r] = lane[1][i], ws.blue[r] = lane[2][i];
      ws.nx[r] = lane[3][i], ws.ny[r] = lane[4][i], ws.nz[r] = lane[5][i];
      ws.iterations[r] = lane[6][i];
      ws.hox[base + i] = lane[7][i], ws.hoy[base + i] = lane[8][i], ws.hoz[base + i] = lane[9][i];
      ws.hStart[base + i] = lane[10][i];
    }
    for (int li = 0; li < nl; ++li) {
      const LightSample<P> ls =
          lightSample(scene.lights[li], sp, rd, scene.settings.maxDistance, mask);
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

}  // namespace

void renderTilePackets(const CompiledScene& scene, const schedule::Rect& rect, SampleRange samples,
                       FilmRegion& film, RayCounters& c, PacketWorkspace& ws) {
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
    marchPrimary(scene, angle, ws, n, c);
    ws.hits.clear();
    for (int i = 0; i < n; ++i)
      if (ws.hit[i] != 0.0f) ws.hits.push_back(i);
    shadeHits(scene, angle, ws, c);
    // Stages 6 and 7, in sample order.
    for (int i = 0; i < n; ++i) {
      const bool hit = ws.hit[i] != 0.0f;
      ShadeResult<float> shaded = unshaded<float>();
      if (hit) {
        shaded.color = Vec3f(ws.red[i], ws.green[i], ws.blue[i]);
        shaded.normal = Vec3f(ws.nx[i], ws.ny[i], ws.nz[i]);
        shaded.iterations = ws.iterations[i];
      }
      const SampleResult<float> s = composeSample<float>(scene, Vec3f(ws.dx[i], ws.dy[i], ws.dz[i]),
                                                         hit, ws.t[i], ws.steps[i], shaded);
      addSample(ws.acc[ws.pixel[i]], samples.begin + static_cast<int>((begin + i) % spp), s, c);
    }
  }
  for (int y = 0; y < th; ++y)
    for (int x = 0; x < tw; ++x) mergePixel(film.at(x0 + x, y0 + y), ws.acc[y * tw + x]);
}

}  // namespace rm
