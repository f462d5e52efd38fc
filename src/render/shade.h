// Shading of a hit point and of escaping rays: material colour (solid, or a gradient or palette by
// orbit trap, iteration count or position: palette.h), Blinn-Phong lights with shadows, ambient
// light with occlusion, sky gradient and fog.
#pragma once

#include "render/environment.h"
#include "render/march.h"
#include "render/palette.h"

namespace rm {

// The sky along rd: the environment map where there is one, else the gradient.
template <class F>
RM_HD inline Vec3<F> skyColor(const Environment& e, const Vec3<F>& rd) {
  if (e.mapTexels) return mapRadiance(e, rd);
  const F up = clamp(rd.z, F(0.0f), F(1.0f));
  const F down = clamp(-rd.z * F(4.0f), F(0.0f), F(1.0f));
  const Vec3<F> horizon = Vec3<F>::from(e.horizon);
  return select(rd.z >= F(0.0f), mix(horizon, Vec3<F>::from(e.zenith), up),
                mix(horizon, Vec3<F>::from(e.ground), down));
}

// Material lookup per lane: materials are few, so loop over them and select.
template <class F>
struct LaneMaterial {
  Vec3<F> color;
  F specular, shininess;  // phong
  F metallic, roughness;  // pbr
  F reflection;           // phong
  MaskOf<F> pbr;          // lanes whose material is physically based (any(pbr): some lane is)

  // The members, for code that keeps states by lane (as MarchState's zip lists).
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.color, b.color), fn(a.specular, b.specular), fn(a.shininess, b.shininess);
    fn(a.metallic, b.metallic), fn(a.roughness, b.roughness), fn(a.reflection, b.reflection);
    fn(a.pbr, b.pbr);
  }
};

template <class F>
RM_HD inline LaneMaterial<F> materialAt(const Program& prog, F index, const SurfaceInfo<F>& info,
                                        const Vec3<F>& p) {
  LaneMaterial<F> out;
  out.color = Vec3<F>(F(0.0f));
  out.specular = F(0.0f);
  out.shininess = F(1.0f);
  out.metallic = F(0.0f);
  out.roughness = F(1.0f);
  out.reflection = F(0.0f);
  out.pbr = F(0.0f) != F(0.0f);
  for (int m = 0; m < prog.numMaterials; ++m) {
    const MaskOf<F> is = index == F(static_cast<float>(m));
    if (none(is)) continue;
    const Material& mt = prog.materials[m];
    const Vec3<F> c =
        mt.coloring == Coloring::Solid ? Vec3<F>::load(mt.color) : coloredColor(prog, mt, info, p);
    out.color = select(is, c, out.color);
    out.specular = select(is, F(mt.specular), out.specular);
    out.shininess = select(is, F(mt.shininess), out.shininess);
    out.metallic = select(is, F(mt.metallic), out.metallic);
    out.roughness = select(is, F(mt.roughness), out.roughness);
    out.reflection = select(is, F(mt.reflection), out.reflection);
    if (mt.model == ShadingModel::Pbr) out.pbr = out.pbr | is;
  }
  return out;
}

// Schlick's approximation of the Fresnel reflectance.
template <class F>
RM_HD inline Vec3<F> fresnelSchlick(const Vec3<F>& f0, F cosTheta) {
  const F m = F(1.0f) - clamp(cosTheta, F(0.0f), F(1.0f));
  const F m5 = m * m * m * m * m;
  return f0 + (Vec3<F>(F(1.0f)) - f0) * m5;
}

// The reflectance a rough surface integrates over its whole specular lobe, seen at n.v: Karis'
// analytic fit of the split-sum environment BRDF ("Physically Based Shading on Mobile", 2014).
template <class F>
RM_HD inline Vec3<F> environmentBrdf(const Vec3<F>& f0, F roughness, F nv) {
  const F rx = roughness * F(-1.0f) + F(1.0f), ry = roughness * F(-0.0275f) + F(0.0425f);
  const F rz = roughness * F(-0.572f) + F(1.04f), rw = roughness * F(0.022f) + F(-0.04f);
  const F a004 = min(rx * rx, exp(nv * F(-6.43245f))) * rx + ry;
  const F a = a004 * F(-1.04f) + rz, b = a004 * F(1.04f) + rw;
  return f0 * a + Vec3<F>(b);
}

// Specular colour at normal incidence: 4 % for dielectrics, the colour itself for metals.
template <class F>
RM_HD inline Vec3<F> baseReflectance(const LaneMaterial<F>& m) {
  return mix(Vec3<F>(F(0.04f)), m.color, m.metallic);
}

// What shading needs of a hit point: its normal, material, ambient term, where secondary rays
// start, and its reflection.
template <class F>
struct SurfacePoint {
  Vec3<F> normal;
  Vec3<F> origin;  // secondary rays start here, off the surface
  F rayStart;      // and this far along them
  LaneMaterial<F> material;
  Vec3<F> color;  // ambient (and occluded) light so far; lights add to it
  F iterations;
  F ao;                   // the ambient occlusion factor (1: open)
  Vec3<F> reflectWeight;  // how much of the light arriving along reflectDir the surface reflects
  Vec3<F> reflectDir;
  Vec3<F> reflectOrigin;  // the reflected ray's line passes here, on the surface
  F reflectStart;         // and it starts this far along it, clear of the surface
  Vec3<F> skyDir;         // where a last bounce looks up the sky: the lobe's dominant direction
  F materialIndex;        // into Program::materials
  F trap;                 // the fractal's orbit trap at the hit (1e30: none)
  // With render.passes, shadeHit's colour split by light (it sums to `color`): the ambient light,
  // the last bounce's sky reflection, the lights' diffuse and specular parts, and the light the
  // shadows took away (not part of `color`).
  Vec3<F> ambientLight, skyLight, diffuse, specular, shadow;

  // The members, for code that keeps surface points by lane (the packet tracer): those kept
  // always, and the passes' (kept only with render.passes).
  template <class A, class B, class Fn>
  static void zip(A& a, B& b, Fn&& fn) {
    fn(a.normal, b.normal), fn(a.origin, b.origin), fn(a.rayStart, b.rayStart);
    LaneMaterial<F>::zip(a.material, b.material, fn);
    fn(a.color, b.color), fn(a.iterations, b.iterations), fn(a.ao, b.ao);
    fn(a.reflectWeight, b.reflectWeight), fn(a.reflectDir, b.reflectDir);
    fn(a.reflectOrigin, b.reflectOrigin), fn(a.reflectStart, b.reflectStart);
    fn(a.skyDir, b.skyDir), fn(a.materialIndex, b.materialIndex), fn(a.trap, b.trap);
  }
  template <class A, class B, class Fn>
  static void zipOptional(A& a, B& b, Fn&& fn) {
    fn(a.ambientLight, b.ambientLight), fn(a.skyLight, b.skyLight), fn(a.diffuse, b.diffuse);
    fn(a.specular, b.specular), fn(a.shadow, b.shadow);
  }
};

// A surface point of no surface (lanes that hit nothing read it through selects).
template <class F>
RM_HD inline SurfacePoint<F> emptySurfacePoint() {
  SurfacePoint<F> sp;
  const Vec3<F> zero(F(0.0f));
  sp.normal = sp.origin = sp.color = sp.reflectWeight = sp.reflectDir = sp.reflectOrigin = zero;
  sp.skyDir = sp.ambientLight = sp.skyLight = sp.diffuse = sp.specular = sp.shadow = zero;
  sp.rayStart = sp.iterations = sp.reflectStart = sp.materialIndex = F(0.0f);
  sp.ao = F(1.0f);
  sp.trap = F(1e30f);
  sp.material.color = zero;
  sp.material.specular = sp.material.metallic = sp.material.reflection = F(0.0f);
  sp.material.shininess = sp.material.roughness = F(1.0f);
  sp.material.pbr = F(0.0f) != F(0.0f);
  return sp;
}

// Where a ray (ro, rd) stopped, t along it: stage 4's point.
template <class F>
RM_HD inline Vec3<F> hitPoint(const Vec3<F>& ro, const Vec3<F>& rd, F t) {
  return fma(rd, t, ro);
}

// The mirror direction of rd about the unit normal n.
template <class F>
RM_HD inline Vec3<F> mirrorDirection(const Vec3<F>& rd, const Vec3<F>& n) {
  return rd - n * (F(2.0f) * dot(rd, n));
}

// An orthonormal frame (t1, t2, n) about the unit vector n (Duff et al., "Building an Orthonormal
// Basis, Revisited", 2017).
template <class F>
RM_HD inline void orthonormalBasis(const Vec3<F>& n, Vec3<F>& t1, Vec3<F>& t2) {
  const F sign = select(n.z >= F(0.0f), F(1.0f), F(-1.0f));
  const F a = F(-1.0f) / (sign + n.z);
  const F b = n.x * n.y * a;
  t1 = Vec3<F>(F(1.0f) + sign * n.x * n.x * a, sign * b, -sign * n.x);
  t2 = Vec3<F>(b, sign + n.y * n.y * a, -n.y);
}

// A direction about the unit normal n, cosine-distributed over its hemisphere, from (u, v) in
// [0, 1)^2 (Malley's method).
template <class F>
RM_HD inline Vec3<F> cosineDirection(const Vec3<F>& n, F u, F v) {
  Vec3<F> t1, t2;
  orthonormalBasis(n, t1, t2);
  const F r = sqrt(u), phi = v * F(6.28318531f);
  const F z = sqrt(max(F(1.0f) - u, F(0.0f)));
  return normalize(t1 * (r * cos(phi)) + t2 * (r * sin(phi)) + n * z);
}

// The luminance of a linear Rec. 709 colour.
template <class F>
RM_HD inline F luminance(const Vec3<F>& c) {
  return c.x * F(0.2126f) + c.y * F(0.7152f) + c.z * F(0.0722f);
}

// A reflection's direction: the mirror direction of rd, or for a rough pbr material the mirror
// direction about a microfacet normal drawn from the GGX distribution by (u, v) in [0, 1)^2.
template <class F>
RM_HD inline Vec3<F> reflectionDirection(const Vec3<F>& rd, const Vec3<F>& n, F alpha, F u, F v) {
  const Vec3<F> mirror = mirrorDirection(rd, n);
  const F cosT = sqrt((F(1.0f) - v) / max(F(1.0f) + (alpha * alpha - F(1.0f)) * v, F(1e-12f)));
  const F sinT = sqrt(max(F(1.0f) - cosT * cosT, F(0.0f)));
  const F phi = u * F(6.28318531f);
  Vec3<F> t1, t2;
  orthonormalBasis(n, t1, t2);
  const Vec3<F> h = t1 * (sinT * cos(phi)) + t2 * (sinT * sin(phi)) + n * cosT;
  const Vec3<F> glossy = rd - h * (F(2.0f) * dot(rd, h));
  return select(dot(glossy, n) > F(1e-4f), glossy, mirror);
}

// Stage 4. (u, v): the sample's random numbers for a glossy reflection (bounceJitter, sample.h).
template <class F>
RM_HD inline SurfacePoint<F> surfaceAt(const CompiledScene& scene, const Vec3<F>& p,
                                       const Vec3<F>& rd, F eps, MaskOf<F> hit, F u, F v,
                                       RayCounters& counters) {
  SurfacePoint<F> sp;
  const SdfSample<F> sample = evaluate<true>(scene.program, p);
  // The hit lies on the level d = eps / 2 (refineHit): a stencil of h = eps / 8 keeps every sample
  // outside the surface, and at that scale the tetrahedral and the central differences agree
  // (they differ in terms of order h^2; at h = eps they moved 3-30 % of a fractal's pixels).
  sp.normal =
      surfaceNormal(scene.program, p, max(eps * F(0.125f), F(scene.settings.normalEpsilon)));
  counters.normalEvals +=
      static_cast<uint64_t>((1 + normalEvaluations(scene.program)) * countActive(hit));
  sp.material = materialAt(scene.program, sample.material, sample.info, p);
  sp.materialIndex = sample.material;
  sp.trap = sample.info.trap;
  sp.iterations = sample.info.iterations;
  sp.ao = F(1.0f);
  if (scene.env.aoStrength > 0.0f)
    sp.ao = ambientOcclusion(scene, p, sp.normal, hit, counters.aoEvals);
  const LaneMaterial<F>& m = sp.material;
  // The ambient light, and an environment map's irradiance at the normal (paths find the map's
  // light themselves).
  Vec3<F> ambient = Vec3<F>::from(scene.env.ambient);
  if (scene.env.mapTexels && scene.settings.integrator == Integrator::Direct)
    ambient = ambient + mapIrradiance(scene.env, sp.normal);
  ambient = ambient * sp.ao;
  // Phong: the mirror takes its share of the light from the rest.
  sp.color = m.color * ambient * (F(1.0f) - m.reflection);
  sp.reflectWeight = Vec3<F>(m.reflection);
  F alpha(0.0f);
  if (any(m.pbr)) {
    // Pbr: the diffuse part sees the ambient light; the specular lobe, whatever its reflection
    // finds (the scene or the sky), weighted by the lobe's integrated Fresnel reflectance.
    const F nv = max(-dot(sp.normal, rd), F(1e-4f));
    const Vec3<F> pbrColor = m.color * ambient * (F(1.0f) - m.metallic);
    sp.color = select(m.pbr, pbrColor, sp.color);
    sp.reflectWeight =
        select(m.pbr, environmentBrdf(baseReflectance(m), m.roughness, nv), sp.reflectWeight);
    alpha = select(m.pbr, max(m.roughness * m.roughness, F(1e-4f)), alpha);
  }
  // (Without a reflecting material nothing reads reflectDir: it is left as the ray's direction.)
  sp.reflectDir = scene.reflective ? reflectionDirection(rd, sp.normal, alpha, u, v) : rd;
  // A last bounce sees the sky without noise: along the lobe's dominant direction (Lagarde and de
  // Rousiers, "Moving Frostbite to PBR", 2014), which leans from the mirror direction toward the
  // normal as the surface gets rougher.
  const Vec3<F> mirror = mirrorDirection(rd, sp.normal);
  sp.skyDir = mirror;
  if (any(m.pbr)) {
    const F r = select(m.pbr, m.roughness, F(0.0f));
    const F f = (F(1.0f) - r) * (sqrt(F(1.0f) - r) + r);
    sp.skyDir = select(m.pbr, normalize(mix(sp.normal, mirror, f)), mirror);
  }
  if (scene.settings.integrator == Integrator::Path) {
    // Path tracing: the path goes on along the reflection lobe or the diffuse one, picked by u in
    // proportion to their weights' luminance, its weight divided by the choice's probability
    // (u, rescaled, then draws the direction in the lobe picked).
    // (A pbr surface's diffuse part keeps what its specular lobe does not reflect, as in
    // lightSample.)
    const Vec3<F> albedo =
        select(m.pbr, (Vec3<F>(F(1.0f)) - sp.reflectWeight) * m.color * (F(1.0f) - m.metallic),
               m.color * (F(1.0f) - m.reflection));
    const F ls = luminance(sp.reflectWeight), ld = luminance(albedo);
    const F pSpec = select(ls + ld > F(0.0f), ls / max(ls + ld, F(1e-12f)), F(0.0f));
    const MaskOf<F> glossy = u < pSpec;
    const F us = min(u / max(pSpec, F(1e-12f)), F(0.99999994f));
    const F ud = min((u - pSpec) / max(F(1.0f) - pSpec, F(1e-12f)), F(0.99999994f));
    const Vec3<F> diffuseDir = cosineDirection(sp.normal, max(ud, F(0.0f)), v);
    sp.reflectDir = select(glossy, reflectionDirection(rd, sp.normal, alpha, us, v), diffuseDir);
    sp.reflectWeight = select(glossy, sp.reflectWeight / max(pSpec, F(1e-12f)),
                              albedo / max(F(1.0f) - pSpec, F(1e-12f)));
    // A path's last hit sees the sky along its direction (without a ray).
    sp.skyDir = select(glossy, sp.skyDir, diffuseDir);
  }
  // Outside the threshold that stopped the primary ray.
  sp.origin = p + sp.normal * (eps * F(2.0f));
  sp.rayStart = eps * F(2.0f);
  // A reflected ray leaves from the surface itself (the primary ray stopped up to eps before it),
  // starting where it is 2 eps clear of a plane there: an offset along the normal would move the
  // mirror image by twice that (pixels near the contact of an object with its reflection).
  sp.reflectOrigin = p - sp.normal * sample.distance;
  sp.reflectStart =
      eps * F(2.0f) / clamp(dot(sp.normal, sp.reflectDir), F(0.1f), F(1.0f)) + sample.distance;
  return sp;
}

constexpr float kReflectedHighlightAlpha = 0.3f;

// Where a light is seen from a surface point: the direction and length of its shadow ray, how its
// light falls off on the way, and the lanes facing it.
template <class F>
struct LightRay {
  Vec3<F> dir;  // unit, toward the light
  F tMax;       // shadow ray length
  F falloff;
  MaskOf<F> lit;  // lanes facing the light
};

template <class F>
RM_HD inline LightRay<F> lightRay(const Light& light, const SurfacePoint<F>& sp, float maxDistance,
                                  MaskOf<F> hit) {
  LightRay<F> r;
  if (light.type == LightType::Directional) {
    r.dir = Vec3<F>::from(light.vector);
    r.tMax = F(maxDistance);
    r.falloff = F(1.0f);
  } else {
    const Vec3<F> toLight = Vec3<F>::from(light.vector) - sp.origin;
    const F dist2 = max(dot(toLight, toLight), F(1e-12f));
    const F dist = sqrt(dist2);
    r.dir = toLight / dist;
    r.tMax = dist;
    r.falloff = F(1.0f) / dist2;
  }
  r.lit = hit & (dot(sp.normal, r.dir) > F(0.0f));
  return r;
}

// Whether a light's samples wait for a shadow ray (else it reaches every lane facing it).
RM_HD inline bool castsShadows(const Light& light) { return light.shadows != ShadowMode::None; }

// The shadow ray that decides a light's sample at a surface point.
template <class F>
RM_HD inline ShadowRay<F> shadowRayOf(const SurfacePoint<F>& sp, const LightRay<F>& r) {
  ShadowRay<F> s;
  s.origin = sp.origin;
  s.dir = r.dir;
  s.start = sp.rayStart;
  s.end = r.tMax;
  s.lit = r.lit;
  return s;
}

// One light's unshadowed contribution at a surface point, and the shadow ray that decides it;
// bounce: 0 at the primary ray's hit, b at the b-th reflection's.
template <class F>
struct LightSample : LightRay<F> {
  Vec3<F> contribution;
  Vec3<F> diffuse;  // the diffuse part of the contribution (the rest is specular)
};

template <class F>
RM_HD inline LightSample<F> lightSample(const Light& light, const SurfacePoint<F>& sp,
                                        const Vec3<F>& rd, float maxDistance, MaskOf<F> hit,
                                        int bounce) {
  LightSample<F> ls;
  static_cast<LightRay<F>&>(ls) = lightRay(light, sp, maxDistance, hit);
  const F falloff = ls.falloff;
  const LaneMaterial<F>& m = sp.material;
  const F ndl = dot(sp.normal, ls.dir);
  const Vec3<F> h = normalize(ls.dir - rd);
  const F nh = max(dot(sp.normal, h), F(0.0f));
  const F spec = m.specular * pow(nh, m.shininess);
  Vec3<F> reflected = (m.color * ndl + Vec3<F>(spec)) * (F(1.0f) - m.reflection);
  Vec3<F> diffusePart = m.color * ndl * (F(1.0f) - m.reflection);
  if (any(m.pbr)) {
    // Cook-Torrance: D the GGX distribution, Smith-Schlick visibility (k = (r + 1)^2 / 8, Karis
    // 2013), Schlick's Fresnel; the diffuse part keeps what the Fresnel term does not reflect.
    // Scaled by pi like the Lambert term above (radiance is given as irradiance / pi).
    const F nl = max(ndl, F(1e-4f));
    const F nv = max(-dot(sp.normal, rd), F(1e-4f));
    // The lobe widened by the light's angular radius (after Karis 2013's sphere lights), so that
    // a small sun on a smooth surface is a highlight of its size, not a point of unbounded
    // brightness.
    // Seen in a reflection (bounce > 0) the lobe is at least kReflectedHighlightAlpha wide (path
    // regularisation, Kaplanyan and Dachsbacher 2013): a glossy reflection finds a sharp highlight
    // in few of its samples, which would leave it as scattered bright pixels.
    const float minAlpha = bounce > 0 ? kReflectedHighlightAlpha : 1e-3f;
    const F alpha =
        min(max(m.roughness * m.roughness, F(minAlpha)) + F(0.5f * light.angularRadius), F(1.0f));
    const F a2 = alpha * alpha;
    const F dd = nh * nh * (a2 - F(1.0f)) + F(1.0f);
    const F k = (m.roughness + F(1.0f)) * (m.roughness + F(1.0f)) * F(0.125f);
    const F vis = F(1.0f) / ((nl * (F(1.0f) - k) + k) * (nv * (F(1.0f) - k) + k));
    const Vec3<F> fr = fresnelSchlick(baseReflectance(m), max(dot(ls.dir, h), F(0.0f)));
    const F specular = a2 / (dd * dd) * vis * F(0.25f) * nl;  // pi D vis / 4, times n.l
    const Vec3<F> diffuse = m.color * (F(1.0f) - m.metallic) * nl;
    const Vec3<F> pbr = (Vec3<F>(F(1.0f)) - fr) * diffuse + fr * specular;
    reflected = select(m.pbr, pbr, reflected);
    diffusePart = select(m.pbr, (Vec3<F>(F(1.0f)) - fr) * diffuse, diffusePart);
  }
  ls.contribution = reflected * Vec3<F>::from(light.radiance) * falloff;
  ls.diffuse = diffusePart * Vec3<F>::from(light.radiance) * falloff;
  return ls;
}

// A light's contribution, with the visibility its shadow ray found, added where it reaches.
template <class F>
RM_HD inline Vec3<F> addLight(const Vec3<F>& color, MaskOf<F> lit, const Vec3<F>& contribution,
                              F visibility) {
  return select(lit, color + contribution * visibility, color);
}

// The reflection of a hit that follows no further ray (its last bounce): the sky along the lobe's
// dominant direction, as occluded as the ambient light.
// With an environment map, a rough pbr lobe sees it blurred: toward the map's irradiance in the
// lobe's direction as roughness^2 goes to 1 (an approximation of prefiltering, which the map's
// spherical harmonics give for free); not in the path-traced mode, whose diffuse lanes' skyDir is
// already a sampled direction.
template <class F>
RM_HD inline Vec3<F> skyReflection(const CompiledScene& scene, const SurfacePoint<F>& sp) {
  const Environment& e = scene.env;
  Vec3<F> sky = skyColor(e, sp.skyDir);
  if (e.mapTexels && any(sp.material.pbr) && scene.settings.integrator == Integrator::Direct) {
    const F r = select(sp.material.pbr, sp.material.roughness, F(0.0f));
    sky = mix(sky, mapIrradiance(e, sp.skyDir), r * r);
  }
  return sp.reflectWeight * sky * sp.ao;
}

// Stage 4 at p, seen along rd, in the hit lanes, with the sums the lights add to begun: the ambient
// light, and at the last bounce the sky in the surface's reflection (skyReflection).
template <class F>
RM_HD inline SurfacePoint<F> shadeSurface(const CompiledScene& scene, const Vec3<F>& p,
                                          const Vec3<F>& rd, F eps, MaskOf<F> hit, F u, F v,
                                          int bounce, RayCounters& counters) {
  SurfacePoint<F> sp = surfaceAt(scene, p, rd, eps, hit, u, v, counters);
  const Vec3<F> zero(F(0.0f));
  sp.ambientLight = sp.color;
  sp.skyLight = sp.diffuse = sp.specular = sp.shadow = zero;
  if (scene.reflective && bounce == scene.settings.bounces) {
    sp.skyLight = skyReflection(scene, sp);
    sp.color = sp.color + sp.skyLight;
  }
  return sp;
}

// Stage 5: the lights of a surface (shadeSurface's, seen along rd, in the hit lanes) in order,
// added into its colour and, with render.passes, its split by light. A light that casts shadows
// reaches a lane as far as shadow(li, shadowRayOf(...)) says, the visibility its shadow ray found:
// shadeHit marches it on the spot, the packet tracer has queued it beforehand.
template <class F, class Shadow>
RM_HD inline void shadeLights(const CompiledScene& scene, SurfacePoint<F>& sp, const Vec3<F>& rd,
                              MaskOf<F> hit, int bounce, Shadow&& shadow) {
  const bool passes = scene.settings.passes != 0;
  for (int li = 0; li < scene.numLights; ++li) {
    const Light& light = scene.lights[li];
    const LightSample<F> ls = lightSample(light, sp, rd, scene.settings.maxDistance, hit, bounce);
    if (none(ls.lit)) continue;
    const F vis = castsShadows(light) ? F(shadow(li, shadowRayOf(sp, ls))) : F(1.0f);
    sp.color = addLight(sp.color, ls.lit, ls.contribution, vis);
    if (passes) {
      sp.diffuse = addLight(sp.diffuse, ls.lit, ls.diffuse, vis);
      sp.specular = addLight(sp.specular, ls.lit, ls.contribution - ls.diffuse, vis);
      sp.shadow = addLight(sp.shadow, ls.lit, ls.contribution, F(1.0f) - vis);
    }
  }
}

// Stages 4 and 5 on one lane type: the colour of the hit lanes at p, seen along rd, each light's
// shadow ray marched as it comes.
template <class F>
RM_HD inline SurfacePoint<F> shadeHit(const CompiledScene& scene, const Vec3<F>& p,
                                      const Vec3<F>& rd, F eps, MaskOf<F> hit, F u, F v, int bounce,
                                      float pixelAngle, RayCounters& counters) {
  SurfacePoint<F> sp = shadeSurface(scene, p, rd, eps, hit, u, v, bounce, counters);
  shadeLights(scene, sp, rd, hit, bounce, [&](int li, const ShadowRay<F>& ray) {
    counters.shadowRays += static_cast<uint64_t>(countActive(ray.lit));
    return shadowRay(scene, ray, scene.lights[li], pixelAngle, counters.shadowEvals);
  });
  return sp;
}

// The fraction of the light along [t0, t1] of a ray that fog takes away (and replaces with its
// own colour): uniform fog, or height fog whose density falls exponentially with z, integrated
// in closed form along the ray.
template <class F>
RM_HD inline F fogAmount(const Environment& e, const Vec3<F>& ro, const Vec3<F>& rd, F t0, F t1) {
  if (e.fogDensity <= 0.0f) return F(0.0f);
  const F len = max(t1 - t0, F(0.0f));
  F tau = len * F(e.fogDensity);
  if (e.fogFalloff > 0.0f) {
    const F z0 = fma(rd.z, t0, ro.z) - F(e.fogHeight);
    const F base = exp(clamp(z0 * F(-e.fogFalloff), F(-80.0f), F(80.0f)));
    // The density's integral over the segment: len (1 - e^-x) / x, x = falloff rd.z len.
    const F x = rd.z * len * F(e.fogFalloff);
    const MaskOf<F> flat = abs(x) < F(1e-4f);
    const F xs = select(flat, F(1.0f), x);
    const F shape =
        select(flat, F(1.0f) - x * F(0.5f), (F(1.0f) - exp(clamp(-xs, F(-80.0f), F(80.0f)))) / xs);
    tau = tau * base * shape;
  }
  return F(1.0f) - exp(-min(tau, F(80.0f)));
}

// The fog's colour seen along rd: its own, and the sun's light it scatters toward the camera.
template <class F>
RM_HD inline Vec3<F> fogColor(const Environment& e, const Vec3<F>& rd) {
  const Vec3<F> base = Vec3<F>::from(e.fogColor);
  if (!(maxComponent(e.fogSunColor) > 0.0f)) return base;
  F c = max(dot(rd, Vec3<F>::from(e.fogSunDirection)), F(0.0f));
  c = c * c, c = c * c, c = c * c;  // ^8: a forward-scattering lobe
  return base + Vec3<F>::from(e.fogSunColor) * c;
}

}  // namespace rm
