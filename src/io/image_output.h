// A film written as an image file, by the path's extension: PNG (display values, 8 or 16 bits, RGB
// or RGBA) or OpenEXR (linear colour, the auxiliary channels and metadata). The one place that
// knows the formats the program writes and the EXR channel layout; adding a format means adding
// it here. Rows are converted as they are written: no full-size copy of the image is made.
//
// EXR channels (docs/scene-format.md, "Output"):
//   R, G, B     linear colour times exposure (with --alpha, the sky is black: premultiplied)
//   A           the fraction of the pixel's samples whose primary ray hit a surface
//   Z           distance along the first sample's ray to its hit, in scene units; +inf where the
//               ray escaped (the sky)
//   N.X N.Y N.Z the hit's world-space unit normal; 0 on the sky
//   steps       mean primary marching steps of the pixel's samples
//   iterations  the first sample's fractal iterations (smooth escape count for the Mandelbulb);
//               0 on the sky and on primitives
// With render.passes, also (the light passes add up to R, G, B):
//   diffuse.R/G/B, specular.*   the lights' direct light, diffuse and specular parts
//   ambient.*                   ambient light, as occluded
//   reflection.*                what reflections bring (reflected rays, the sky in them)
//   emission.*                  glow
//   background.*                the sky where the primary ray escaped
//   fog.*                       the fog's own light (the passes above are seen through the fog)
//   shadow.*                    direct light that shadows took away (not part of R, G, B)
//   AO                          the mean ambient occlusion factor (1: open, and the sky)
//   materialID                  the first sample's material: 1, 2, ... in the order the scene
//                               lists them, 0 the default material, -1 the sky
//   trap                        the first sample's orbit trap (0: sky, or no trap)
//   P.X P.Y P.Z                 the first sample's world-space hit position (0 on the sky)
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "engine/film.h"
#include "io/image_io.h"

namespace rm::io {

enum class ImageFormat { Png, Exr };

// By extension, case-insensitive: .png, .exr; nullopt otherwise. "-" (standard output) is PNG.
std::optional<ImageFormat> imageFormatOf(const std::string& path);

// The default Z of the sky in an EXR: 1e10 scene units, Blender's value.
inline constexpr float kSkyDepth = 1e10f;

struct ImageOptions {
  Display display;     // PNG: the whole transform; EXR: its linear part (exposure, white balance)
  int bitDepth = 8;    // PNG: 8 or 16
  bool alpha = false;  // PNG: RGBA, alpha = coverage, colour straight (divided by the coverage)
  // EXR: Z where no surface was hit (the sky). A large finite depth by default, as Blender writes,
  // since an infinite one breaks compositors' depth of field and blur; +inf when asked for.
  float skyDepth = kSkyDepth;
  bool halfColour = false;  // EXR: R, G, B, A and the light passes as 16-bit floats
  // EXR header: string attributes and the camera matrices.
  std::vector<std::pair<std::string, std::string>> metadata;
  bool hasCamera = false;
  float worldToCamera[16] = {}, worldToNDC[16] = {};
  const std::atomic<bool>* cancel = nullptr;  // checked as rows are written
};

// Throws FileError unless `path` names a known image format in a writable place (before a render).
void checkImagePath(const std::string& path);

// The light passes' EXR layer names, in PassPixel's order (render/film_pixel.h).
inline constexpr const char* kLightPassNames[] = {"diffuse",  "specular",   "ambient", "reflection",
                                                  "emission", "background", "fog",     "shadow"};
// The EXR channel names, in order (passes: of a film that keeps them).
const std::vector<std::string>& exrChannelNames(bool passes = false);
// The colour channels among them (R, G, B, A and the light passes): 16-bit with halfColour.
std::vector<std::string> exrColourChannelNames(bool passes = false);
// The EXR channels of a film, whole (for tests and small images; writeImage streams them).
std::vector<Channel> exrChannels(const FilmRegion& film, const Display& display,
                                 float skyDepth = kSkyDepth);

// Writes the film's region as an image: to `path` atomically, or for "-" as PNG to standard
// output.
void writeImage(const std::string& path, const FilmRegion& film, const ImageOptions& options);
// The samples a PNG of the film holds, rows top to bottom, 3 or 4 (options.alpha) a pixel, each
// 0-255 or 0-65535 (options.bitDepth): what writeImage writes, for drivers that want the pixels;
// on `threads` threads (0: all).
std::vector<uint16_t> pngSamples(const FilmRegion& film, const ImageOptions& options,
                                 int threads = 1);

// The bytes writeImage needs besides the film, for a film of this size.
size_t imageWriteBytes(int width, int height, ImageFormat format, bool passes = false);

}  // namespace rm::io
