// The per-sample pipeline, written once as stages for every lane type:
//   1. primaryRay      the camera ray of one sample of one pixel: samplePosition (the pixel's
//                      random stream), then cameraRay (camera.h); primaryPath makes it the first
//                      ray of the sample's path (PathRay);
//   2. blockStart      the cone pre-pass: where the primary rays of a 4x4 pixel block may start;
//   3. beginSegment    a path ray's march state, then marchStep until it stops (march.h);
//   4. shadeSurface    normal, material and ambient occlusion at a hit, and at the last bounce the
//                      sky in its reflection (surfaceAt, skyReflection; shade.h);
//   5. shadeLights     each light in order: its contribution (lightSample), the visibility its
//                      shadow ray finds (shadowRayOf; shadowBegin, shadowStep, shadowVisibility in
//                      march.h), added by addLight (shade.h);
//   6. primaryResult   the primary segment's colour (segmentColor: the shaded surface or the sky,
//                      through the fog, with the glow it picked up), auxiliary values and passes;
//      nextBounce      which hits reflect, with what weight, from where, in which direction;
//      bounceColor,    a reflected segment's colour, weighted and limited, into the sample's
//      addBounce       colour and reflection pass; stages 3-6 again, up to render.bounces;
//   7. addSample       the sample into its film pixel (film_pixel.h).
// traceSample() composes stages 3-6 for one sample on one lane type; renderPixel() (pixel.h) runs
// them all for one pixel, as a CUDA thread and the CPU scalar renderer do; the CPU packet tracer
// schedules the same stage functions over lane groups whose finished lanes are refilled. No
// renderer has arithmetic of its own, so all of them compute the same image and passes.
#pragma once

#include "core/random.h"
#include "render/camera.h"
#include "render/shade.h"

namespace rm {

// Stage 1. One sample sits at the pixel centre; more are spread by the pixel filter about it
// (anti-aliasing), and over the lens. The samples (an Owen-scrambled Sobol pattern, or white
// noise with `render.sampler: random`) are keyed by (seed, pixel, sample), so the ray does not
// depend on which renderer, thread or order produces it. The position (scalar, integer hashing) and
// the camera ray (any lane type) are separate so that packet renderers make the rays lane-wide.
struct SamplePosition {
  float x, y;     // on the image plane, in pixels
  float lu, lv;   // on the lens, in [0, 1)^2
  float shutter;  // the time in the shutter interval, [0, 1) (0 without motion blur)
};

RM_HD inline SamplePosition samplePosition(const CompiledScene& scene, int px, int py, int si) {
  const RenderSettings& s = scene.settings;
  const uint32_t pixelIndex =
      static_cast<uint32_t>(py) * static_cast<uint32_t>(s.width) + static_cast<uint32_t>(px);
  const uint32_t sample = static_cast<uint32_t>(si);
  float jx = 0.5f, jy = 0.5f, lu, lv, shutter = 0.0f;
  if (s.sampler == Sampler::Sobol) {
    // Three 2D patterns of the pixel (core/sampling.h): position, lens, shutter.
    const uint32_t key = hash32(hash32(s.seed) ^ pixelIndex);
    if (s.spp > 1) sampling::sobol2(key, 0, sample, jx, jy);
    // The lens pattern only where there is a lens (the patterns are independent of each other).
    if (scene.camera.aperture > 0.0f)
      sampling::sobol2(key, 1, sample, lu, lv);
    else
      lu = lv = 0.0f;
    if (scene.motionBlur) {
      float unused;
      sampling::sobol2(key, 2, sample, shutter, unused);
    }
  } else {
    SampleStream rng(s.seed, pixelIndex, sample);
    if (s.spp > 1) jx = rng.next(), jy = rng.next();
    lu = rng.next(), lv = rng.next();
    // Drawn after the others, so that images without motion blur keep their samples.
    if (scene.motionBlur) shutter = rng.next();
  }
  // The filter's offset from the pixel centre (one sample: the centre itself).
  float x = 0.5f, y = 0.5f;
  if (s.spp > 1) {
    x += sampling::filterOffset(s.filter, jx, s.filterRadius);
    y += sampling::filterOffset(s.filter, jy, s.filterRadius);
  }
  return {static_cast<float>(px) + x, static_cast<float>(py) + y, lu, lv, shutter};
}

RM_HD inline Ray primaryRay(const CompiledScene& scene, int px, int py, int si) {
  const SamplePosition p = samplePosition(scene, px, py, si);
  return cameraRay<float>(scene, p.x, p.y, p.lu, p.lv, p.shutter);
}

// Stage 2. Cone pre-pass over image-aligned 4x4 pixel blocks: the cone from the camera through a
// block's centre, wide enough to hold the whole block, is empty up to the returned distance, so
// the block's primary rays may start there; -1: the cone is empty, every ray of the block misses.
// 0 when the pre-pass is off, the camera has a lens or moves during the shutter (its rays do not
// share an origin), or with glow (which counts every step of every ray: skipped steps would show
// as blocks).
constexpr int kConeBlock = 4;

RM_HD inline bool conePrepassOn(const CompiledScene& scene) {
  return (scene.program.features & kFeatureConePrepass) && scene.camera.aperture <= 0.0f &&
         !scene.motionBlur && !(scene.env.glowIntensity > 0.0f);
}

// Axis of the cone of the block whose top-left pixel is (bx, by).
RM_HD inline Vec3f coneAxis(const CompiledScene& scene, int bx, int by) {
  const int w = scene.settings.width - bx < kConeBlock ? scene.settings.width - bx : kConeBlock;
  const int h = scene.settings.height - by < kConeBlock ? scene.settings.height - by : kConeBlock;
  return cameraRay<float>(scene, static_cast<float>(bx) + 0.5f * static_cast<float>(w),
                          static_cast<float>(by) + 0.5f * static_cast<float>(h), 0.5f, 0.5f)
      .direction;
}

// Half diagonal of a block, 2 sqrt 2 pixels, with a margin for the wider angle of corner pixels,
// and the pixel filter's reach beyond a pixel's edge (its samples land up to filterRadius from
// the pixel's centre).
RM_HD inline float coneSlope(const CompiledScene& scene) {
  const float reach =
      scene.settings.spp > 1 ? fmaxf(scene.settings.filterRadius - 0.5f, 0.0f) : 0.0f;
  return (2.9f + 1.4143f * reach) * pixelAngle(scene);
}

// The pre-pass for one block per lane (cone axes from coneAxis); steps: the loop's iterations.
template <class F>
RM_HD inline F coneStart(const CompiledScene& scene, const Vec3<F>& axis, uint64_t& evals,
                         int& steps) {
  MaskOf<F> empty;
  const F t = coneMarch(scene, Vec3<F>::from(scene.camera.position), axis, coneSlope(scene), empty,
                        evals, steps);
  return select(empty, F(-1.0f), t * F(0.999f));
}

// The start distance of the primary rays of the block holding pixel (px, py).
RM_HD inline float blockStart(const CompiledScene& scene, int px, int py, uint64_t& evals) {
  if (!conePrepassOn(scene)) return 0.0f;
  int steps = 0;
  const int bx = px / kConeBlock * kConeBlock, by = py / kConeBlock * kConeBlock;
  return coneStart<float>(scene, coneAxis(scene, bx, by), evals, steps);
}

// The image-aligned blocks a rectangle [x0, x1) x [y0, y1) overlaps, for renderers that compute
// each block's start once.
struct ConeBlocks {
  int bx0, by0, nbx, nby;  // first block's indices, blocks across and down
  RM_HD ConeBlocks(int x0, int y0, int x1, int y1)
      : bx0(x0 / kConeBlock),
        by0(y0 / kConeBlock),
        nbx((x1 - 1) / kConeBlock - x0 / kConeBlock + 1),
        nby((y1 - 1) / kConeBlock - y0 / kConeBlock + 1) {}
  RM_HD int count() const { return nbx * nby; }
  RM_HD int of(int x, int y) const { return (y / kConeBlock - by0) * nbx + (x / kConeBlock - bx0); }
  RM_HD int pixelX(int b) const { return (bx0 + b % nbx) * kConeBlock; }
  RM_HD int pixelY(int b) const { return (by0 + b / nbx) * kConeBlock; }
};

// Stage 3. start: the block's pre-pass distance; negative: the ray is known to miss.
template <class F>
RM_HD inline void beginPrimary(const CompiledScene& scene, MarchState<F>& st, const Vec3<F>& ro,
                               const Vec3<F>& rd, F start) {
  marchBegin(scene, st, ro, rd, start >= F(0.0f), max(start, F(0.0f)));
}

// With render.passes: a sample's colour split into the light passes a compositor adds back up
// (beauty = diffuse + specular + ambient + reflection + emission + background + fog, up to
// rounding), with the light shadows took away and the primary hit's values.
template <class F>
struct SamplePasses {
  Vec3<F> diffuse, specular;  // the lights' direct light, diffuse and specular parts
  Vec3<F> ambient;            // ambient light, as occluded
  Vec3<F> reflection;         // what the reflections bring (the reflected rays, the sky)
  Vec3<F> emission;           // glow
  Vec3<F> background;         // the sky, where the primary ray escapes
  Vec3<F> fog;                // the fog's own light
  Vec3<F> shadow;             // direct light that shadows took away (not in the sum)
  Vec3<F> position;           // the primary hit's world position (0 on the sky)
  F ao;                       // the ambient occlusion factor (1: open, and on the sky)
  F material;                 // the material's index (0: the default one; -1: the sky)
  F trap;                     // the fractal's orbit trap at the hit (0: the sky, or no trap)

  // The members, for code that keeps samples by lane (as MarchState's zip lists).
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.diffuse, b.diffuse), fn(a.specular, b.specular), fn(a.ambient, b.ambient);
    fn(a.reflection, b.reflection), fn(a.emission, b.emission), fn(a.background, b.background);
    fn(a.fog, b.fog), fn(a.shadow, b.shadow), fn(a.position, b.position), fn(a.ao, b.ao);
    fn(a.material, b.material), fn(a.trap, b.trap);
  }
};

// What a finished sample contributes to its pixel.
template <class F>
struct SampleResult {
  Vec3<F> color;  // linear radiance
  Vec3<F> normal;
  F depth;  // distance along the ray to the hit; +inf when the ray escapes
  F steps;
  F iterations;
  MaskOf<F> hit;
  SamplePasses<F> passes;  // set with render.passes only

  // The members, for code that keeps samples by lane: those set always, and the passes.
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.color, b.color), fn(a.normal, b.normal), fn(a.depth, b.depth), fn(a.steps, b.steps);
    fn(a.iterations, b.iterations), fn(a.hit, b.hit);
  }
  template <class A, class B, class Fn>
  static void zipOptional(A& a, B& b, Fn&& fn) {
    SamplePasses<F>::zip(a.passes, b.passes, fn);
  }
};

// What the segment [t0, t] of a ray brings besides its surface or sky: the fraction of that the
// fog takes away (fog), the fog's colour it puts in its place, and the glow.
template <class F>
struct SegmentLight {
  F fog;
  Vec3<F> fogColor;
  Vec3<F> glow;
};

template <class F>
RM_HD inline SegmentLight<F> segmentLight(const CompiledScene& scene, const Vec3<F>& ro,
                                          const Vec3<F>& rd, F t0, MaskOf<F> hit, F t, F glow,
                                          F closest) {
  const Environment& e = scene.env;
  SegmentLight<F> out;
  out.fog = F(0.0f);
  out.fogColor = Vec3<F>(F(0.0f));
  out.glow = Vec3<F>(F(0.0f));
  if (e.fogDensity > 0.0f) {
    const F end = e.fogFalloff > 0.0f ? select(hit, t, F(scene.settings.maxDistance)) : t;
    F k = fogAmount(e, ro, rd, t0, end);
    if (!(e.fogFalloff > 0.0f)) k = select(hit, k, F(0.0f));
    out.fog = k;
    out.fogColor = fogColor(e, rd);
  }
  if (e.glowIntensity > 0.0f) {
    const F amount = glow * F(e.glowIntensity / e.glowSteps);
    const F near = exp(-closest * F(1.0f / e.glowRadius));
    out.glow = mix(Vec3<F>::from(e.glowColor), Vec3<F>::from(e.glowCore), near) * amount;
  }
  return out;
}

// Stage 6. What the segment [t0, t] of a ray (ro, rd) that stopped there brings to the camera:
// the shaded surface (`surface`, read in the hit lanes) or the sky, through the fog, and the glow
// it picked up on its way (glow, closest: from its march state). Uniform fog leaves the sky as
// it is (the sky is the fog's far end); height fog covers it up to max_distance.
template <class F>
RM_HD inline Vec3<F> segmentColor(const CompiledScene& scene, const Vec3<F>& ro, const Vec3<F>& rd,
                                  F t0, MaskOf<F> hit, F t, F glow, F closest,
                                  const Vec3<F>& surface) {
  const Environment& e = scene.env;
  const SegmentLight<F> s = segmentLight(scene, ro, rd, t0, hit, t, glow, closest);
  Vec3<F> c = select(hit, surface, skyColor(e, rd));
  if (e.fogDensity > 0.0f) c = mix(c, s.fogColor, s.fog);
  if (e.glowIntensity > 0.0f) c = c + s.glow;
  return c;
}

// The passes of a primary ray's segment (as segmentColor composes it): the surface's split
// (sp, in the hit lanes) or the sky, each through the fog, the fog's light and the glow.
template <class F>
RM_HD inline void primaryPasses(const CompiledScene& scene, const Vec3<F>& ro, const Vec3<F>& rd,
                                MaskOf<F> hit, F t, F glow, F closest, const SurfacePoint<F>& sp,
                                SamplePasses<F>& out) {
  const SegmentLight<F> s = segmentLight(scene, ro, rd, F(0.0f), hit, t, glow, closest);
  const F keep = F(1.0f) - s.fog;
  const Vec3<F> zero(F(0.0f));
  out.diffuse = select(hit, sp.diffuse * keep, zero);
  out.specular = select(hit, sp.specular * keep, zero);
  out.ambient = select(hit, sp.ambientLight * keep, zero);
  out.reflection = select(hit, sp.skyLight * keep, zero);
  out.shadow = select(hit, sp.shadow * keep, zero);
  out.background = select(hit, zero, skyColor(scene.env, rd) * keep);
  out.fog = s.fogColor * s.fog;
  out.emission = s.glow;
  out.position = select(hit, hitPoint(ro, rd, t), zero);
  out.ao = select(hit, sp.ao, F(1.0f));
  out.material = select(hit, sp.materialIndex, F(-1.0f));
  out.trap = select(hit & (sp.trap < F(1e29f)), sp.trap, F(0.0f));
}

// The random numbers of a sample's reflection at bounce b (0: off the primary ray's hit), for
// glossy reflections: keyed by (seed, pixel, sample) like samplePosition's. Where nothing reflects
// nothing reads them: the centre of the square.
RM_HD inline void bounceJitter(const CompiledScene& scene, int px, int py, int si, int bounce,
                               float& u, float& v) {
  const RenderSettings& s = scene.settings;
  if (!scene.reflective) {
    u = v = 0.5f;
    return;
  }
  const uint32_t pixelIndex =
      static_cast<uint32_t>(py) * static_cast<uint32_t>(s.width) + static_cast<uint32_t>(px);
  if (s.sampler == Sampler::Sobol) {
    sampling::sobol2(hash32(hash32(s.seed) ^ pixelIndex), 3u + static_cast<uint32_t>(bounce),
                     static_cast<uint32_t>(si), u, v);
  } else {
    SampleStream rng(hash32(s.seed ^ (0x51ed27u * static_cast<uint32_t>(bounce + 1))), pixelIndex,
                     static_cast<uint32_t>(si));
    u = rng.next(), v = rng.next();
  }
}

// A reflection's contribution, its brightest component limited to render.clamp_indirect (hue
// kept): glossy reflections of small bright highlights are rare samples of great weight
// ("fireflies") that would take thousands of samples to average out. A quality trade-off, off
// with 0.
template <class F>
RM_HD inline Vec3<F> clampIndirect(const RenderSettings& s, const Vec3<F>& c) {
  if (!(s.clampIndirect > 0.0f)) return c;
  const F m = maxComponent(c);
  return select(m > F(s.clampIndirect), c * (F(s.clampIndirect) / max(m, F(1e-30f))), c);
}

// A reflection whose weight is below this is not followed.
constexpr float kMinReflection = 1e-3f;

// Where a reflected ray from a surface point starts: on the line through the point, as far back
// as the path that led there (`travelled`), so that its surface threshold and its length count
// the whole path from the camera, as the primary ray's do.
template <class F>
RM_HD inline Vec3<F> bounceOrigin(const Vec3<F>& reflectOrigin, const Vec3<F>& reflectDir,
                                  F travelled) {
  return reflectOrigin - reflectDir * travelled;
}

// One ray of a sample's path: the primary ray, or the reflection of the ray before it off its hit.
template <class F>
struct PathRay {
  Vec3<F> origin, dir;
  F start;         // where its march starts (negative: known to miss, or not followed)
  F t0;            // where its segment starts (the fog between its two ends)
  Vec3<F> weight;  // of its segment's colour in the sample's
  MaskOf<F> go;    // the lanes that follow it

  // The members, for code that keeps rays by lane (as MarchState's zip lists).
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.origin, b.origin), fn(a.dir, b.dir), fn(a.start, b.start), fn(a.t0, b.t0);
    fn(a.weight, b.weight), fn(a.go, b.go);
  }
  template <class A, class B, class Fn>
  static void zipOptional(A&, B&, Fn&&) {}
};

// The primary ray (ro, rd) of stage 1; start: its block's pre-pass distance (stage 2).
template <class F>
RM_HD inline PathRay<F> primaryPath(const Vec3<F>& ro, const Vec3<F>& rd, F start) {
  PathRay<F> r;
  r.origin = ro, r.dir = rd;
  r.start = start, r.t0 = F(0.0f);
  r.weight = Vec3<F>(F(1.0f));
  r.go = F(0.0f) == F(0.0f);
  return r;
}

// Stage 3's march state for a ray of the path.
template <class F>
RM_HD inline void beginSegment(const CompiledScene& scene, MarchState<F>& m, const PathRay<F>& r) {
  beginPrimary(scene, m, r.origin, r.dir, r.start);
}

// Whether a path goes on to bounce b (1: the primary hit's reflection).
RM_HD inline bool followsBounce(const CompiledScene& scene, int bounce) {
  return scene.reflective && bounce <= scene.settings.bounces;
}

// The next bounce of a path whose ray `ray` stopped as m says, at the surface sp: the lanes that
// hit a surface whose reflection still weighs enough reflect, with the weights on the way, from
// bounceOrigin; the others are not followed.
template <class F>
RM_HD inline PathRay<F> nextBounce(const PathRay<F>& ray, const MarchState<F>& m,
                                   const SurfacePoint<F>& sp) {
  PathRay<F> r;
  r.weight = select(m.hit, ray.weight * sp.reflectWeight, Vec3<F>(F(0.0f)));
  r.go = maxComponent(r.weight) > F(kMinReflection);
  r.dir = sp.reflectDir;
  r.origin = bounceOrigin(sp.reflectOrigin, sp.reflectDir, m.t);
  r.t0 = m.t + sp.reflectStart;
  r.start = select(r.go, r.t0, F(-1.0f));
  return r;
}

// Stage 6 for the primary ray: what the sample has once its primary segment is shaded (sp, read
// in the hit lanes of its march m): the segment's colour (segmentColor), the auxiliary values and,
// with render.passes, the colour's split.
template <class F>
RM_HD inline SampleResult<F> primaryResult(const CompiledScene& scene, const PathRay<F>& ray,
                                           const MarchState<F>& m, const SurfacePoint<F>& sp) {
  SampleResult<F> out;
  out.hit = m.hit;
  out.steps = m.steps;
  out.depth = select(m.hit, m.t, F(INFINITY));
  out.normal = select(m.hit, sp.normal, Vec3<F>(F(0.0f)));
  out.iterations = select(m.hit, sp.iterations, F(0.0f));
  out.color =
      segmentColor(scene, ray.origin, ray.dir, ray.t0, m.hit, m.t, m.glow, m.closest, sp.color);
  if (scene.settings.passes)
    primaryPasses(scene, ray.origin, ray.dir, m.hit, m.t, m.glow, m.closest, sp, out.passes);
  return out;
}

// Stage 6 for a reflected ray: its segment's colour as the sample receives it, weighted and
// limited (clampIndirect) ...
template <class F>
RM_HD inline Vec3<F> bounceColor(const CompiledScene& scene, const PathRay<F>& ray,
                                 const MarchState<F>& m, const SurfacePoint<F>& sp) {
  const Vec3<F> c =
      segmentColor(scene, ray.origin, ray.dir, ray.t0, m.hit, m.t, m.glow, m.closest, sp.color);
  return clampIndirect(scene.settings, ray.weight * c);
}

// ... and added to the sample's colour and its reflection pass, in the lanes that follow the ray.
template <class F>
RM_HD inline void addBounce(const CompiledScene& scene, SampleResult<F>& out, MaskOf<F> go,
                            const Vec3<F>& reflected) {
  out.color = select(go, out.color + reflected, out.color);
  if (scene.settings.passes)
    out.passes.reflection = select(go, out.passes.reflection + reflected, out.passes.reflection);
}

// Stages 3-5 for one ray of the path on one lane type: its march (m) and its shaded surface (sp;
// emptySurfacePoint where no lane hit).
template <class F, class Jitter>
RM_HD inline void traceSegment(const CompiledScene& scene, const PathRay<F>& ray, int bounce,
                               float pixelAngle, Jitter& jitter, RayCounters& counters,
                               uint64_t& evals, MarchState<F>& m, SurfacePoint<F>& sp) {
  beginSegment(scene, m, ray);
  while (any(m.active)) marchStep(scene, pixelAngle, m, evals);
  sp = emptySurfacePoint<F>();
  if (none(m.hit)) return;
  refineHit(scene, pixelAngle, ray.origin, ray.dir, m, evals);
  F u, v;
  jitter(bounce, u, v);
  sp = shadeHit(scene, hitPoint(ray.origin, ray.dir, m.t), ray.dir, m.eps, m.hit, u, v, bounce,
                pixelAngle, counters);
}

// Stages 3-6 for one sample per lane whose primary ray is (ro, rd), with its reflections up to
// render.bounces; jitter(bounce, u, v) gives the lanes' bounceJitter. The packet tracer schedules
// the same stages (beginSegment, shadeSurface, shadeLights, primaryResult, nextBounce,
// bounceColor, addBounce) over its lane groups.
template <class F, class Jitter>
RM_HD inline SampleResult<F> traceSample(const CompiledScene& scene, const Vec3<F>& ro,
                                         const Vec3<F>& rd, F start, float pixelAngle,
                                         Jitter&& jitter, RayCounters& counters) {
  PathRay<F> ray = primaryPath(ro, rd, start);
  counters.primaryRays += static_cast<uint64_t>(countActive(ray.go));
  MarchState<F> m;
  SurfacePoint<F> sp;
  traceSegment(scene, ray, 0, pixelAngle, jitter, counters, counters.primaryEvals, m, sp);
  SampleResult<F> out = primaryResult(scene, ray, m, sp);
  for (int b = 1; followsBounce(scene, b); ++b) {
    ray = nextBounce(ray, m, sp);
    if (none(ray.go)) break;
    counters.bounceRays += static_cast<uint64_t>(countActive(ray.go));
    traceSegment(scene, ray, b, pixelAngle, jitter, counters, counters.bounceEvals, m, sp);
    addBounce(scene, out, ray.go, bounceColor(scene, ray, m, sp));
  }
  return out;
}

}  // namespace rm
