// Image-based lighting (environment.map) against independent references: the spherical-harmonic
// irradiance against brute-force integration of the map, the background against the map's texels
// looked up in double precision, a furnace test under a uniform map, and the loaders (OpenEXR,
// Radiance .hdr) and their errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <random>
#include <string>
#include <thread>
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

// Radiance .hdr files: a flat RGBE file written here, read back.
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

// Radiance .hdr files written here byte by byte: the header, then the texels as given.
using Rgbe = std::vector<std::array<unsigned char, 4>>;
const std::string kHdrHeader = "#?RADIANCE\n# test\nFORMAT=32-bit_rle_rgbe\n\n";

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string flatTexels(const Rgbe& texels) {
  std::string out;
  for (const auto& t : texels) out.append(reinterpret_cast<const char*>(t.data()), 4);
  return out;
}

// Run-length encoded scanlines (2, 2, width, then each channel as runs of equal bytes and
// one-byte literals), the way Radiance writes them.
std::string rleTexels(const Rgbe& texels, int width) {
  std::string out;
  for (size_t row = 0; row < texels.size(); row += width) {
    out += {2, 2, static_cast<char>(width >> 8), static_cast<char>(width & 255)};
    for (int c = 0; c < 4; ++c)
      for (int x = 0; x < width;) {
        int n = 1;
        while (x + n < width && n < 127 && texels[row + x + n][c] == texels[row + x][c]) ++n;
        if (n > 1)
          out += static_cast<char>(128 + n);
        else
          out += static_cast<char>(1);
        out += static_cast<char>(texels[row + x][c]);
        x += n;
      }
  }
  return out;
}

// A width x width/2 image of varied texels: bright, dim, black (exponent 0) and repeated ones.
Rgbe testTexels(int width) {
  Rgbe t;
  std::mt19937 rng(7);
  for (int i = 0; i < width * width / 2; ++i) {
    if (i % 3 == 2) {
      t.push_back(t.back());
      continue;
    }
    std::array<unsigned char, 4> p{
        static_cast<unsigned char>(rng() | 128), static_cast<unsigned char>(rng()),
        static_cast<unsigned char>(rng()), static_cast<unsigned char>(rng() % 5 == 0 ? 0 : rng())};
    t.push_back(p);
  }
  return t;
}

// What a texel means: each mantissa times 2^(exponent - 136), black for exponent 0.
float expected(const std::array<unsigned char, 4>& t, int c) {
  return t[3] == 0 ? 0.0f : static_cast<float>(std::ldexp(double(t[c]), t[3] - 136));
}

void expectTexels(const std::string& path, const Rgbe& texels, int width) {
  const auto map = rm::assets::loadEnvironmentMap(path);
  ASSERT_EQ(map->width, width);
  ASSERT_EQ(map->height, width / 2);
  for (size_t i = 0; i < texels.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(map->rgb()[3 * i + c], expected(texels[i], c)) << i;
}

// The error loading `path` gives ("<no error>" if none). The load runs on its own thread: one
// that does not finish within 10 s fails the test and ends the program rather than hang.
std::string hdrError(const std::string& path) {
  std::packaged_task<std::string()> task([path] {
    try {
      rm::assets::loadEnvironmentMap(path);
    } catch (const rm::assets::EnvironmentMapError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  });
  std::future<std::string> result = task.get_future();
  std::thread(std::move(task)).detach();
  if (result.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    ADD_FAILURE() << "loading " << path << " did not finish in 10 s";
    std::_Exit(1);
  }
  return result.get();
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(EnvironmentMap, RadianceFlatAndRunLengthFilesDecodeExactly) {
  const fs::path d = tempDir();
  const Rgbe texels = testTexels(16);
  writeBytes((d / "flat.hdr").string(), kHdrHeader + "-Y 8 +X 16\n" + flatTexels(texels));
  writeBytes((d / "rle.hdr").string(), kHdrHeader + "-Y 8 +X 16\n" + rleTexels(texels, 16));
  // No FORMAT line: Radiance's own default, 32-bit RGBE.
  writeBytes((d / "plain.hdr").string(), "#?RGBE\n\n-Y 2 +X 4\n" + flatTexels(testTexels(4)));
  expectTexels((d / "flat.hdr").string(), texels, 16);
  expectTexels((d / "rle.hdr").string(), texels, 16);
  expectTexels((d / "plain.hdr").string(), testTexels(4), 4);
  fs::remove_all(d);
}

TEST(EnvironmentMap, TruncatedRadianceFilesFailFast) {
  const fs::path d = tempDir();
  const Rgbe texels = testTexels(64);
  const std::string head = kHdrHeader + "-Y 32 +X 64\n";
  const std::string rle = rleTexels(texels, 64), flat = flatTexels(texels);
  for (size_t keep : {rle.size() - 1, rle.size() / 2, rle.size() / 2 + 3, size_t(5), size_t(0)}) {
    const std::string path = (d / ("rle" + std::to_string(keep) + ".hdr")).string();
    writeBytes(path, head + rle.substr(0, keep));
    EXPECT_HAS(hdrError(path), "': cut short");
  }
  writeBytes((d / "rle-end.hdr").string(), head + rle.substr(0, rle.size() - 1));
  EXPECT_HAS(hdrError((d / "rle-end.hdr").string()), "cut short at scanline 32 of 32");
  writeBytes((d / "flat.hdr").string(), head + flat.substr(0, flat.size() - 4 * 64 - 1));
  EXPECT_HAS(hdrError((d / "flat.hdr").string()), "cut short at scanline 31 of 32");
  // A literal of zero bytes never advances (a reader that accepts it loops at the end of file).
  std::string zero = head + rle;
  zero[head.size() + 4] = 0;
  writeBytes((d / "zero.hdr").string(), zero);
  EXPECT_HAS(hdrError((d / "zero.hdr").string()), "scanline 1 of 32: a run of no texels");
  // 91 bytes that claim to be 8192 x 4096, flat or run-length encoded: refused from the file's
  // size before anything is allocated or decoded.
  const std::string big = kHdrHeader + "-Y 4096 +X 8192\n";
  const std::string flatTiny = big + std::string(91 - big.size(), '\x80');
  const std::string rleTiny = big + "\x02\x02\x20" + std::string(91 - big.size() - 3, '\x00');
  writeBytes((d / "tiny.hdr").string(), flatTiny);
  writeBytes((d / "tiny-rle.hdr").string(), rleTiny);
  ASSERT_EQ(fs::file_size(d / "tiny.hdr"), 91u);
  ASSERT_EQ(fs::file_size(d / "tiny-rle.hdr"), 91u);
  const std::string texelBytes = std::to_string(91 - big.size()) + " bytes of texels";
  EXPECT_HAS(hdrError((d / "tiny.hdr").string()), "cut short at scanline 1 of 4096 (" + texelBytes);
  EXPECT_HAS(hdrError((d / "tiny-rle.hdr").string()), "cut short: " + texelBytes);
  // Far more bytes than the size declared.
  writeBytes((d / "long.hdr").string(), head + flat + std::string(1 << 20, '\x80'));
  EXPECT_HAS(hdrError((d / "long.hdr").string()), "far more than a 64 x 32 image can use");
  fs::remove_all(d);
}

TEST(EnvironmentMap, MalformedRadianceHeadersAreRefused) {
  const fs::path d = tempDir();
  const std::string texels = flatTexels(testTexels(4));
  auto error = [&](const std::string& bytes) {
    writeBytes((d / "bad.hdr").string(), bytes);
    return hdrError((d / "bad.hdr").string());
  };
  EXPECT_HAS(error("#?PNG\n\n-Y 2 +X 4\n" + texels), "not a Radiance HDR image");
  EXPECT_HAS(error("#?RADIANCE\n" + std::string(70000, 'x')), "the Radiance header has no end");
  EXPECT_HAS(error("#?RADIANCE\n\n\x01\x02garbage\n" + texels), "the resolution line '??garbage'");
  EXPECT_HAS(error("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 4\n" + texels),
             "pixel format '32-bit_rle_xyze' is not supported");
  EXPECT_HAS(error("#?RADIANCE\n\n+Y 2 +X 4\n" + texels), "is not '-Y height +X width'");
  EXPECT_HAS(error("#?RADIANCE\n\n-Y 2 +X 4 5\n" + texels), "is not '-Y height +X width'");
  EXPECT_HAS(error("#?RADIANCE\n\n-Y 2 +X -4\n" + texels), "is not '-Y height +X width'");
  for (const char* size :
       {"-Y 0 +X 0", "-Y 4096 +X 0", "-Y 99999999999 +X 4", "-Y 8192 +X 16384", "-Y 4 +X 4"})
    EXPECT_HAS(error(std::string("#?RADIANCE\n\n") + size + "\n" + texels),
               "declares a size no map can have");
  // Old-style run-length markers (a texel of 1, 1, 1) would be misread as a colour: refused.
  std::string old = "#?RADIANCE\n\n-Y 2 +X 4\n" + texels;
  old.replace(old.size() - 8, 3, "\x01\x01\x01");
  EXPECT_HAS(error(old), "scanline 2 of 2: old-style run-length encoding");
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
  // A name that is there but is no file says what it is (it once said "no such file").
  fs::create_directories(d / "maps.exr");
  EXPECT_NE(error("environment: {map: " + (d / "maps.exr").string() + "}\n" + base)
                .find("it is a directory"),
            std::string::npos);
  EXPECT_NE(error("environment: {map: /dev/zero}\n" + base).find("it is a device, not a file"),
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
  writeBytes((d / "cut.hdr").string(), kHdrHeader + "-Y 2 +X 4\n" + std::string(20, '\x80'));
  EXPECT_HAS(error("environment: {map: " + (d / "cut.hdr").string() + "}\n" + base),
             "s.yaml:1:20: error: environment.map: environment map '" + (d / "cut.hdr").string() +
                 "': cut short at scanline 2 of 2");
  EXPECT_NE(error("environment: {map: {intensity: 2}}\n" + base).find("expected a 'file'"),
            std::string::npos);
  fs::remove_all(d);
}

}  // namespace
