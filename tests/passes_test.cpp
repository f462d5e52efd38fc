// Tests of the passes for compositing (render.passes): the beauty image is the sum of its light
// passes on every example, passes leave the image as it is and agree between renderers, and the
// passes themselves against closed forms: the position of a sphere's hits against ray-sphere
// intersection, its diffuse pass against Lambert's law, a floor's shadow pass against the
// shadow ray's intersection with the sphere that casts it.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "io/image_output.h"
#include "render/sample.h"
#include "scene/scene.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

using Vec3d = rm::Vec3<double>;
double at(const Vec3d& v, int i) { return i == 0 ? v.x : i == 1 ? v.y : v.z; }

rm::FilmRegion renderScene(const std::shared_ptr<const rm::CompiledScene>& scene,
                           rm::Backend backend, rm::SampleRange samples = {}) {
  rm::RenderJob job = rm::wholeImageJob(scene, {});
  job.samples = samples;
  rm::FilmRegion film = rm::filmFor(job);
  rm::makeRenderer(backend, 2)->render(job, film);
  return film;
}

using rm::test::exampleNames;

// An example at 32 x 24, with at most 3 samples a pixel, with or without passes.
std::shared_ptr<rm::CompiledScene> smallExample(const std::string& name, bool passes) {
  rm::Scene sc = rm::test::smallExampleScene(name, 32, 24, 3);
  sc.settings.passes = passes ? 1 : 0;
  return rm::compileScene(sc);
}

Vec3d meanOf(const double (&sum)[3], float weight) {
  return Vec3d(sum[0] / weight, sum[1] / weight, sum[2] / weight);
}

// The light passes that make up the beauty image (all but shadow, the last).
Vec3d beautyFromPasses(const rm::PassPixel& q, float weight) {
  Vec3d s(0.0);
  for (int k = 0; k < rm::kLightPasses - 1; ++k) s = s + meanOf(q.light[k], weight);
  return s;
}

// Every example, both CPU renderers: the mean colour against the sum of the mean light passes.
TEST(Passes, TheBeautyImageIsTheSumOfItsLightPassesOnEveryExample) {
  for (const std::string& name : exampleNames()) {
    SCOPED_TRACE(name);
    const auto scene = smallExample(name, true);
    for (rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar}) {
      const rm::FilmRegion film = renderScene(scene, b);
      ASSERT_TRUE(film.hasPasses());
      int bad = 0;
      double lit = 0.0;
      for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
          const rm::FilmPixel& p = film.at(x, y);
          const rm::PassPixel& q = film.passAt(x, y);
          const Vec3d c = meanOf(p.color, p.weight), s = beautyFromPasses(q, p.weight);
          for (int i = 0; i < 3; ++i)
            if (std::fabs(at(c, i) - at(s, i)) > 1e-5 + 2e-5 * std::fabs(at(c, i))) ++bad;
          lit += meanOf(q.light[0], p.weight).x + meanOf(q.light[2], p.weight).x;
          EXPECT_GE(q.ao, 0.0);
          EXPECT_LE(q.ao, p.weight * (1.0 + 1e-6));
        }
      EXPECT_EQ(bad, 0) << "pixel channels whose colour is not the sum of the light passes";
      EXPECT_GT(lit, 0.0) << "no diffuse or ambient light anywhere";
    }
  }
}

// Passes change nothing in the image; both renderers keep the same passes, bit for bit; and the
// passes of two sample ranges merge into those of the whole range.
TEST(Passes, LeaveTheImageUnchangedAndAgreeBetweenRenderers) {
  for (const char* name : {"materials", "glow_fog", "shadows", "depth_of_field", "mandelbulb"}) {
    SCOPED_TRACE(name);
    const auto with = smallExample(name, true), without = smallExample(name, false);
    const rm::FilmRegion packet = renderScene(with, rm::Backend::Cpu);
    const rm::FilmRegion scalar = renderScene(with, rm::Backend::CpuScalar);
    const rm::FilmRegion plain = renderScene(without, rm::Backend::Cpu);
    EXPECT_FALSE(plain.hasPasses());
    const int spp = with->settings.spp;
    rm::FilmRegion split = renderScene(with, rm::Backend::Cpu, {0, 1});
    if (spp > 1) split.merge(renderScene(with, rm::Backend::Cpu, {1, spp}));
    int image = 0, renderers = 0, merged = 0;
    for (int y = 0; y < packet.height(); ++y)
      for (int x = 0; x < packet.width(); ++x) {
        image += std::memcmp(&packet.at(x, y), &plain.at(x, y), sizeof(rm::FilmPixel)) != 0;
        image += std::memcmp(&scalar.at(x, y), &plain.at(x, y), sizeof(rm::FilmPixel)) != 0;
        renderers +=
            std::memcmp(&packet.passAt(x, y), &scalar.passAt(x, y), sizeof(rm::PassPixel)) != 0;
        merged +=
            std::memcmp(&packet.passAt(x, y), &split.passAt(x, y), sizeof(rm::PassPixel)) != 0;
      }
    EXPECT_EQ(image, 0) << "film pixels that passes changed";
    EXPECT_EQ(renderers, 0) << "pass pixels that differ between cpu and cpu-scalar";
    EXPECT_EQ(merged, 0) << "pass pixels whose sample ranges do not merge into the whole";
  }
}

// The effects' passes are where the effects are: glow in emission, fog in fog, reflections in
// reflection, the sky in background, highlights in specular.
TEST(Passes, EachEffectLandsInItsPass) {
  auto total = [](const rm::FilmRegion& f, int pass) {
    double s = 0.0;
    for (int y = 0; y < f.height(); ++y)
      for (int x = 0; x < f.width(); ++x) {
        const Vec3d v = meanOf(f.passAt(x, y).light[pass], f.at(x, y).weight);
        s += v.x + v.y + v.z;
      }
    return s;
  };
  const rm::FilmRegion glow = renderScene(smallExample("glow_fog", true), rm::Backend::Cpu);
  EXPECT_GT(total(glow, 4), 0.3) << "emission";
  EXPECT_GT(total(glow, 6), 1.0) << "fog";
  const rm::FilmRegion mat = renderScene(smallExample("materials", true), rm::Backend::Cpu);
  EXPECT_GT(total(mat, 1), 1.0) << "specular";
  EXPECT_GT(total(mat, 3), 1.0) << "reflection";
  EXPECT_GT(total(mat, 5), 1.0) << "background";
  EXPECT_EQ(total(mat, 4), 0.0) << "emission without glow";
  EXPECT_EQ(total(mat, 6), 0.0) << "fog without fog";
  const rm::FilmRegion shadows = renderScene(smallExample("shadows", true), rm::Backend::Cpu);
  EXPECT_GT(total(shadows, 7), 1.0) << "shadow";
}

std::shared_ptr<rm::CompiledScene> compile(const std::string& text) {
  return rm::compileScene(rm::parseScene(text, "passes-test"));
}

// The ray (o, d) against the sphere |p - c| = r: the nearest positive t, or -1.
double raySphere(const Vec3d& o, const Vec3d& d, const Vec3d& c, double r) {
  const Vec3d oc = o - c;
  const double b = dot(oc, d), q = dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0.0) return -1.0;
  const double t = -b - std::sqrt(disc);
  return t > 0.0 ? t : -b + std::sqrt(disc);
}

Vec3d toDouble(const rm::Vec3f& v) { return Vec3d(v.x, v.y, v.z); }

// A lone sphere under a directional light: its hits lie where the camera rays meet the sphere,
// and its diffuse pass is albedo * radiance * max(n.l, 0) with n the sphere's own normal there.
TEST(Passes, ASpheresPositionAndDiffusePassesAreTheClosedForms) {
  const auto scene = compile(
      "render: {width: 64, height: 48, spp: 1, passes: true, epsilon_mode: absolute, epsilon: "
      "1e-5, "
      "normal_epsilon: 1e-3}\n"
      "camera: {position: [0, -4, 1], target: [0, 0, 0], fov: 40}\n"
      "lights: [{type: directional, direction: [-0.5, -0.7, 0.6], color: [1, 0.9, 0.8], "
      "intensity: 1.5, shadows: none}]\n"
      "environment: {ambient: [0, 0, 0], ambient_occlusion: {strength: 0}}\n"
      "materials: {ball: {color: [0.7, 0.5, 0.3], specular: 0}}\n"
      "object: {sphere: {radius: 1}, material: ball}\n");
  const rm::FilmRegion film = renderScene(scene, rm::Backend::Cpu);
  const rm::Light& light = scene->lights[0];
  const Vec3d l = toDouble(light.vector), radiance = toDouble(light.radiance);
  const Vec3d albedo(0.7, 0.5, 0.3);
  int hits = 0, misses = 0;
  double worstPosition = 0.0, worstDiffuse = 0.0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const rm::Ray ray = rm::primaryRay(*scene, x, y, 0);
      const Vec3d o = toDouble(ray.origin), d = toDouble(ray.direction);
      const double t = raySphere(o, d, Vec3d(0.0), 1.0);
      const rm::PassPixel& q = film.passAt(x, y);
      const Vec3d p(q.position[0], q.position[1], q.position[2]);
      if (t < 0.0) {
        // The sky: no material, no position, no light but the background.
        EXPECT_EQ(q.material, -1.0f);
        misses += q.light[5][0] > 0.0;
        continue;
      }
      // Grazing rays stop where the threshold meets the silhouette: skip the rim.
      const Vec3d exact = o + d * t, n = exact;
      if (-dot(n, d) < 0.15) continue;
      ++hits;
      EXPECT_EQ(q.material, 1.0f) << "pixel " << x << ", " << y;
      worstPosition = std::max(worstPosition, length(p - exact));
      const double ndl = std::max(dot(n, l), 0.0);
      for (int i = 0; i < 3; ++i)
        worstDiffuse = std::max(worstDiffuse,
                                std::fabs(q.light[0][i] - at(albedo, i) * at(radiance, i) * ndl));
      EXPECT_EQ(q.light[1][0], 0.0) << "specular without specular";
    }
  EXPECT_GT(hits, 400);
  EXPECT_GT(misses, 400);
  // The hit threshold is 1e-5: a ray stops within it of the surface.
  EXPECT_LT(worstPosition, 1e-4);
  EXPECT_LT(worstDiffuse, 1e-3);
}

// A sphere over a floor under a hard-shadowing light: on the floor, the shadow pass holds the
// light exactly where the shadow ray toward the light meets the sphere, the diffuse pass
// everywhere else; the material ID tells the floor from the sphere.
TEST(Passes, AFloorsShadowPassIsWhereTheSphereBlocksTheLight) {
  const auto scene = compile(
      "render: {width: 80, height: 60, spp: 1, passes: true, epsilon_mode: absolute, epsilon: "
      "1e-5}\n"
      "camera: {position: [0, -5, 3], target: [0, 0, 0], fov: 45}\n"
      "lights: [{type: directional, direction: [0.4, -0.3, 1], intensity: 1, shadows: hard}]\n"
      "environment: {ambient: [0, 0, 0], ambient_occlusion: {strength: 0}}\n"
      "materials:\n"
      "  floor: {color: [0.6, 0.6, 0.6], specular: 0}\n"
      "  ball: {color: [0.8, 0.2, 0.2], specular: 0}\n"
      "objects:\n"
      "  - {plane: {normal: [0, 0, 1], offset: 0}, material: floor}\n"
      "  - {sphere: {radius: 0.8}, translate: [0, 0, 1], material: ball}\n");
  const rm::FilmRegion film = renderScene(scene, rm::Backend::Cpu);
  const Vec3d l = toDouble(scene->lights[0].vector);
  const Vec3d c(0.0, 0.0, 1.0);
  const double unshadowed = 0.6 * scene->lights[0].radiance.x * l.z;  // floor normal: +z
  int shadowed = 0, open = 0, wrong = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const rm::PassPixel& q = film.passAt(x, y);
      const Vec3d p(q.position[0], q.position[1], q.position[2]);
      if (q.material != 1.0f) {
        if (q.material == 2.0f) {
          EXPECT_NEAR(length(p - c), 0.8, 1e-4);
        }
        continue;
      }
      EXPECT_NEAR(p.z, 0.0, 1e-4);
      // How close the shadow ray passes the sphere's centre, against its radius: skip the pixels
      // at the shadow's edge, which the shadow ray's threshold moves.
      const Vec3d oc = c - p;
      const double along = dot(oc, l);
      const double miss = length(oc - l * along);
      if (std::fabs(miss - 0.8) < 0.03) continue;
      const bool blocked = along > 0.0 && miss < 0.8;
      const double shadow = q.light[7][0], diffuse = q.light[0][0];
      if (blocked) {
        ++shadowed;
        wrong += std::fabs(shadow - unshadowed) > 1e-3 || diffuse > 1e-6;
      } else {
        ++open;
        wrong += std::fabs(diffuse - unshadowed) > 1e-3 || shadow > 1e-6;
      }
    }
  EXPECT_GT(shadowed, 60);
  EXPECT_GT(open, 500);
  EXPECT_EQ(wrong, 0);
}

// The EXR file: every pass channel, and R, G, B the sum of the light passes as written (the
// linear display transform applied to each).
TEST(Passes, TheExrHoldsEveryPassAndTheySumToTheBeauty) {
  rm::Scene sc =
      rm::test::shrunk(rm::loadScene(rm::test::examplePath("glow_fog").string()), 24, 16, 2);
  sc.settings.passes = 1;
  sc.settings.exposure = 1.7f;
  const std::shared_ptr<const rm::CompiledScene> scene = rm::compileScene(sc);
  const rm::FilmRegion film = renderScene(scene, rm::Backend::Cpu);
  const fs::path dir = fs::temp_directory_path() / ("rm-passes-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "passes.exr").string();
  rm::io::ImageOptions io;
  io.display = rm::displayOf(scene->settings);
  rm::io::writeImage(path, film, io);
  Imf::InputFile file(path.c_str());
  const int w = film.width(), h = film.height();
  std::vector<std::vector<float>> ch;
  Imf::FrameBuffer fb;
  const std::vector<std::string>& names = rm::io::exrChannelNames(true);
  ch.resize(names.size(), std::vector<float>(static_cast<size_t>(w) * h));
  for (size_t i = 0; i < names.size(); ++i) {
    ASSERT_NE(file.header().channels().findChannel(names[i].c_str()), nullptr) << names[i];
    fb.insert(names[i].c_str(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ch[i].data()),
                                           sizeof(float), sizeof(float) * w));
  }
  file.setFrameBuffer(fb);
  file.readPixels(0, h - 1);
  auto channel = [&](const std::string& n) {
    return ch[std::find(names.begin(), names.end(), n) - names.begin()];
  };
  int bad = 0;
  for (size_t i = 0; i < ch[0].size(); ++i)
    for (const char* c : {"R", "G", "B"}) {
      double sum = 0.0;
      for (int k = 0; k < rm::kLightPasses - 1; ++k)
        sum += channel(std::string(rm::io::kLightPassNames[k]) + "." + c)[i];
      const double v = channel(c)[i];
      bad += std::fabs(sum - v) > 1e-5 + 1e-4 * std::fabs(v);
    }
  EXPECT_EQ(bad, 0);
  fs::remove_all(dir);
}

TEST(Passes, TheSceneKeyIsReadAndCheckedAndOffByDefault) {
  const std::string base = "object: {sphere: {radius: 1}}\n";
  EXPECT_EQ(rm::parseScene(base, "t").settings.passes, 0);
  EXPECT_EQ(rm::parseScene("render: {passes: true}\n" + base, "t").settings.passes, 1);
  EXPECT_EQ(rm::parseScene("render: {passes: false}\n" + base, "t").settings.passes, 0);
  try {
    rm::parseScene("render: {passes: some}\n" + base, "t.yaml");
    ADD_FAILURE() << "no error for passes: some";
  } catch (const rm::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:1:18"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("render.passes"), std::string::npos) << e.what();
  }
}

}  // namespace
