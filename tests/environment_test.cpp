// Image-based lighting (environment.map) against independent references: the spherical-harmonic
// irradiance against brute-force integration of the map, the background against the map's texels
// looked up in double precision, a furnace test under a uniform map, and the loaders (OpenEXR,
// Radiance .hdr) and their errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "assets/environment_map.h"
#include "backends/backends.h"
#include "core/twin_lanes.h"
#include "io/image_io.h"
#include "render/sample.h"
#include "scene/scene.h"

namespace fs = std::filesystem;

namespace {

constexpr double kPiD = 3.14159265358979323846;

void storeLanes(float v, float* out) { out[0] = v; }
void storeLanes(const rm::FloatPack& v, float* out) { v.store_aligned(out); }
void storeLanes(const rm::TwinPack& v, float* out) { v.store(out); }

fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("rm-env-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A map of w x (w / 2) texels whose radiance is f(direction) at each texel's centre.
template <class Fn>
std::vector<float> mapOf(int w, Fn f) {
  const int h = w / 2;
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      double x, y, z;
      rm::mapDirection((i + 0.5) / w, (j + 0.5) / h, 0.0, x, y, z);
      const rm::Vec3f c = f(x, y, z);
      float* o = &rgb[(static_cast<size_t>(j) * w + i) * 3];
      o[0] = c.x, o[1] = c.y, o[2] = c.z;
    }
  return rgb;
}

rm::Environment environmentWith(const rm::assets::EnvironmentMap& map,
                                float rotationDegrees = 0.0f) {
  rm::Environment e = rm::defaultEnvironment();
  e.mapAsset = map.texels->id;
  e.mapTexels = map.rgb();
  e.mapWidth = map.width;
  e.mapHeight = map.height;
  e.mapIntensity = 1.0f;
  e.mapRotationCos = std::cos(rotationDegrees * static_cast<float>(kPiD) / 180.0f);
  e.mapRotationSin = std::sin(rotationDegrees * static_cast<float>(kPiD) / 180.0f);
  std::memcpy(e.mapIrradiance, map.irradiance, sizeof map.irradiance);
  return e;
}

// The irradiance / pi at n of a map, by summing every texel's light times the clamped cosine.
rm::Vec3<double> bruteIrradiance(const rm::assets::EnvironmentMap& m, double nx, double ny,
                                 double nz) {
  rm::Vec3<double> acc(0.0);
  for (int j = 0; j < m.height; ++j) {
    const double v = (j + 0.5) / m.height;
    const double solid = std::sin(v * kPiD) * (kPiD / m.height) * (2.0 * kPiD / m.width);
    for (int i = 0; i < m.width; ++i) {
      double x, y, z;
      rm::mapDirection((i + 0.5) / m.width, v, 0.0, x, y, z);
      const double c = std::max(0.0, x * nx + y * ny + z * nz) * solid / kPiD;
      const float* t = &m.rgb()[(static_cast<size_t>(j) * m.width + i) * 3];
      acc = acc + rm::Vec3<double>(t[0] * c, t[1] * c, t[2] * c);
    }
  }
  return acc;
}

// A radiance of spherical-harmonic bands 0-2 (a quadratic in the direction) has its irradiance
// exactly in the nine coefficients: the renderer's against the brute-force integral, at random
// normals.
TEST(EnvironmentMap, TheIrradianceOfAQuadraticSkyIsExact) {
  const auto map = rm::assets::makeEnvironmentMap(
      256, 128, mapOf(256, [](double x, double y, double z) {
        return rm::Vec3f(static_cast<float>(1.0 + 0.6 * z + 0.3 * x * y),
                         static_cast<float>(0.8 - 0.4 * x + 0.2 * z * z),
                         static_cast<float>(0.5 + 0.5 * y * z + 0.3 * x * x));
      }));
  const rm::Environment e = environmentWith(*map);
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    double n[3] = {g(rng), g(rng), g(rng)};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c /= len;
    const rm::Vec3<double> want = bruteIrradiance(*map, n[0], n[1], n[2]);
    const rm::Vec3f got = rm::mapIrradiance<float>(
        e, rm::Vec3f(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])));
    worst = std::max(
        {worst, std::fabs(got.x - want.x), std::fabs(got.y - want.y), std::fabs(got.z - want.z)});
  }
  // The texel sums against the exact integral: well below 1e-3 at 256 x 128.
  EXPECT_LT(worst, 2e-3);
}

// Rays that escape show the map: a render of the sky alone against the texel that holds each
// pixel's direction, bilinear in double, rotated as the scene says.
TEST(EnvironmentMap, TheBackgroundIsTheMapAlongEachRay) {
  const fs::path d = tempDir();
  // Smooth colour bands in azimuth and height, so that bilinear lookups are well defined.
  const int w = 64, h = 32;
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float* o = &rgb[(static_cast<size_t>(j) * w + i) * 3];
      o[0] = static_cast<float>(i) / w, o[1] = static_cast<float>(j) / h;
      o[2] = 0.5f + 0.5f * std::sin(i * 0.3f);
    }
  std::vector<rm::io::Channel> ch(3);
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    ch[c].name = names[c];
    ch[c].data.resize(static_cast<size_t>(w) * h);
    for (size_t i = 0; i < ch[c].data.size(); ++i) ch[c].data[i] = rgb[i * 3 + c];
  }
  rm::io::writeExr((d / "bands.exr").string(), w, h, ch);
  const std::string scene =
      "render: {width: 48, height: 32, spp: 1, tone_map: none}\n"
      "camera: {position: [0, 0, 0], direction: [0.3, 1, 0.2], fov: 100}\n"
      "environment: {map: {file: " +
      (d / "bands.exr").string() +
      ", rotation: 30}}\n"
      "object: {sphere: {radius: 0.1}, translate: [0, 0, -50]}\n";
  const std::shared_ptr<const rm::CompiledScene> compiled =
      rm::compileScene(rm::parseScene(scene, "env-test"));
  ASSERT_NE(compiled->env.mapTexels, nullptr);
  const rm::RenderJob job = rm::wholeImageJob(compiled, {});
  rm::FilmRegion film = rm::filmFor(job);
  rm::makeRenderer(rm::Backend::Cpu, 2)->render(job, film);
  const double rot = 30.0 * kPiD / 180.0;
  int checked = 0;
  double worst = 0.0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      if (film.pixel(x, y).alpha > 0.0f) continue;
      const rm::Ray ray = rm::primaryRay(*compiled, x, y, 0);
      // Into the map's frame, then (u, v) and the bilinear lookup, in double.
      const double dx = ray.direction.x, dy = ray.direction.y, dz = ray.direction.z;
      const double mx = dx * std::cos(rot) + dy * std::sin(rot);
      const double my = dy * std::cos(rot) - dx * std::sin(rot);
      double u = 0.75 - std::atan2(my, mx) / (2.0 * kPiD);
      u -= std::floor(u);
      const double v = std::acos(std::max(-1.0, std::min(1.0, dz))) / kPiD;
      const double fx = u * w - 0.5, fy = v * h - 0.5;
      const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
      // Skip the seam and the poles, where the wrap or clamp is exercised by other lookups.
      if (x0 < 0 || x0 + 1 >= w || y0 < 0 || y0 + 1 >= h) continue;
      const double ax = fx - x0, ay = fy - y0;
      for (int c = 0; c < 3; ++c) {
        auto t = [&](int i, int j) { return rgb[(static_cast<size_t>(j) * w + i) * 3 + c]; };
        const double want = (t(x0, y0) * (1 - ax) + t(x0 + 1, y0) * ax) * (1 - ay) +
                            (t(x0, y0 + 1) * (1 - ax) + t(x0 + 1, y0 + 1) * ax) * ay;
        const rm::Vec3f got = film.pixel(x, y).color;
        worst = std::max(worst, std::fabs((c == 0 ? got.x : c == 1 ? got.y : got.z) - want));
      }
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 2e-3);
  fs::remove_all(d);
}

// At every texel's centre (its direction from mapDirection, the layout's definition) the lookup
// is that texel, on the azimuth seam and in the rows at the poles too, for every lane type; a
// direction that is not finite gives a colour that is not finite (counted and drawn black by the
// film), never a read outside the map.
template <class F>
void lookUpAtTexelCentres() {
  const int w = 32, h = 16;
  std::vector<float> rgb(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>((i * 7919) % 1000) / 100.0f;
  const auto map = rm::assets::makeEnvironmentMap(w, h, rgb);
  for (float rotation : {0.0f, 75.0f}) {
    const rm::Environment e = environmentWith(*map, rotation);
    double worst = 0.0;
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        double x, y, z;
        rm::mapDirection((i + 0.5) / w, (j + 0.5) / h, rotation * kPiD / 180.0, x, y, z);
        const rm::Vec3<F> got =
            rm::mapRadiance<F>(e, rm::Vec3<F>(F(static_cast<float>(x)), F(static_cast<float>(y)),
                                              F(static_cast<float>(z))));
        alignas(64) float out[3][64];
        storeLanes(got.x, out[0]), storeLanes(got.y, out[1]);
        storeLanes(got.z, out[2]);
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, static_cast<double>(std::fabs(
                                      out[c][0] - rgb[(static_cast<size_t>(j) * w + i) * 3 + c])));
      }
    EXPECT_LT(worst, 2e-3) << "rotation " << rotation;
    const rm::Vec3<F> bad = rm::mapRadiance<F>(e, rm::Vec3<F>(F(NAN), F(0.0f), F(1.0f)));
    alignas(64) float out[64];
    storeLanes(bad.x, out);
    EXPECT_FALSE(std::isfinite(out[0]));
  }
}

TEST(EnvironmentMap, TheLookupAtEveryTexelCentreIsThatTexel) {
  lookUpAtTexelCentres<float>();
  lookUpAtTexelCentres<rm::FloatPack>();
  lookUpAtTexelCentres<rm::TwinPack>();
}

// A white diffuse sphere under a uniform map of radiance 0.7 shows 0.7 wherever it faces the
// map (its ambient light is the map's irradiance), in the direct mode and path traced.
TEST(EnvironmentMap, AUniformMapLightsADiffuseSphereByItsRadiance) {
  const fs::path d = tempDir();
  const int w = 128, h = 64;
  std::vector<rm::io::Channel> ch = {{"R", std::vector<float>(w * h, 0.7f)},
                                     {"G", std::vector<float>(w * h, 0.7f)},
                                     {"B", std::vector<float>(w * h, 0.7f)}};
  rm::io::writeExr((d / "grey.exr").string(), w, h, ch);
  for (const char* integrator : {"direct", "path"}) {
    SCOPED_TRACE(integrator);
    const std::string scene = std::string("render: {width: 24, height: 24, spp: 1, tone_map: ") +
                              "none, integrator: " + integrator +
                              "}\n"
                              "camera: {position: [0, -4, 0], target: [0, 0, 0], fov: 30}\n"
                              "lights: []\n"
                              "environment: {map: " +
                              (d / "grey.exr").string() +
                              "}\n"
                              "materials: {white: {color: [1, 1, 1], specular: 0}}\n"
                              "object: {sphere: {radius: 1}, material: white}\n";
    const std::shared_ptr<const rm::CompiledScene> compiled =
        rm::compileScene(rm::parseScene(scene, "env-test"));
    EXPECT_EQ(compiled->env.ambient.x, 0.0f) << "a map replaces the default ambient light";
    const rm::RenderJob job = rm::wholeImageJob(compiled, {});
    rm::FilmRegion film = rm::filmFor(job);
    rm::makeRenderer(rm::Backend::Cpu, 2)->render(job, film);
    double worst = 0.0;
    for (int y = 0; y < film.height(); ++y)
      for (int x = 0; x < film.width(); ++x)
        worst = std::max(worst, std::fabs(film.pixel(x, y).color.x - 0.7));
    EXPECT_LT(worst, 2e-3);
  }
  fs::remove_all(d);
}

// Radiance .hdr files (stb_image): a flat RGBE file written here, read back.
TEST(EnvironmentMap, ReadsRadianceHdrFiles) {
  const fs::path d = tempDir();
  const std::string path = (d / "sky.hdr").string();
  {
    std::ofstream f(path, std::ios::binary);
    f << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n";
    // RGBE of 0.5 (mantissa 128, exponent 128: 128 / 256 * 2^0) and 2.0 (128, 130).
    for (int i = 0; i < 8; ++i) {
      const unsigned char px[4] = {128, 128, 128, static_cast<unsigned char>(i < 4 ? 128 : 130)};
      f.write(reinterpret_cast<const char*>(px), 4);
    }
  }
  const auto map = rm::assets::loadEnvironmentMap(path);
  ASSERT_EQ(map->width, 4);
  ASSERT_EQ(map->height, 2);
  EXPECT_NEAR(map->rgb()[0], 0.5, 0.01);
  EXPECT_NEAR(map->rgb()[4 * 3], 2.0, 0.04);
  fs::remove_all(d);
}

// Bad maps are reported at the scene's line and column, naming the file and the trouble.
TEST(EnvironmentMap, BadMapsAreReportedWhereTheSceneNamesThem) {
  const fs::path d = tempDir();
  auto error = [](const std::string& text) {
    try {
      rm::parseScene(text, "s.yaml");
    } catch (const rm::SceneError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  const std::string base = "object: {sphere: {}}\n";
  EXPECT_NE(error("environment: {map: " + (d / "none.exr").string() + "}\n" + base)
                .find("s.yaml:1:20: error: environment.map: environment map '"),
            std::string::npos);
  EXPECT_NE(
      error("environment: {map: " + (d / "none.exr").string() + "}\n" + base).find("no such file"),
      std::string::npos);
  std::ofstream((d / "sky.png").string()) << "not a map";
  EXPECT_NE(error("environment: {map: " + (d / "sky.png").string() + "}\n" + base)
                .find("unknown image type '.png' (expected .exr or .hdr)"),
            std::string::npos);
  rm::io::writeExr((d / "square.exr").string(), 4, 4,
                   {{"R", std::vector<float>(16, 1.0f)},
                    {"G", std::vector<float>(16, 1.0f)},
                    {"B", std::vector<float>(16, 1.0f)}});
  EXPECT_NE(error("environment: {map: " + (d / "square.exr").string() + "}\n" + base)
                .find("twice as wide as high"),
            std::string::npos);
  EXPECT_NE(error("environment: {map: {intensity: 2}}\n" + base).find("expected a 'file'"),
            std::string::npos);
  fs::remove_all(d);
}

}  // namespace
