// Environment maps for image-based lighting: equirectangular images of the light arriving from
// every direction, read from OpenEXR (.exr) or Radiance (.hdr) files. A file is read once per
// process (scenes compiled for every frame of an animation, or by Python, share it; a file changed
// on disk is read again). The texels go to the asset store (texture_store.h), where a compiled
// scene finds them by their content id, on any rank and any device.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "assets/texture_store.h"
#include "core/input_limits.h"

namespace rm::assets {

struct EnvironmentMap {
  int width = 0, height = 0;
  // Linear RGB, interleaved (3 channels); rows from the zenith (top) to the nadir, columns by
  // azimuth (render/environment.h, mapDirection, gives the layout). Kept in the asset store.
  std::shared_ptr<const Texels> texels;
  const float* rgb() const { return texels->values.data(); }
  // The map's irradiance / pi as 9 spherical-harmonic coefficients per channel (projectIrradiance).
  float irradiance[9][3] = {};
};

struct EnvironmentMapError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The map in `path` (.exr or .hdr, by extension). Throws EnvironmentMapError naming the file and
// what is wrong (missing, unreadable, not equirectangular 2:1, too large, not finite).
std::shared_ptr<const EnvironmentMap> loadEnvironmentMap(const std::string& path);

// A map made in memory (tests, procedural skies): the same checks and the same irradiance.
std::shared_ptr<const EnvironmentMap> makeEnvironmentMap(int width, int height,
                                                         std::vector<float> rgb);

// The largest map accepted (a 2:1 image; the texel lookup indexes rows and columns in floats).
inline constexpr int kMaxEnvironmentWidth = limits::kMaxMapWidth;

}  // namespace rm::assets
