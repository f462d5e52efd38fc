// The PNG encode: raymarch's writer (rm::io::writePngTo, the settings the program uses) against
// the writer it had before: each value rounded with std::lround, then libpng's defaults (zlib
// level 6, a filter chosen per row from all five),
// on the pixels of PNG files given on the command line (8-bit RGB; render them first, e.g.
// `raymarch render bench/headline.yaml -o h.png`). Alternated runs, medians; prints the time,
// the file size and the ratio of each image. docs/PERFORMANCE.md, "The PNG encode".
//
// Usage: raymarch_png_bench [--runs N] IMAGE.png ...
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

bool readRgb(const char* path, Image& out) {
  png_image im{};
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path)) return false;
  im.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, out.rgb.data(), 0, nullptr)) return false;
  out.width = static_cast<int>(im.width), out.height = static_cast<int>(im.height);
  return true;
}

// The writer before: display values rounded one by one with std::lround, libpng with its default
// compression level and filter choice, to a temporary file.
size_t encodeBefore(const Image& img, const std::vector<float>& values, const char* path) {
  FILE* fp = std::fopen(path, "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, fp);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<unsigned char> row(size_t(img.width) * 3);
  for (int y = 0; y < img.height; ++y) {
    for (size_t i = 0; i < row.size(); ++i) {
      float v = values[size_t(y) * img.width * 3 + i];
      if (!(v >= 0.0f)) v = 0.0f;
      row[i] = static_cast<unsigned char>(std::lround(std::min(v, 1.0f) * 255.0f));
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const long size = std::ftell(fp);
  std::fclose(fp);
  return static_cast<size_t>(size);
}

// raymarch's writer, from display values as the renderer hands them over.
size_t encodeRaymarch(const Image& img, const std::vector<float>& values, const char* path) {
  FILE* fp = std::fopen(path, "wb");
  rm::io::PngSpec spec;
  spec.width = img.width, spec.height = img.height;
  rm::io::writePngTo(fileno(fp), spec, [&](int y, float* out) {
    std::memcpy(out, values.data() + size_t(y) * img.width * 3, sizeof(float) * img.width * 3);
  });
  std::fseek(fp, 0, SEEK_END);
  const long size = std::ftell(fp);
  std::fclose(fp);
  return static_cast<size_t>(size);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 9, first = 1;
  if (argc > 2 && std::strcmp(argv[1], "--runs") == 0) runs = std::atoi(argv[2]), first = 3;
  if (first >= argc || runs < 1) {
    std::fprintf(stderr, "usage: raymarch_png_bench [--runs N] IMAGE.png ...\n");
    return 2;
  }
  const std::string tmp = "/tmp/raymarch_png_bench_" + std::to_string(getpid()) + ".png";
  std::printf("%-28s %10s %10s %9s %11s %11s %7s\n", "image", "pixels", "before ms", "now ms",
              "before kB", "now kB", "speed-up");
  for (int i = first; i < argc; ++i) {
    Image img;
    if (!readRgb(argv[i], img)) {
      std::fprintf(stderr, "cannot read %s as a PNG\n", argv[i]);
      return 1;
    }
    std::vector<float> values(img.rgb.size());
    for (size_t k = 0; k < values.size(); ++k) values[k] = img.rgb[k] / 255.0f;
    std::vector<double> a, b;
    size_t sizeA = 0, sizeB = 0;
    for (int r = 0; r < runs; ++r) {  // alternated
      auto t0 = std::chrono::steady_clock::now();
      sizeA = encodeBefore(img, values, tmp.c_str());
      a.push_back(seconds(t0));
      t0 = std::chrono::steady_clock::now();
      sizeB = encodeRaymarch(img, values, tmp.c_str());
      b.push_back(seconds(t0));
    }
    // The same pixels: read back what raymarch wrote.
    Image back;
    const bool same = readRgb(tmp.c_str(), back) && back.rgb == img.rgb;
    std::printf("%-28s %10d %10.1f %9.1f %11.0f %11.0f %6.2fx%s\n", argv[i], img.width * img.height,
                median(a) * 1e3, median(b) * 1e3, sizeA / 1e3, sizeB / 1e3, median(a) / median(b),
                same ? "" : "  PIXELS DIFFER");
    if (!same) return 1;
  }
  std::remove(tmp.c_str());
  return 0;
}
