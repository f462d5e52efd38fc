// A film: the sums of samples (render/film_pixel.h) for a rectangle of an image. Renderers add
// samples to it; films of disjoint rectangles assemble into the whole image, and films of the same
// pixels with other samples add up, by merge(), exactly (the sums are exact, see film_pixel.h), so
// an image assembled from tiles rendered by different threads, devices or ranks has the same bytes
// however it was split.
#pragma once

#include <cstdint>
#include <vector>

#include "render/display.h"
#include "render/film_pixel.h"
#include "schedule/decomposition.h"

namespace rm {

class FilmRegion {
 public:
  FilmRegion() = default;
  // The whole image, or a rectangle of it (which must lie inside the image).
  FilmRegion(int imageWidth, int imageHeight);
  FilmRegion(int imageWidth, int imageHeight, const schedule::Rect& rect);

  int imageWidth() const { return imageWidth_; }
  int imageHeight() const { return imageHeight_; }
  const schedule::Rect& rect() const { return rect_; }
  int width() const { return rect_.width(); }
  int height() const { return rect_.height(); }
  bool contains(const schedule::Rect& r) const;

  // (x, y) in image coordinates, inside rect().
  FilmPixel& at(int x, int y) { return pixels_[index(x, y)]; }
  const FilmPixel& at(int x, int y) const { return pixels_[index(x, y)]; }
  PixelResult pixel(int x, int y) const { return resolvePixel(at(x, y)); }
  // The light passes (render.passes): kept only once enablePasses() has been called (filmFor does
  // for a scene that asks for them), beside the pixels, with the same layout.
  void enablePasses();
  bool hasPasses() const { return !passes_.empty(); }
  PassPixel& passAt(int x, int y) { return passes_[index(x, y)]; }
  const PassPixel& passAt(int x, int y) const { return passes_[index(x, y)]; }
  // The pixels, rows of rect() top to bottom, contiguous (for sending a film as bytes).
  FilmPixel* data() { return pixels_.data(); }
  const FilmPixel* data() const { return pixels_.data(); }

  // Adds `other`'s pixels to this film's; other.rect() must lie inside rect() (same image size),
  // and both keep passes or neither does.
  void merge(const FilmRegion& other);
  // Each pixel as one sample a PNG shows the same (collapsedPixel): what a cluster rank sends
  // for a PNG, a pixel's samples all being in one task. The film no longer adds up with others of
  // the same pixels.
  void collapseSamples();

  // The region's pixels, interleaved RGB, rows top to bottom: linear colour times exposure, and
  // display values (exposure, clamped to [0, 1], gamma-encoded with 1 / gamma).
  std::vector<float> linearRgb(float exposure) const;
  std::vector<float> displayRgb(float exposure, float gamma) const;
  // Display values through a whole display transform (exposure, white balance, tone map, transfer;
  // render/display.h): what a PNG of the film holds.
  std::vector<float> displayRgb(const Display& d) const;

 private:
  size_t index(int x, int y) const {
    return static_cast<size_t>(y - rect_.y0) * static_cast<size_t>(rect_.width()) +
           static_cast<size_t>(x - rect_.x0);
  }
  int imageWidth_ = 0, imageHeight_ = 0;
  schedule::Rect rect_{0, 0, 0, 0};
  std::vector<FilmPixel> pixels_;
  std::vector<PassPixel> passes_;
};

}  // namespace rm
