// What a film keeps of one pixel, and the pipeline's last stage, which adds a finished sample to
// it. A pixel holds sums over the samples rendered so far, never averages, so films of the same
// pixel rendered elsewhere (other samples, threads, devices or ranks) merge by adding: colour sums
// are doubles, in which sums of float samples are exact (for samples within 2^29 of each other in
// magnitude, i.e. every practical image), so a merge gives the same bits in any order.
#pragma once

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "render/sample.h"

namespace rm {

constexpr int32_t kNoSample = 0x7fffffff;

RM_HD inline bool finite3(const Vec3f& v) {
  return isFinite(v.x) && isFinite(v.y) && isFinite(v.z);
}

struct FilmPixel {
  double color[3];      // sum of the samples' linear colours
  double steps;         // sum of their primary marching steps
  float weight;         // number of samples
  float hits;           // samples whose primary ray hit a surface
  int32_t firstSample;  // the sample the auxiliary values below are from (kNoSample: none yet)
  float depth;
  float normal[3];
  float iterations;
};

RM_HD inline FilmPixel emptyFilmPixel() {
  FilmPixel p;
  p.color[0] = p.color[1] = p.color[2] = 0.0;
  p.steps = 0.0;
  p.weight = p.hits = 0.0f;
  p.firstSample = kNoSample;
  p.depth = INFINITY;
  p.normal[0] = p.normal[1] = p.normal[2] = 0.0f;
  p.iterations = 0.0f;
  return p;
}

// Stage 7: sample number `sample` of the pixel. A colour that is not finite is counted and
// replaced by black, so NaN never reaches an image.
RM_HD inline void addSample(FilmPixel& px, int sample, const SampleResult<float>& s,
                            RayCounters& counters) {
  Vec3f color = s.color;
  if (!finite3(color)) {
    ++counters.nonFinite;
    color = Vec3f(0.0f);
  }
  px.color[0] += static_cast<double>(color.x);
  px.color[1] += static_cast<double>(color.y);
  px.color[2] += static_cast<double>(color.z);
  px.steps += static_cast<double>(s.steps);
  px.weight += 1.0f;
  px.hits += s.hit ? 1.0f : 0.0f;
  if (sample < px.firstSample) {
    px.firstSample = sample;
    px.depth = s.depth;
    const Vec3f n = finite3(s.normal) ? s.normal : Vec3f(0.0f);
    px.normal[0] = n.x, px.normal[1] = n.y, px.normal[2] = n.z;
    px.iterations = s.iterations;
  }
}

// Adds `other` (the same pixel, other samples) into `into`.
RM_HD inline void mergePixel(FilmPixel& into, const FilmPixel& other) {
  for (int c = 0; c < 3; ++c) into.color[c] += other.color[c];
  into.steps += other.steps;
  into.weight += other.weight;
  into.hits += other.hits;
  if (other.firstSample < into.firstSample) {
    into.firstSample = other.firstSample;
    into.depth = other.depth;
    for (int c = 0; c < 3; ++c) into.normal[c] = other.normal[c];
    into.iterations = other.iterations;
  }
}

// With render.passes, a film also keeps this per pixel (beside its FilmPixel): sums of the light
// passes over its samples (SamplePasses, sample.h), and the first sample's hit values. Sums are
// doubles and merge exactly, as FilmPixel's colour does.
constexpr int kLightPasses = 8;  // diffuse, specular, ambient, reflection, emission, background,
                                 // fog, shadow: in SamplePasses' order
struct PassPixel {
  double light[kLightPasses][3];
  double ao;
  int32_t firstSample;  // the sample the values below are from (kNoSample: none yet)
  float position[3];
  float material;
  float trap;
};

RM_HD inline PassPixel emptyPassPixel() {
  PassPixel p;
  for (int k = 0; k < kLightPasses; ++k) p.light[k][0] = p.light[k][1] = p.light[k][2] = 0.0;
  p.ao = 0.0;
  p.firstSample = kNoSample;
  p.position[0] = p.position[1] = p.position[2] = 0.0f;
  p.material = -1.0f;
  p.trap = 0.0f;
  return p;
}

// Whether the float with these bits is finite: its exponent is not all ones (as isFinite).
RM_HD inline bool finiteBits(uint32_t b) { return (b & 0x7f800000u) != 0x7f800000u; }

// Stage 7 for the passes of sample number `sample` (after addSample, whose colour test they
// follow: a sample whose colour is not finite adds nothing but its count). The light passes are
// SamplePasses' first 24 floats, in PassPixel's order; a pass that is not finite adds zeros.
// Usually every one is finite: then the sums are one loop of vector code over the 24 (the packet
// tracer adds a sample in a few dozen instructions besides its rendering).
RM_HD inline void addPasses(PassPixel& px, int sample, const SampleResult<float>& s) {
  constexpr int kFloats = 3 * kLightPasses;
  static_assert(sizeof(Vec3f) == 3 * sizeof(float) &&
                    offsetof(SamplePasses<float>, shadow) == (kFloats - 3) * sizeof(float),
                "the light passes are one block of floats, in PassPixel's order");
  float light[kFloats];
  memcpy(light, &s.passes.diffuse, sizeof light);  // diffuse, ..., shadow: one block
  double* sum = &px.light[0][0];
  const bool finite = finite3(s.color);
  uint32_t bad = 0;
  for (int j = 0; j < kFloats; ++j) bad |= finiteBits(floatBits(light[j])) ? 0u : 1u;
  if (finite && bad == 0) {
    for (int j = 0; j < kFloats; ++j) sum[j] += static_cast<double>(light[j]);
  } else {
    for (int k = 0; k < kLightPasses; ++k) {
      const float* v = light + 3 * k;
      const bool keep = finite && isFinite(v[0]) && isFinite(v[1]) && isFinite(v[2]);
      for (int c = 0; c < 3; ++c) sum[3 * k + c] += keep ? static_cast<double>(v[c]) : 0.0;
    }
  }
  px.ao += isFinite(s.passes.ao) ? static_cast<double>(s.passes.ao) : 1.0;
  if (sample < px.firstSample) {
    px.firstSample = sample;
    const Vec3f p = finite3(s.passes.position) ? s.passes.position : Vec3f(0.0f);
    px.position[0] = p.x, px.position[1] = p.y, px.position[2] = p.z;
    px.material = s.passes.material;
    px.trap = isFinite(s.passes.trap) ? s.passes.trap : 0.0f;
  }
}

RM_HD inline void mergePasses(PassPixel& into, const PassPixel& other) {
  for (int k = 0; k < kLightPasses; ++k)
    for (int c = 0; c < 3; ++c) into.light[k][c] += other.light[k][c];
  into.ao += other.ao;
  if (other.firstSample < into.firstSample) {
    into.firstSample = other.firstSample;
    for (int c = 0; c < 3; ++c) into.position[c] = other.position[c];
    into.material = other.material;
    into.trap = other.trap;
  }
}

// A pixel's values as images show them: the mean colour, the fraction of samples that hit
// (alpha), mean steps, and the first sample's depth, normal and fractal iterations.
struct PixelResult {
  Vec3f color;
  Vec3f normal;
  float depth;
  float steps;
  float iterations;
  float alpha;
};

RM_HD inline Vec3f meanColor(const FilmPixel& p) {
  const double inv = p.weight > 0.0f ? 1.0 / static_cast<double>(p.weight) : 0.0;
  return Vec3f(static_cast<float>(p.color[0] * inv), static_cast<float>(p.color[1] * inv),
               static_cast<float>(p.color[2] * inv));
}

RM_HD inline PixelResult resolvePixel(const FilmPixel& p) {
  PixelResult r;
  const double inv = p.weight > 0.0f ? 1.0 / static_cast<double>(p.weight) : 0.0;
  r.color = meanColor(p);
  r.normal = Vec3f(p.normal[0], p.normal[1], p.normal[2]);
  r.depth = p.depth;
  r.steps = static_cast<float>(p.steps * inv);
  r.iterations = p.iterations;
  r.alpha = static_cast<float>(static_cast<double>(p.hits) * inv);
  return r;
}

// The pixel as one sample that a PNG shows the same: its mean colour (as meanColor gives it) and
// coverage (hits / weight, as the PNG writer takes it) with weight 1; the auxiliary values are
// kept. It no longer adds up with other samples of the pixel.
RM_HD inline FilmPixel collapsedPixel(const FilmPixel& p) {
  if (!(p.weight > 0.0f)) return p;
  FilmPixel q = p;
  const Vec3f c = meanColor(p);
  q.color[0] = c.x, q.color[1] = c.y, q.color[2] = c.z;
  q.steps = p.steps * (1.0 / static_cast<double>(p.weight));
  q.hits = p.hits / p.weight;
  q.weight = 1.0f;
  return q;
}

}  // namespace rm
