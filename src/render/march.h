// Sphere tracing (Hart 1996; the seed's pseudo code, 1.1) and the other probes of the distance
// field: normals, hard and soft shadows, ambient occlusion. Written once for every lane type;
// inactive lanes are masked and counted out.
#pragma once

#include <stdint.h>

#include "render/camera.h"
#include "render/compiled_scene.h"
#include "render/counters.h"
#include "sdf/evaluate.h"

namespace rm {

// Surface threshold at distance t along the ray.
template <class F>
RM_HD inline F surfaceEpsilon(const RenderSettings& s, float pixelAngle, F t) {
  if (s.epsilonMode == EpsilonMode::Absolute) return F(s.epsilon);
  return max(t * F(s.epsilon * pixelAngle), F(1e-6f));
}

// Clips [tStart, tEnd] to the scene's bounding sphere (when known: it holds every surface, so this
// is exact, and always on); lanes whose ray misses it are deactivated before any evaluation.
// `grow`: how far outside the scene the ray still sees it (a surface threshold, absolute);
// `softness`: the same per unit of t (a soft shadow's penumbra, or a relative threshold).
template <class F>
RM_HD inline void clipToBound(const Program& prog, const Vec3<F>& ro, const Vec3<F>& rd, F& tStart,
                              F& tEnd, MaskOf<F>& active, float softness = 0.0f,
                              float grow = 0.0f) {
  if (prog.boundRadius < 0.0f) return;
  const Vec3<F> oc = ro - Vec3<F>::load(prog.boundCenter);
  const float r0 = prog.boundRadius * 1.001f + 1e-4f + grow;
  F radius(r0);
  if (softness > 0.0f) {
    // A soft shadow ray sees the scene up to t / softness away (its penumbra): the bound grows by
    // that much for every t the ray can spend near it, t <= (|oc| + r0) softness / (softness - 1).
    if (softness <= 1.0f) return;
    radius = radius + (length(oc) + F(r0)) * F(1.0f / (softness - 1.0f));
  }
  const F b = dot(oc, rd);
  const F disc = b * b - (dot(oc, oc) - radius * radius);
  const F root = sqrt(max(disc, F(0.0f)));
  tStart = max(tStart, -b - root);
  tEnd = min(tEnd, -b + root);
  active = active & (disc >= F(0.0f)) & (tEnd > tStart);
}

// Sphere tracing state of one ray per lane. One step is marchStep(); the scalar loop below and the
// CPU packet scheduler (which refills finished lanes) both drive it, so they compute identically.
template <class F>
struct MarchState {
  Vec3<F> ro, rd;
  F t, tEnd;
  F steps;
  F eps;      // the surface threshold at the last step (at the hit, once hit)
  F prevD;    // |distance| of the previous step
  F stepLen;  // length of the previous step
  F omega;    // over-relaxation factor; drops to 1 after the first failed relaxed step
  F dist;     // the signed distance estimate at the last step (at the hit, once hit)
  F closest;  // with glow: the smallest |d| / t the ray has seen, how close it passed to a surface
  F glow;     // with glow: its steps, each weighted by how close it was, exp(-(|d| / t) / radius)
  MaskOf<F> active, hit;

  // The members, for code that keeps states lane by lane in arrays (the packet tracer's refill):
  // fn(a.m, b.m) for each member m of two states of any lane types; fixed: those a step never
  // changes.
  template <class A, class B, class Fn>
  static void zipFixed(A& a, B& b, Fn&& fn) {
    fn(a.ro, b.ro), fn(a.rd, b.rd), fn(a.tEnd, b.tEnd);
  }
  template <class A, class B, class Fn>
  static void zipChanging(A& a, B& b, Fn&& fn) {
    fn(a.t, b.t), fn(a.steps, b.steps), fn(a.eps, b.eps), fn(a.prevD, b.prevD);
    fn(a.dist, b.dist), fn(a.stepLen, b.stepLen), fn(a.omega, b.omega);
    fn(a.active, b.active), fn(a.hit, b.hit);
  }
  // Those a step changes only with glow on (scene.env.glowIntensity > 0).
  template <class A, class B, class Fn>
  static void zipGlow(A& a, B& b, Fn&& fn) {
    fn(a.closest, b.closest), fn(a.glow, b.glow);
  }
  // What the stages after a march read of it (where and how it stopped; its ray is the path's,
  // PathRay in sample.h), for code that keeps finished states (the packet tracer's LaneStore); and
  // what only glow reads.
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.t, b.t), fn(a.eps, b.eps), fn(a.dist, b.dist), fn(a.steps, b.steps), fn(a.hit, b.hit);
  }
  template <class A, class B, class Fn>
  static void zipOptional(A& a, B& b, Fn&& fn) {
    zipGlow(a, b, fn);
  }
};

constexpr float kOverRelaxation = 1.5f;

// The over-relaxation factor a ray starts with.
RM_HD inline float initialOmega(const CompiledScene& scene) {
  return (scene.program.features & kFeatureOverRelaxation) ? kOverRelaxation : 1.0f;
}

// How far from the scene a march still sees it, per unit of t and in absolute units: its surface
// threshold (a ray that passes a silhouette within it stops there) and, with glow, the distance
// at which a step's glow has fallen below 1e-3 of a step's at the surface. The scene bound, grown
// by these, clips no ray whose picture it would change.
RM_HD inline void marchReach(const CompiledScene& scene, float& perT, float& absolute) {
  const RenderSettings& s = scene.settings;
  const bool pixel = s.epsilonMode == EpsilonMode::Pixel;
  perT = pixel ? s.epsilon * pixelAngle(scene) * 1.01f : 0.0f;
  absolute = pixel ? 1e-6f : s.epsilon * 1.01f;
  if (scene.env.glowIntensity > 0.0f) perT = fmaxf(perT, 6.91f * scene.env.glowRadius);
}

template <class F>
RM_HD inline void marchBegin(const CompiledScene& scene, MarchState<F>& st, const Vec3<F>& ro,
                             const Vec3<F>& rd, MaskOf<F> active, F tMin = F(0.0f)) {
  st.ro = ro;
  st.rd = rd;
  st.t = F(0.0f);
  st.tEnd = F(scene.settings.maxDistance);
  float perT, absolute;
  marchReach(scene, perT, absolute);
  // (softness 1 / perT: no clip at all when it is 1 or more.)
  clipToBound(scene.program, ro, rd, st.t, st.tEnd, active, perT > 0.0f ? 1.0f / perT : 0.0f,
              absolute);
  st.t = max(st.t, tMin);
  st.steps = F(0.0f);
  st.eps = F(0.0f);
  st.prevD = F(0.0f);
  st.dist = F(0.0f);
  st.stepLen = F(0.0f);
  st.omega = F(initialOmega(scene));
  st.closest = F(1e30f);
  st.glow = F(0.0f);
  st.active = active;
  st.hit = active & !active;
}

// One step for the active lanes. Over-relaxation after Keinert et al., "Enhanced Sphere Tracing"
// (2014): steps of omega * d while consecutive unbounding spheres overlap; when they do not, the
// last step may have passed a surface, so step back and continue unrelaxed. A relaxed step that
// lands inside (d < 0) counts as failed too: fractal estimators are not exact distances, so the
// overlap test alone lets relaxed steps tunnel into lobes.
// Glow: kGlowAsScene tests the scene at each step; a renderer that has chosen once for a batch of
// rays passes kGlowOn or kGlowOff, and the step has no test.
enum GlowChoice { kGlowAsScene, kGlowOn, kGlowOff };

template <class F, GlowChoice Glow = kGlowAsScene>
RM_HD inline void marchStep(const CompiledScene& scene, float pixelAngle, MarchState<F>& st,
                            uint64_t& evals) {
  const RenderSettings& s = scene.settings;
  const F d = distanceAt(scene.program, fma(st.rd, st.t, st.ro));
  evals += static_cast<uint64_t>(countActive(st.active));
  const F eps = surfaceEpsilon(s, pixelAngle, st.t);
  st.steps = select(st.active, st.steps + F(1.0f), st.steps);
  const F ad = abs(d);
  const MaskOf<F> fail = (st.omega > F(1.0f)) & ((ad + st.prevD < st.stepLen) | (d < F(0.0f)));
  const F step = select(fail, st.stepLen * (F(1.0f) - st.omega), d * st.omega * F(s.stepFactor));
  if (Glow == kGlowOn || (Glow == kGlowAsScene && scene.env.glowIntensity > 0.0f)) {
    // A step's glow counts as many plain steps as it is long: a relaxed one omega of them, a
    // failed one (taken back) none, so that relaxation leaves the glow as it was.
    const F near = ad / max(st.t, F(1e-6f));
    const F weight = select(fail, F(0.0f), st.omega);
    st.closest = select(st.active, min(st.closest, near), st.closest);
    st.glow =
        select(st.active, st.glow + exp(near * F(-1.0f / scene.env.glowRadius)) * weight, st.glow);
  }
  st.omega = select(fail, F(1.0f), st.omega);
  st.prevD = select(st.active, ad, st.prevD);
  st.dist = select(st.active, d, st.dist);
  const MaskOf<F> arrived = st.active & !fail & (d < eps);
  st.hit = st.hit | arrived;
  st.eps = select(st.active, eps, st.eps);
  st.active = st.active & !arrived;
  st.stepLen = select(st.active, step, st.stepLen);
  st.t = select(st.active, st.t + step, st.t);
  st.active = st.active & (st.t < st.tEnd) & (st.steps < F(static_cast<float>(s.maxSteps)));
}

// The end of a march that hit: where it stopped is anywhere in the band the threshold allows
// (d < eps), wherever its steps (relaxed or not, from the bound or the pre-pass) happened to land.
// One more evaluation moves it onto the level d = eps / 2: a plain step to that level, then the
// secant through the two estimates, so that marches that stepped differently stop at nearly the
// same point (the picture does not depend on the path the steps took). Where the field is not
// falling along the ray (grazing rays, or a step back inside), the plain step is kept.
template <class F>
RM_HD inline void refineHit(const CompiledScene& scene, float pixelAngle, const Vec3<F>& ro,
                            const Vec3<F>& rd, MarchState<F>& st, uint64_t& evals) {
  const F level = st.eps * F(0.5f);
  const F x1 = st.dist - level;
  const F d1 = distanceAt(scene.program, fma(rd, st.t + x1, ro));
  evals += static_cast<uint64_t>(countActive(st.hit));
  const MaskOf<F> far = abs(x1) > st.eps * F(1e-3f);
  const F slope = (st.dist - d1) / select(far, x1, F(1.0f));
  // (Never back by half the way the ray came: a ray that starts inside a solid stays put.)
  const F x = max(select(far & (slope > F(0.25f)), x1 / slope, x1), st.t * F(-0.5f));
  st.t = select(st.hit, st.t + x, st.t);
  st.eps = select(st.hit, surfaceEpsilon(scene.settings, pixelAngle, st.t), st.eps);
  st.dist = select(st.hit, level, st.dist);
}

// Cone marching (Amanatides 1984; as a depth pre-pass, e.g. "Cone marching" by Mercury, 2012):
// one ray along a cone's axis, tan(half angle) = k, steps while the unbounding sphere still
// covers the cone's cross-section. Returns the axial distance up to which the whole cone is empty;
// `empty` lanes found nothing before tEnd (every ray inside the cone misses).
template <class F>
RM_HD inline F coneMarch(const CompiledScene& scene, const Vec3<F>& ro, const Vec3<F>& axis,
                         float k, MaskOf<F>& empty, uint64_t& evals, int& steps) {
  F t(0.0f), tEnd(scene.settings.maxDistance);
  MaskOf<F> active = F(0.0f) == F(0.0f);
  // The scene's bound grown by the cone's radius (t k at distance t), as a soft shadow's is by its
  // penumbra: a cone whose axis misses the bound may still hold rays that hit.
  clipToBound(scene.program, ro, axis, t, tEnd, active, 1.0f / (k * 1.01f));
  empty = !active;
  // Near a surface the steps shrink geometrically; stop once the sphere is within 25% of the
  // cone's radius, which is still covered.
  for (steps = 0; steps < scene.settings.maxSteps && any(active); ++steps) {
    const F d = distanceAt(scene.program, fma(axis, t, ro));
    evals += static_cast<uint64_t>(countActive(active));
    const F r = t * F(k);
    active = active & (d > r * F(1.25f));
    // The sphere of radius d covers the cone up to about t + (d - r) / (1 + k).
    t = select(active, t + (d - r) * F(1.0f / (1.0f + k)), t);
    const MaskOf<F> out = active & (t >= tEnd);
    empty = empty | out;
    active = active & !out;
  }
  return t;
}

// A whole march; the finished state holds where it stopped (t), whether it hit, its steps and the
// surface threshold there (eps).
template <class F>
RM_HD inline MarchState<F> march(const CompiledScene& scene, const Vec3<F>& ro, const Vec3<F>& rd,
                                 MaskOf<F> active, float pixelAngle, uint64_t& evals,
                                 F tMin = F(0.0f)) {
  MarchState<F> st;
  marchBegin(scene, st, ro, rd, active, tMin);
  while (any(st.active)) marchStep(scene, pixelAngle, st, evals);
  return st;
}

// Surface normal from the field's gradient: tetrahedral 4-sample differences (Inigo Quilez,
// "Normals for an SDF"), or 6-sample central differences when that feature is off.
template <class F>
RM_HD inline Vec3<F> surfaceNormal(const Program& prog, const Vec3<F>& p, F h) {
  if (!(prog.features & kFeatureTetraNormals)) {
    const F dx =
        distanceAt(prog, Vec3<F>(p.x + h, p.y, p.z)) - distanceAt(prog, Vec3<F>(p.x - h, p.y, p.z));
    const F dy =
        distanceAt(prog, Vec3<F>(p.x, p.y + h, p.z)) - distanceAt(prog, Vec3<F>(p.x, p.y - h, p.z));
    const F dz =
        distanceAt(prog, Vec3<F>(p.x, p.y, p.z + h)) - distanceAt(prog, Vec3<F>(p.x, p.y, p.z - h));
    return normalize(Vec3<F>(dx, dy, dz));
  }
  // The corners of a cube of half-side h / sqrt(3): each sample h from p, as the central
  // differences' are, so that both see the field at the same scale (with the corners at
  // (+-h, +-h, +-h) they were sqrt(3) h away: smoother normals, 2x the pixels that moved).
  const F k = h * F(0.57735027f);
  const F a = distanceAt(prog, Vec3<F>(p.x + k, p.y - k, p.z - k));
  const F b = distanceAt(prog, Vec3<F>(p.x - k, p.y - k, p.z + k));
  const F c = distanceAt(prog, Vec3<F>(p.x - k, p.y + k, p.z - k));
  const F d = distanceAt(prog, Vec3<F>(p.x + k, p.y + k, p.z + k));
  return normalize(Vec3<F>(a - b - c + d, -a - b + c + d, -a + b - c + d));
}

RM_HD inline int normalEvaluations(const Program& prog) {
  return (prog.features & kFeatureTetraNormals) ? 4 : 6;
}

// Visibility of a light along a shadow ray, one ray per lane (0 = occluded, 1 = lit). Hard: the
// proposal's second ray, stopping at the first blocker. Soft: the light is a disc of angular
// radius atan(1 / softness), and the ray estimates how much of it the scene hides from the
// closest approach r = softness d / t, which runs from -1 (the blocker's edge a whole light
// radius inside the ray: all hidden) to 1 (a radius outside: all lit). The ray goes on into the
// blocker until r reaches -1, so the penumbra lies on both sides of the geometric shadow edge, as
// a disc's does, and between two samples the closest approach is that of the two spheres' lens
// (Inigo Quilez, "Soft shadows in raymarched SDFs", 2010 and its 2018 improvement), which keeps
// the penumbra free of the bands that stepping leaves. The visible fraction is then the smooth
// cubic 1/4 (1 + r)^2 (2 - r), close to the exact overlap of two discs
// (tests/render_test.cpp, SoftShadows). `vis` holds r; hard shadows use r = -1 or 1. Driven by
// shadowRay() below and by the CPU packet scheduler.
template <class F>
struct ShadowState {
  Vec3<F> ro, rd;
  F t, tEnd;
  F steps;
  F vis;             // the closest approach r of the current blocker (see above)
  F acc;             // soft: the visible fraction left by the blockers already passed through
  F prevR;           // soft: r at the previous confirmed sample
  MaskOf<F> inside;  // soft: that sample was inside a blocker
  F depth;  // soft: how far the ray has gone below the surface threshold (d < eps) without a break
  F prevD, stepLen, omega;  // over-relaxation, as in MarchState
  F fade;                   // with a light's reach: 1 / the ray's length (see shadowFaded), else 0
  MaskOf<F> active;

  // As MarchState's.
  template <class A, class B, class Fn>
  static void zipFixed(A& a, B& b, Fn&& fn) {
    fn(a.ro, b.ro), fn(a.rd, b.rd), fn(a.tEnd, b.tEnd), fn(a.fade, b.fade);
  }
  template <class A, class B, class Fn>
  static void zipChanging(A& a, B& b, Fn&& fn) {
    fn(a.t, b.t), fn(a.steps, b.steps), fn(a.vis, b.vis), fn(a.prevD, b.prevD);
    fn(a.acc, b.acc), fn(a.prevR, b.prevR), fn(a.inside, b.inside), fn(a.depth, b.depth);
    fn(a.stepLen, b.stepLen), fn(a.omega, b.omega), fn(a.active, b.active);
  }
  template <class A, class B, class Fn>
  static void zipGlow(A&, B&, Fn&&) {}
};

// A shadow ray: from a surface point toward a light (shadowRayOf, shade.h), in the lanes `lit`.
template <class F>
struct ShadowRay {
  Vec3<F> origin, dir;
  F start, end;
  MaskOf<F> lit;

  // As MarchState's zip lists.
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.origin, b.origin), fn(a.dir, b.dir), fn(a.start, b.start), fn(a.end, b.end);
    fn(a.lit, b.lit);
  }
  template <class A, class B, class Fn>
  static void zipOptional(A&, B&, Fn&&) {}
};

// The visible fraction of the light's disc for a closest approach r.
template <class F>
RM_HD inline F discVisible(const F& vis) {
  const F r = clamp(vis, F(-1.0f), F(1.0f));
  return F(0.25f) * (F(1.0f) + r) * (F(1.0f) + r) * (F(2.0f) - r);
}

// The next step of a shadow ray, relaxed, unless that would take it to its end: a relaxed step
// that overshoots a blocker is only found out by the sample after it, and past the end there is
// none; the plain step cannot pass one.
template <class F>
RM_HD inline F lastStepPlain(const ShadowState<F>& st, const F& plain) {
  const F relaxed = plain * st.omega;
  return select(st.t + relaxed >= st.tEnd, plain, relaxed);
}

// A blocker's closest approach r where the light has a reach: 1 - r (how far below lit it is)
// scaled by what is left of the way, 1 - t fade, so that a blocker shades less the further along
// it is and not at all at the end (a hard shadow's r = -1 then lets u^2 (3 - 2u) through).
template <class F>
RM_HD inline F shadowFaded(const Light& light, const ShadowState<F>& st, const F& r) {
  if (light.reach <= 0.0f) return r;
  return F(1.0f) - (F(1.0f) - r) * max(F(1.0f) - st.t * st.fade, F(0.0f));
}

template <class F>
RM_HD inline void shadowBegin(const CompiledScene& scene, const Light& light, ShadowState<F>& st,
                              const Vec3<F>& ro, const Vec3<F>& rd, F tStart, F tEnd,
                              MaskOf<F> active) {
  st.ro = ro;
  st.rd = rd;
  st.t = tStart;
  st.tEnd = tEnd;
  st.fade = F(0.0f);
  if (light.reach > 0.0f) {  // a way as long as reach times the point's distance from the camera
    const F way = max(length(ro - Vec3<F>::from(scene.camera.position)) * F(light.reach), F(1e-6f));
    st.tEnd = min(st.tEnd, way);
    st.fade = F(1.0f) / way;
  }
  // A ray that leaves the scene bound (grown by a soft shadow's reach, or a hard one's threshold,
  // half the march's) is unobstructed from there.
  float perT, absolute;
  marchReach(scene, perT, absolute);
  const bool soft = light.shadows == ShadowMode::Soft;
  clipToBound(scene.program, ro, rd, st.t, st.tEnd, active,
              soft ? light.softness : (perT > 0.0f ? 2.0f / perT : 0.0f), absolute * 0.5f);
  st.t = max(st.t, tStart);
  st.steps = F(0.0f);
  st.vis = F(1.0f);
  st.acc = F(1.0f);
  st.prevR = F(1e30f);
  st.inside = active & !active;
  st.depth = F(0.0f);
  st.prevD = F(0.0f);
  st.stepLen = F(0.0f);
  st.omega = F(initialOmega(scene));
  st.active = active;
}

template <class F>
RM_HD inline void shadowBegin(const CompiledScene& scene, const Light& light, ShadowState<F>& st,
                              const ShadowRay<F>& ray) {
  shadowBegin(scene, light, st, ray.origin, ray.dir, ray.start, ray.end, ray.lit);
}

template <class F>
RM_HD inline void shadowStep(const CompiledScene& scene, const Light& light, float pixelAngle,
                             ShadowState<F>& st, uint64_t& evals) {
  const RenderSettings& s = scene.settings;
  const F d = distanceAt(scene.program, fma(st.rd, st.t, st.ro));
  evals += static_cast<uint64_t>(countActive(st.active));
  st.steps = select(st.active, st.steps + F(1.0f), st.steps);
  const F eps = surfaceEpsilon(s, pixelAngle, st.t) * F(0.5f);
  // Relaxed steps as in marchStep: a failed one steps back and continues unrelaxed, and only
  // unrelaxed or confirmed samples may block or darken.
  const F ad = abs(d);
  const MaskOf<F> fail = (st.omega > F(1.0f)) & ((ad + st.prevD < st.stepLen) | (d < F(0.0f)));
  const MaskOf<F> ok = st.active & !fail;
  F step;
  if (light.shadows == ShadowMode::Soft) {
    // The closest approach between this sample and the previous one (Quilez 2018): the two
    // spheres of radius prevD and d, stepLen apart, meet in a circle at y before this sample, of
    // radius sqrt(d^2 - y^2). Only for an unrelaxed step outside the blocker.
    const F y = (st.stepLen * st.stepLen + d * d - st.prevD * st.prevD) /
                max(st.stepLen * F(2.0f), F(1e-30f));
    const MaskOf<F> lens = !st.inside & (st.stepLen > F(0.0f)) & (st.omega <= F(1.0f)) &
                           (d > F(0.0f)) & (y > F(0.0f)) & (y < d) & (st.t - y > F(0.0f));
    const F between = sqrt(max(d * d - y * y, F(0.0f))) / max(st.t - y, F(1e-30f));
    const F plain = F(light.softness) * d / st.t;
    // A blocker whose estimate never goes below 0 (the Mandelbox's |z| / |dr|, the KIFS' linear
    // estimates) has no inside the ray could see: r never fell below 0 and its shadow stayed half
    // lit. So a ray that comes down to the surface threshold (approaching, d falling below eps)
    // and does not go on into a signed inside counts the way it goes on from there as the depth
    // the estimate cannot give: r = -softness way / t, until it is clearly out again (r > 0.5).
    const MaskOf<F> touch =
        ok & (d >= F(0.0f)) & (d < eps) & !st.inside & (ad < st.prevD) & (st.depth <= F(0.0f));
    const MaskOf<F> clear = ok & ((d < F(0.0f)) | (plain > F(0.5f)));
    const F way = select(ok & (st.depth > F(0.0f)), st.depth + st.stepLen, st.depth);
    st.depth = select(touch, F(1e-30f), select(clear, F(0.0f), way));
    const F rWay = F(-light.softness) * st.depth / st.t;
    const MaskOf<F> deep = ok & (st.depth > F(0.0f));
    const F rOut = select(lens, min(F(light.softness) * between, plain), plain);
    const F r = shadowFaded(light, st, select(deep, min(rOut, rWay), rOut));
    // Each blocker the ray passes through hides its own share of the light: leaving one, its
    // share multiplies what is left, and the next one counts from where r falls again (the rise
    // just after the exit is the same blocker's).
    const MaskOf<F> exit = ok & st.inside & (d >= F(0.0f));
    st.acc = select(exit, st.acc * discVisible(st.vis), st.acc);
    st.vis = select(exit, F(1.0f), st.vis);
    const MaskOf<F> closer = ok & ((plain < st.prevR) | (d < F(0.0f)) | deep);
    st.vis = select(closer, min(st.vis, r), st.vis);
    st.prevR = select(ok, plain, st.prevR);
    st.inside = (ok & (d < F(0.0f))) | (!ok & st.inside);
    st.active = st.active & !(ok & ((st.vis <= F(-1.0f)) | (st.acc < F(1e-3f))));
    // Inside a blocker |d| is as safe a step as outside.
    step = select(fail, st.stepLen * (F(1.0f) - st.omega),
                  lastStepPlain(st, max(abs(d) * F(s.stepFactor), eps)));
  } else {
    const MaskOf<F> blocked = ok & (d < eps);
    st.vis = select(blocked, min(st.vis, shadowFaded(light, st, F(-1.0f))), st.vis);
    if (scene.program.features & kFeatureShadowEarlyExit) st.active = st.active & !blocked;
    step = select(fail, st.stepLen * (F(1.0f) - st.omega),
                  lastStepPlain(st, max(d * F(s.stepFactor), eps)));
  }
  st.omega = select(fail, F(1.0f), st.omega);
  st.prevD = select(st.active, ad, st.prevD);
  st.stepLen = select(st.active, step, st.stepLen);
  st.t = select(st.active, st.t + step, st.t);
  st.active = st.active & (st.t < st.tEnd) & (st.steps < F(static_cast<float>(s.maxSteps)));
}

// The light's visibility once a shadow ray has finished.
template <class F>
RM_HD inline F shadowVisibility(const ShadowState<F>& st) {
  return st.acc * discVisible(st.vis);
}

template <class F>
RM_HD inline F shadowRay(const CompiledScene& scene, const Vec3<F>& p, const Vec3<F>& l, F tStart,
                         F tMax, const Light& light, MaskOf<F> active, float pixelAngle,
                         uint64_t& evals) {
  ShadowState<F> st;
  shadowBegin(scene, light, st, p, l, tStart, tMax, active);
  while (any(st.active)) shadowStep(scene, light, pixelAngle, st, evals);
  return shadowVisibility(st);
}

template <class F>
RM_HD inline F shadowRay(const CompiledScene& scene, const ShadowRay<F>& ray, const Light& light,
                         float pixelAngle, uint64_t& evals) {
  return shadowRay(scene, ray.origin, ray.dir, ray.start, ray.end, light, ray.lit, pixelAngle,
                   evals);
}

// Ambient occlusion by probing the field along the normal (Inigo Quilez's five-tap estimate).
template <class F>
RM_HD inline F ambientOcclusion(const CompiledScene& scene, const Vec3<F>& p, const Vec3<F>& n,
                                MaskOf<F> active, uint64_t& evals) {
  const Environment& e = scene.env;
  F occ(0.0f);
  float weight = 1.0f, weightSum = 0.0f;
  const int samples = e.aoSamples;
  for (int i = 1; i <= samples; ++i) {
    const float h = e.aoDistance * static_cast<float>(i) / static_cast<float>(samples);
    const F d = distanceAt(scene.program, p + n * F(h));
    evals += static_cast<uint64_t>(countActive(active));
    // Fraction of the probe distance the surface encroaches on, weighted toward near probes.
    occ = occ + clamp((F(h) - d) * F(1.0f / h), F(0.0f), F(1.0f)) * F(weight);
    weightSum += weight;
    weight *= 0.7f;
  }
  return clamp(F(1.0f) - occ * F(e.aoStrength / weightSum), F(0.0f), F(1.0f));
}

}  // namespace rm
