// A scene compiled for one instant, as plain data: the distance-field program, the camera, lights,
// environment and render settings, everything the kernel reads. Trivially copyable: the same bytes
// go to GPU constant memory or over MPI.
#pragma once

#include <stdint.h>

#include <type_traits>

#include "core/sampling.h"
#include "render/display.h"
#include "sdf/program.h"

namespace rm {

struct Camera {
  Vec3f position;
  Vec3f forward, right, up;  // orthonormal basis
  float tanHalfFov;          // of the vertical field of view
  float aperture;            // lens radius; 0 = pinhole
  float focusDistance;       // distance to the plane in focus, along forward
};

enum class LightType : int32_t { Directional = 0, Point = 1 };
enum class ShadowMode : int32_t { None = 0, Hard = 1, Soft = 2 };

struct Light {
  LightType type;
  ShadowMode shadows;
  Vec3f vector;    // directional: unit vector toward the light; point: position
  Vec3f radiance;  // colour * intensity
  float softness;  // penumbra sharpness k of soft shadows (larger = harder)
  // The light's angular radius as pbr highlights see it: atan(1 / softness) for soft shadows,
  // the sun's (0.0047 rad) otherwise.
  float angularRadius;
  // 0: a shadow ray goes all the way. Above 0 (Mandelbulber's "penetrating lights"): it goes at
  // most reach times the shaded point's distance from the camera, and a blocker at a fraction u
  // of that way shades less (a hard shadow lets u^2 (3 - 2u) of the light through).
  float reach;
};

struct Environment {
  Vec3f zenith, horizon, ground;  // sky gradient for rays that escape
  Vec3f ambient;                  // ambient light colour * intensity
  float aoStrength;               // 0 disables ambient occlusion
  float aoDistance;               // the largest distance the occlusion probes reach
  int32_t aoSamples;
  float fogDensity;  // 0 disables fog; the extinction per unit length (at fogHeight)
  Vec3f fogColor;
  // Height fog: the density falls by e every 1 / fogFalloff above fogHeight (0: uniform fog).
  float fogFalloff, fogHeight;
  // Sunlight scattered by the fog toward the camera: the first directional light's direction and
  // radiance times the scene's fog.sun strength (zero: none).
  Vec3f fogSunDirection, fogSunColor;
  // Glow (after Mandelbulber's): light the ray picks up on its way, from its marching steps, each
  // weighted by exp(-(d / t) / glowRadius) (glowIntensity at glowSteps close steps), coloured
  // from glowColor far from any surface to glowCore where the ray passed within about glowRadius
  // (an angle) of one.
  float glowIntensity;  // 0 disables glow
  Vec3f glowColor, glowCore;
  float glowSteps, glowRadius;
  // Image-based lighting (render/environment.h): an equirectangular map of the light from every
  // direction, seen by escaping rays and reflections, its irradiance lighting diffuse surfaces as
  // ambient light. mapAsset: the map's texels by content id in the asset store
  // (assets/texture_store.h; 0: no map), the same on every rank and device. mapTexels: where the
  // kernel reads them, bound by whoever runs it (engine/assets.h: the compiler binds the host's
  // copy; a GPU binds its uploaded copy, a cluster worker the copy it received); null without a
  // map.
  uint64_t mapAsset;
  const float* mapTexels;
  int32_t mapWidth, mapHeight;
  float mapIntensity;
  float mapRotationCos, mapRotationSin;  // the map's turn about +z
  float mapIrradiance[9][3];             // irradiance / pi, spherical harmonics
};

enum class EpsilonMode : int32_t { Absolute = 0, Pixel = 1 };

// How a sample's light is gathered: `Direct`, the lights, the ambient light (with occlusion) and
// reflections; `Path`, path tracing: every hit continues the path along its reflection or its
// diffuse lobe, for global illumination from the sky and the lights.
enum class Integrator : int32_t { Direct = 0, Path = 1 };

struct RenderSettings {
  int32_t width, height;
  int32_t spp;
  int32_t maxSteps;
  float maxDistance;
  EpsilonMode epsilonMode;
  float epsilon;        // absolute: world units; pixel: fraction of a pixel's footprint
  float stepFactor;     // step = stepFactor * distance (below 1 for estimators that overshoot)
  float normalEpsilon;  // minimum offset of the normal's finite differences
  float exposure;
  float gamma;  // 0: the sRGB transfer function (render/display.h)
  uint32_t seed;
  uint32_t features;  // Feature bits (sdf/features.h); copied into the program by the compiler
  Sampler sampler;    // the pixel's sample pattern (core/sampling.h)
  PixelFilter filter;
  float filterRadius;  // pixels
  ToneMap toneMap;
  float whiteBalance[3];  // linear gains
  int32_t bounces;        // reflected rays a sample may follow (0: reflections see the sky)
  float clampIndirect;    // the largest component of a reflection's contribution (0: no limit)
  int32_t passes;         // 1: samples also record their light split (SamplePasses, sample.h)
  Integrator integrator;
  // Adaptive sampling of a still (render.adaptive; src/engine/adaptive.h), which only the
  // engine's still session reads: 1 when on; the noise target at which a block of pixels stops
  // (its estimated relative error); the samples every pixel gets first (a power of two).
  int32_t adaptive;
  float adaptiveNoise;
  int32_t adaptiveMinSamples;
};

// The display transform the settings ask for.
inline Display displayOf(const RenderSettings& s) {
  Display d;
  d.exposure = s.exposure;
  for (int i = 0; i < 3; ++i) d.balance[i] = s.whiteBalance[i];
  d.toneMap = s.toneMap;
  d.gamma = s.gamma;
  return d;
}

struct CompiledScene {
  static constexpr int kMaxLights = 8;
  Program program;
  Camera camera;
  RenderSettings settings;
  Environment env;
  int32_t numLights;
  Light lights[kMaxLights];
  // Camera motion blur: 1 when each sample sees the scene from a camera between `camera` (the
  // shutter opening) and `shutterClose`, at a time drawn from the sample's random stream.
  int32_t motionBlur;
  Camera shutterClose;
  // 1 when some material reflects (a phong `reflection` above 0, or any pbr material): only then
  // do hits draw reflection samples and send reflected rays.
  int32_t reflective;
};

}  // namespace rm

static_assert(std::is_trivially_copyable_v<rm::CompiledScene>);
