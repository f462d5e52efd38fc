#include "io/image_output.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "io/file_names.h"
#include "schedule/parallel_for.h"

namespace rm::io {
namespace {

// A pixel's display-linear colour and its coverage (alpha). With alpha the colour is straight:
// divided by the coverage (the sky was rendered black).
Vec3f toneMappedPixel(const FilmPixel& p, const ImageOptions& o, float& alpha) {
  alpha = p.weight > 0.0f ? p.hits / p.weight : 0.0f;
  const float k = o.alpha && alpha > 0.0f ? 1.0f / alpha : 1.0f;
  return o.display.toneMapped(meanColor(p) * k);
}

void pngRow(const FilmRegion& film, const ImageOptions& o, int y, float* out) {
  const schedule::Rect& r = film.rect();
  const int channels = o.alpha ? 4 : 3;
  for (int x = 0; x < film.width(); ++x) {
    float alpha;
    const Vec3f t = toneMappedPixel(film.at(r.x0 + x, r.y0 + y), o, alpha);
    float* v = out + static_cast<size_t>(x) * channels;
    v[0] = o.display.encode(t.x), v[1] = o.display.encode(t.y), v[2] = o.display.encode(t.z);
    if (o.alpha) v[3] = alpha;
  }
}

// The 8-bit sample of a display-linear value t, pngSample(display.encode(t), 8), without the
// transfer function's pow for every value: the 255 values of t where the sample steps up are
// found once, by bisection over the floats of [0, 1] with those same two functions, so the
// result is the same (both are monotonic); tests/io_test.cpp checks it against the direct form.
class EightBitEncoder {
 public:
  explicit EightBitEncoder(const Display& display) : display_(display) {
    auto sample = [&](uint32_t bits) {
      float t;
      std::memcpy(&t, &bits, sizeof t);
      return pngSample(display_.encode(t), 8);
    };
    const uint32_t one = 0x3f800000u;  // 1.0f: floats of [0, 1] in the order of their bits
    for (unsigned k = 1; k <= 255; ++k) {
      uint32_t lo = 0, hi = one;  // the first t with sample(t) >= k lies in (lo, hi]
      if (sample(hi) < k) {
        steps_[k - 1] = INFINITY;
        continue;
      }
      if (sample(lo) >= k) {
        steps_[k - 1] = 0.0f;
        continue;
      }
      while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        (sample(mid) >= k ? hi : lo) = mid;
      }
      std::memcpy(&steps_[k - 1], &hi, sizeof hi);
    }
    bucketStarts();
  }
  uint16_t operator()(float t) const {
    if (!(t >= 0.0f && t <= 1.0f)) return static_cast<uint16_t>(pngSample(display_.encode(t), 8));
    // The steps at or below the bucket's start, then the few inside the bucket up to t.
    const int bucket = std::min(kBuckets - 1, static_cast<int>(t * kBuckets));  // exact scaling
    int k = first_[bucket];
    while (k < 255 && t >= steps_[k]) ++k;
    return static_cast<uint16_t>(k);
  }

 private:
  static constexpr int kBuckets = 4096;
  void bucketStarts() {
    for (int i = 0; i < kBuckets; ++i) {
      const float start = static_cast<float>(i) / kBuckets;
      first_[i] = static_cast<uint8_t>(std::upper_bound(steps_, steps_ + 255, start) - steps_);
    }
  }
  Display display_;
  float steps_[255];
  uint8_t first_[kBuckets];  // the sample at each bucket's start
};

// A row of 8-bit samples, as pngRow and pngSample make them.
void pngRow8(const FilmRegion& film, const ImageOptions& o, const EightBitEncoder& encode, int y,
             uint16_t* out) {
  const schedule::Rect& r = film.rect();
  const int channels = o.alpha ? 4 : 3;
  for (int x = 0; x < film.width(); ++x) {
    float alpha;
    const Vec3f t = toneMappedPixel(film.at(r.x0 + x, r.y0 + y), o, alpha);
    uint16_t* v = out + static_cast<size_t>(x) * channels;
    v[0] = encode(t.x), v[1] = encode(t.y), v[2] = encode(t.z);
    if (o.alpha) v[3] = static_cast<uint16_t>(pngSample(alpha, 8));
  }
}

void exrBand(const FilmRegion& film, const Display& display, float skyDepth, int y0, int rows,
             const std::vector<float*>& out) {
  const schedule::Rect& r = film.rect();
  const int w = film.width();
  for (int y = y0; y < y0 + rows; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y - y0) * w + x;
      const PixelResult p = film.pixel(r.x0 + x, r.y0 + y);
      const Vec3f c = display.linear(p.color);
      out[0][i] = c.x;
      out[1][i] = c.y;
      out[2][i] = c.z;
      out[3][i] = p.alpha;
      out[4][i] = std::isinf(p.depth) ? skyDepth : p.depth;
      out[5][i] = p.normal.x;
      out[6][i] = p.normal.y;
      out[7][i] = p.normal.z;
      out[8][i] = p.steps;
      out[9][i] = p.iterations;
      if (!film.hasPasses()) continue;
      // The passes: light passes as mean colours through the linear display transform (so that
      // they add up to R, G, B), then AO, material, trap and position.
      const FilmPixel& fp = film.at(r.x0 + x, r.y0 + y);
      const PassPixel& q = film.passAt(r.x0 + x, r.y0 + y);
      const double inv = fp.weight > 0.0f ? 1.0 / static_cast<double>(fp.weight) : 0.0;
      size_t k = 10;
      for (const auto& light : q.light) {
        const Vec3f c = display.linear(Vec3f(static_cast<float>(light[0] * inv),
                                             static_cast<float>(light[1] * inv),
                                             static_cast<float>(light[2] * inv)));
        out[k++][i] = c.x;
        out[k++][i] = c.y;
        out[k++][i] = c.z;
      }
      out[k++][i] = fp.weight > 0.0f ? static_cast<float>(q.ao * inv) : 1.0f;
      out[k++][i] = q.material;
      out[k++][i] = q.trap;
      out[k++][i] = q.position[0];
      out[k++][i] = q.position[1];
      out[k++][i] = q.position[2];
    }
}

}  // namespace

std::optional<ImageFormat> imageFormatOf(const std::string& path) {
  if (path == "-") return ImageFormat::Png;
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  return std::nullopt;
}

void checkImagePath(const std::string& path) {
  if (path == "-") return;
  if (!imageFormatOf(path)) {
    const std::string name = std::filesystem::path(path).filename().string();
    const std::string ext = lowerExtension(path);
    if (ext.empty())
      throw FileError("cannot write '" + path + "': the name '" + name +
                      "' has no extension (expected NAME.png or NAME.exr)");
    throw FileError("cannot write '" + path + "': unknown image type '" + ext +
                    "' (expected .png or .exr)");
  }
  checkWritable(path);
}

const std::vector<std::string>& exrChannelNames(bool passes) {
  static const std::vector<std::string> names = {"R",   "G",   "B",   "A",     "Z",
                                                 "N.X", "N.Y", "N.Z", "steps", "iterations"};
  static const std::vector<std::string> withPasses = [] {
    std::vector<std::string> v = names;
    for (const char* layer : kLightPassNames)
      for (const char* c : {".R", ".G", ".B"}) v.push_back(std::string(layer) + c);
    for (const char* c : {"AO", "materialID", "trap", "P.X", "P.Y", "P.Z"}) v.push_back(c);
    return v;
  }();
  return passes ? withPasses : names;
}

std::vector<std::string> exrColourChannelNames(bool passes) {
  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (passes)
    for (const char* layer : kLightPassNames)
      for (const char* c : {".R", ".G", ".B"}) names.push_back(std::string(layer) + c);
  return names;
}

std::vector<Channel> exrChannels(const FilmRegion& film, const Display& display, float skyDepth) {
  const size_t n = static_cast<size_t>(film.width()) * film.height();
  std::vector<Channel> ch;
  std::vector<float*> out;
  for (const std::string& name : exrChannelNames(film.hasPasses()))
    ch.push_back({name, std::vector<float>(n)});
  for (Channel& c : ch) out.push_back(c.data.data());
  exrBand(film, display, skyDepth, 0, film.height(), out);
  return ch;
}

void writeImage(const std::string& path, const FilmRegion& film, const ImageOptions& o) {
  checkImagePath(path);
  if (*imageFormatOf(path) == ImageFormat::Png) {
    PngSpec spec{film.width(), film.height(), o.alpha ? 4 : 3, o.bitDepth, {}};
    for (const auto& [key, value] : o.metadata)
      if (key == "raymarch.frame") spec.text.emplace_back(key, value);
    const RowSource rows = [&](int y, float* out) { pngRow(film, o, y, out); };
    if (path == "-") {
      writePngTo(STDOUT_FILENO, spec, rows, o.cancel);
    } else {
      writePng(path, spec, rows, o.cancel);
    }
    return;
  }
  ExrSpec spec;
  spec.width = film.width();
  spec.height = film.height();
  spec.channels = exrChannelNames(film.hasPasses());
  spec.strings = o.metadata;
  spec.hasCamera = o.hasCamera;
  if (o.halfColour) spec.halfChannels = exrColourChannelNames(film.hasPasses());
  std::copy_n(o.worldToCamera, 16, spec.worldToCamera);
  std::copy_n(o.worldToNDC, 16, spec.worldToNDC);
  writeExr(
      path, spec,
      [&](int y0, int rows, const std::vector<float*>& out) {
        exrBand(film, o.display, o.skyDepth, y0, rows, out);
      },
      o.cancel);
}

size_t imageWriteBytes(int width, int height, ImageFormat format, bool passes) {
  const size_t w = static_cast<size_t>(width);
  if (format == ImageFormat::Png) return w * 4 * (sizeof(float) + 2) + (1u << 20);
  // A band of 64 rows of float channels, and OpenEXR's own line buffers (about as much).
  return 2 * w * 64 * exrChannelNames(passes).size() * sizeof(float) + (1u << 20) +
         static_cast<size_t>(height) * 16;
}

std::vector<uint16_t> pngSamples(const FilmRegion& film, const ImageOptions& o, int threads) {
  const size_t rowValues = static_cast<size_t>(film.width()) * (o.alpha ? 4 : 3);
  std::vector<uint16_t> out(rowValues * static_cast<size_t>(film.height()));
  constexpr int kRows = 16;  // a band of rows a task
  const int bands = (film.height() + kRows - 1) / kRows;
  std::optional<EightBitEncoder> eightBits;
  if (o.bitDepth == 8) eightBits.emplace(o.display);
  schedule::parallelFor(bands, threads, [&](int64_t band) {
    std::vector<float> row(rowValues);
    const int y1 = std::min(film.height(), static_cast<int>(band + 1) * kRows);
    for (int y = static_cast<int>(band) * kRows; y < y1; ++y) {
      if (eightBits) {
        pngRow8(film, o, *eightBits, y, out.data() + static_cast<size_t>(y) * rowValues);
        continue;
      }
      pngRow(film, o, y, row.data());
      for (size_t i = 0; i < rowValues; ++i)
        out[static_cast<size_t>(y) * rowValues + i] =
            static_cast<uint16_t>(pngSample(row[i], o.bitDepth));
    }
  });
  return out;
}

}  // namespace rm::io
