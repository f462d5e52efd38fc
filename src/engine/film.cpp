#include "engine/film.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "schedule/parallel_for.h"

namespace rm {
namespace {

// Rows in parallel: a film conversion is a few milliseconds of a render's output time.
template <class Fn>
void forRows(int rows, Fn&& fn) {
  schedule::parallelFor(rows, rows >= 64 ? 0 : 1, [&](int64_t y) { fn(static_cast<int>(y)); });
}

}  // namespace

FilmRegion::FilmRegion(int imageWidth, int imageHeight)
    : FilmRegion(imageWidth, imageHeight, schedule::Rect{0, 0, imageWidth, imageHeight}) {}

FilmRegion::FilmRegion(int imageWidth, int imageHeight, const schedule::Rect& rect)
    : imageWidth_(imageWidth), imageHeight_(imageHeight), rect_(rect) {
  if (imageWidth < 1 || imageHeight < 1)
    throw std::invalid_argument("film: image size must be at least 1x1");
  if (rect.x0 < 0 || rect.y0 < 0 || rect.x1 > imageWidth || rect.y1 > imageHeight ||
      rect.x1 <= rect.x0 || rect.y1 <= rect.y0)
    throw std::invalid_argument("film: the rectangle " + schedule::describe(rect) +
                                " is empty or outside the " + std::to_string(imageWidth) + "x" +
                                std::to_string(imageHeight) + " image");
  pixels_.assign(static_cast<size_t>(rect.area()), emptyFilmPixel());
}

void FilmRegion::enablePasses() {
  if (passes_.empty()) passes_.assign(pixels_.size(), emptyPassPixel());
}

bool FilmRegion::contains(const schedule::Rect& r) const {
  return r.x0 >= rect_.x0 && r.y0 >= rect_.y0 && r.x1 <= rect_.x1 && r.y1 <= rect_.y1;
}

void FilmRegion::merge(const FilmRegion& other) {
  if (other.imageWidth_ != imageWidth_ || other.imageHeight_ != imageHeight_)
    throw std::invalid_argument("film merge: the films are of different image sizes");
  if (!contains(other.rect_))
    throw std::invalid_argument("film merge: " + schedule::describe(other.rect_) +
                                " does not lie inside " + schedule::describe(rect_));
  if (other.hasPasses() != hasPasses())
    throw std::invalid_argument(std::string("film merge: ") +
                                (hasPasses()
                                     ? "this film keeps passes, the one merged in does not"
                                     : "the film merged in keeps passes, this one does not"));
  const schedule::Rect& r = other.rect_;
  const bool passes = hasPasses();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      mergePixel(at(x, y), other.at(x, y));
      if (passes) mergePasses(passAt(x, y), other.passAt(x, y));
    }
}

#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 at -O3 -march=native (seen on an AMD EPYC with AVX-512) vectorizes this loop without the
// colour's rounding to float (its value then differs from resolvePixel's, and the packed film takes
// 8 bytes a channel): measured in ClusterProtocol.CollapsedFilmsWriteTheSamePng. Scalar code
// rounds.
__attribute__((optimize("no-tree-vectorize")))
#endif
void FilmRegion::collapseSamples() {
  for (size_t i = 0; i < passes_.size(); ++i) {
    if (!(pixels_[i].weight > 0.0f)) continue;
    const double inv = 1.0 / static_cast<double>(pixels_[i].weight);
    for (auto& pass : passes_[i].light)
      for (double& v : pass) v *= inv;
    passes_[i].ao *= inv;
  }
  for (FilmPixel& p : pixels_) p = collapsedPixel(p);
}

std::vector<float> FilmRegion::linearRgb(float exposure) const {
  const int w = width();
  std::vector<float> out(pixels_.size() * 3);
  forRows(height(), [&](int row) {
    for (int i = 0; i < w; ++i) {
      const size_t k = static_cast<size_t>(row) * w + i;
      const Vec3f c = meanColor(pixels_[k]);
      out[3 * k + 0] = c.x * exposure;
      out[3 * k + 1] = c.y * exposure;
      out[3 * k + 2] = c.z * exposure;
    }
  });
  return out;
}

std::vector<float> FilmRegion::displayRgb(const Display& d) const {
  const int w = width();
  std::vector<float> out(pixels_.size() * 3);
  forRows(height(), [&](int row) {
    for (int i = 0; i < w; ++i) {
      const size_t k = static_cast<size_t>(row) * w + i;
      const Vec3f c = d.encoded(meanColor(pixels_[k]));
      out[3 * k + 0] = c.x;
      out[3 * k + 1] = c.y;
      out[3 * k + 2] = c.z;
    }
  });
  return out;
}

std::vector<float> FilmRegion::displayRgb(float exposure, float gamma) const {
  std::vector<float> out = linearRgb(exposure);
  const float invGamma = 1.0f / gamma;
  const int rowValues = width() * 3;
  forRows(height(), [&](int row) {
    float* v = out.data() + static_cast<size_t>(row) * rowValues;
    for (int i = 0; i < rowValues; ++i) {
      const float c = std::clamp(v[i], 0.0f, 1.0f);
      v[i] = invGamma == 1.0f ? c : std::pow(c, invGamma);
    }
  });
  return out;
}

}  // namespace rm
