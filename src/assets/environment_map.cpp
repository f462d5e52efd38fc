#include "assets/environment_map.h"

#include <ImfArray.h>
#include <ImfRgbaFile.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "assets/radiance_hdr.h"
#include "render/environment.h"

namespace rm::assets {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<float> readExrRgb(const std::string& path, int& w, int& h) {
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i dw = file.dataWindow();
    w = dw.max.x - dw.min.x + 1;
    h = dw.max.y - dw.min.y + 1;
    if (w < 2 || h < 1 || w > kMaxEnvironmentWidth || h > kMaxEnvironmentWidth)
      throw EnvironmentMapError("environment map '" + path + "': " + std::to_string(w) + " x " +
                                std::to_string(h) + " is not a size a map can have");
    Imf::Array2D<Imf::Rgba> px(h, w);
    file.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * w, 1, static_cast<size_t>(w));
    file.readPixels(dw.min.y, dw.max.y);
    std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float* o = &rgb[(static_cast<size_t>(y) * w + x) * 3];
        o[0] = px[y][x].r, o[1] = px[y][x].g, o[2] = px[y][x].b;
      }
    return rgb;
  } catch (const EnvironmentMapError&) {
    throw;
  } catch (const std::exception& e) {
    throw EnvironmentMapError("environment map '" + path + "': " + e.what());
  }
}

}  // namespace

std::shared_ptr<const EnvironmentMap> makeEnvironmentMap(int width, int height,
                                                         std::vector<float> rgb) {
  if (width < 2 || height < 1 || width > kMaxEnvironmentWidth || width != 2 * height)
    throw EnvironmentMapError(
        "an environment map is an equirectangular image twice as wide as "
        "high, at most " +
        std::to_string(kMaxEnvironmentWidth) + " wide; this one is " + std::to_string(width) +
        " x " + std::to_string(height));
  if (rgb.size() != static_cast<size_t>(width) * height * 3)
    throw EnvironmentMapError("environment map: " + std::to_string(rgb.size()) + " values for a " +
                              std::to_string(width) + " x " + std::to_string(height) +
                              " RGB image");
  size_t bad = 0;
  for (float& v : rgb)
    if (!std::isfinite(v) || v < 0.0f) v = 0.0f, ++bad;
  if (bad > 0)
    throw EnvironmentMapError("environment map: " + std::to_string(bad) +
                              " values are negative or not finite");
  auto map = std::make_shared<EnvironmentMap>();
  map->width = width;
  map->height = height;
  map->texels = keepTexels(width, height, 3, std::move(rgb));
  projectIrradiance(map->rgb(), width, height, map->irradiance);
  return map;
}

std::shared_ptr<const EnvironmentMap> loadEnvironmentMap(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const EnvironmentMap>> cache;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    const auto st = std::filesystem::status(path, ec);
    const char* what = !std::filesystem::exists(st)             ? "no such file"
                       : std::filesystem::is_directory(st)      ? "it is a directory"
                       : std::filesystem::is_fifo(st)           ? "it is a named pipe, not a file"
                       : std::filesystem::is_character_file(st) ? "it is a device, not a file"
                                                                : "it is not a regular file";
    throw EnvironmentMapError("environment map '" + path + "': " + what);
  }
  const std::string key =
      std::filesystem::weakly_canonical(path, ec).string() + "|" +
      std::to_string(std::filesystem::last_write_time(path, ec).time_since_epoch().count());
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const std::string ext = lowerExtension(path);
  int w = 0, h = 0;
  std::vector<float> rgb;
  if (ext == ".exr") {
    rgb = readExrRgb(path, w, h);
  } else if (ext == ".hdr") {
    rgb = readRadianceHdr(path, w, h);
  } else {
    throw EnvironmentMapError("environment map '" + path + "': unknown image type '" + ext +
                              "' (expected .exr or .hdr)");
  }
  try {
    auto map = makeEnvironmentMap(w, h, std::move(rgb));
    cache[key] = map;
    return map;
  } catch (const EnvironmentMapError& e) {
    throw EnvironmentMapError("'" + path + "': " + e.what());
  }
}

}  // namespace rm::assets
