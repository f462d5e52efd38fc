// Tests of the lighting effects against independent references: height fog against numerical
// integration of its density, the physically based material against the Cook-Torrance formula
// written out in double precision, mirror reflections against the mirror image rendered
// directly, and glow's halo. Soft shadows are render_test.cpp's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

#include "backends/backends.h"
#include "render/sample.h"
#include "scene/scene.h"

namespace {

std::shared_ptr<rm::CompiledScene> compile(const std::string& text) {
  return rm::compileScene(rm::parseScene(text, "effects-test"));
}

rm::FilmRegion renderScene(const std::shared_ptr<const rm::CompiledScene>& scene,
                           rm::Backend backend = rm::Backend::Cpu) {
  const rm::RenderJob job = rm::wholeImageJob(scene, {});
  rm::FilmRegion film = rm::filmFor(job);
  rm::makeRenderer(backend, 2)->render(job, film);
  return film;
}

// Height fog: the extinction along a segment, against a midpoint rule over the density
// fogDensity * exp(-falloff (z - height)).
TEST(Fog, HeightFogIsTheIntegralOfItsDensity) {
  rm::Environment e = rm::defaultEnvironment();
  e.fogDensity = 0.3f;
  e.fogFalloff = 1.7f;
  e.fogHeight = 0.4f;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    double d[3] = {u(rng), u(rng), u(rng) * (i % 10 == 0 ? 1e-6 : 1.0)};  // some level rays
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& c : d) c /= len;
    const double o[3] = {u(rng) * 3, u(rng) * 3, u(rng) * 2};
    const double t0 = (u(rng) + 1.0) * 0.5, t1 = t0 + (u(rng) + 1.0) * 4.0;
    constexpr int kSteps = 20000;
    double tau = 0.0;
    for (int k = 0; k < kSteps; ++k) {
      const double t = t0 + (t1 - t0) * (k + 0.5) / kSteps;
      tau += e.fogDensity * std::exp(-e.fogFalloff * (o[2] + d[2] * t - e.fogHeight)) * (t1 - t0) /
             kSteps;
    }
    const double ref = 1.0 - std::exp(-tau);
    const float got = rm::fogAmount<float>(e, rm::Vec3f(float(o[0]), float(o[1]), float(o[2])),
                                           rm::Vec3f(float(d[0]), float(d[1]), float(d[2])),
                                           float(t0), float(t1));
    worst = std::max(worst, std::fabs(got - ref));
  }
  EXPECT_LT(worst, 2e-4);
  // Uniform fog: 1 - e^(-density length).
  e.fogFalloff = 0.0f;
  EXPECT_NEAR(rm::fogAmount<float>(e, rm::Vec3f(0.0f), rm::Vec3f(0.0f, 0.0f, 1.0f), 1.0f, 3.0f),
              1.0 - std::exp(-0.6), 1e-6);
}

// The pbr material's direct light against Cook-Torrance with GGX, Smith-Schlick visibility and
// Schlick's Fresnel, evaluated here in double precision, for random materials and directions.
TEST(PbrMaterial, DirectLightIsCookTorrance) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto unit = [&] {
    double v[3];
    for (;;) {
      for (double& c : v) c = u(rng) * 2.0 - 1.0;
      const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (l > 0.1 && l < 1.0) {
        for (double& c : v) c /= l;
        return rm::Vec3f(float(v[0]), float(v[1]), float(v[2]));
      }
    }
  };
  double worst = 0.0;
  int tested = 0;
  for (int i = 0; i < 2000; ++i) {
    rm::Material mt = rm::defaultMaterial();
    mt.model = rm::ShadingModel::Pbr;
    mt.metallic = float(u(rng) < 0.3 ? 1.0 : u(rng));
    mt.roughness = float(0.2 + 0.8 * u(rng));
    for (int c = 0; c < 3; ++c) mt.color[c] = float(u(rng));
    rm::Light light{};
    light.type = rm::LightType::Directional;
    light.vector = unit();
    light.radiance = rm::Vec3f(1.0f, 0.5f, 2.0f);
    light.angularRadius = 0.0f;
    rm::SurfacePoint<float> sp{};
    sp.normal = unit();
    const rm::Vec3f rd = unit();
    const double nl = rm::dot(sp.normal, light.vector), nv = -rm::dot(sp.normal, rd);
    if (nl < 0.05 || nv < 0.05) continue;
    ++tested;
    rm::Program prog{};
    prog.numMaterials = 1;
    prog.materials[0] = mt;
    sp.material = rm::materialAt<float>(prog, 0.0f, rm::SurfaceInfo<float>{}, rm::Vec3f(0.0f));
    const rm::LightSample<float> ls = rm::lightSample(light, sp, rd, 100.0f, true, 0);
    // The reference.
    const rm::Vec3f hf = rm::normalize(light.vector - rd);
    const double h[3] = {hf.x, hf.y, hf.z};
    const double n[3] = {sp.normal.x, sp.normal.y, sp.normal.z};
    const double nh = n[0] * h[0] + n[1] * h[1] + n[2] * h[2];
    const double vh = light.vector.x * h[0] + light.vector.y * h[1] + light.vector.z * h[2];
    const double a = double(mt.roughness) * mt.roughness, a2 = a * a;
    const double D = a2 / (M_PI * std::pow(nh * nh * (a2 - 1.0) + 1.0, 2.0));
    const double k = std::pow(mt.roughness + 1.0, 2.0) / 8.0;
    const double G = nl / (nl * (1 - k) + k) * nv / (nv * (1 - k) + k);
    const double radiance[3] = {1.0, 0.5, 2.0};
    const float got[3] = {ls.contribution.x, ls.contribution.y, ls.contribution.z};
    for (int c = 0; c < 3; ++c) {
      const double f0 = 0.04 * (1.0 - mt.metallic) + mt.color[c] * mt.metallic;
      const double F = f0 + (1.0 - f0) * std::pow(1.0 - vh, 5.0);
      const double spec = D * G * F / (4.0 * nl * nv);
      const double diffuse = (1.0 - F) * (1.0 - mt.metallic) * mt.color[c] / M_PI;
      // Radiance is given as irradiance / pi (a white Lambert surface facing the light: 1).
      const double ref = M_PI * (diffuse + spec) * nl * radiance[c];
      worst = std::max(worst, std::fabs(got[c] - ref) / std::max(ref, 1.0));
    }
  }
  EXPECT_GT(tested, 400);
  EXPECT_LT(worst, 1e-4);
}

// At normal incidence a smooth dielectric reflects 4 %, at grazing incidence nearly everything;
// a metal reflects its colour.
TEST(PbrMaterial, ReflectionsAreFresnelWeighted) {
  const rm::Vec3f f0(0.04f);
  EXPECT_NEAR(rm::environmentBrdf(f0, 0.0f, 1.0f).x, 0.04, 0.01);
  EXPECT_GT(rm::environmentBrdf(f0, 0.0f, 0.02f).x, 0.8);
  const rm::Vec3f gold(1.0f, 0.7f, 0.3f);
  const rm::Vec3f g = rm::environmentBrdf(gold, 0.0f, 1.0f);
  EXPECT_NEAR(g.x, 1.0, 0.05);
  EXPECT_NEAR(g.z, 0.3, 0.05);
  // Rough surfaces reflect less at grazing angles (their lobe's Fresnel gain is shadowed).
  EXPECT_LT(rm::environmentBrdf(f0, 1.0f, 0.05f).x, rm::environmentBrdf(f0, 0.0f, 0.05f).x);
}

// A perfect mirror floor under a sphere shows the sphere's mirror image: the image equals that
// of the scene without the floor and with the sphere mirrored below it (ambient light only and a
// uniform sky, so the mirrored sphere is lit as the real one).
TEST(Reflections, AMirrorFloorShowsTheMirrorImage) {
  const std::string common =
      "render: {width: 96, height: 72, spp: 1, bounces: 1, tone_map: none, gamma: 1}\n"
      "camera: {position: [0, -4, 0.6], target: [0, 0, 0.2], fov: 50}\n"
      "lights: []\n"
      "environment: {zenith: [0.3, 0.3, 0.3], horizon: [0.3, 0.3, 0.3], ground: [0.3, 0.3, "
      "0.3], ambient: [1, 1, 1]}\n"
      "materials:\n"
      "  ball: {color: [0.9, 0.2, 0.1], specular: 0}\n"
      "  mirror: {color: [0, 0, 0], specular: 0, reflection: 1}\n";
  const auto mirrored = compile(common +
                                "objects:\n"
                                "  - {plane: {normal: [0, 0, 1], offset: 0}, material: mirror}\n"
                                "  - {sphere: {radius: 0.5}, translate: [0, 0, 0.7], material: "
                                "ball}\n");
  const auto direct =
      compile(common +
              "objects:\n"
              "  - {sphere: {radius: 0.5}, translate: [0, 0, 0.7], material: ball}\n"
              "  - {sphere: {radius: 0.5}, translate: [0, 0, -0.7], material: "
              "ball}\n");
  for (rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar}) {
    const rm::FilmRegion a = renderScene(mirrored, b), d = renderScene(direct, b);
    int differ = 0, redBelow = 0;
    // Whether the direct image shows a sphere at (x, y).
    auto ball = [&](int x, int y) { return d.pixel(x, y).color.x > 0.6f; };
    for (int y = 1; y < 71; ++y)
      for (int x = 1; x < 95; ++x) {
        const rm::Vec3f ca = a.pixel(x, y).color, cd = d.pixel(x, y).color;
        // Away from silhouettes (whose pixels move with the hit thresholds) the two agree.
        bool edge = false;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) edge = edge || ball(x + i, y + j) != ball(x, y);
        if (!edge &&
            std::fabs(ca.x - cd.x) + std::fabs(ca.y - cd.y) + std::fabs(ca.z - cd.z) > 0.02)
          ++differ;
        // The reflection is there: red below the horizon (the lower half of the image).
        if (y > 40 && ca.x > 0.5f) ++redBelow;
      }
    EXPECT_EQ(differ, 0) << "pixels where the reflection is not the mirror image";
    EXPECT_GT(redBelow, 100);
  }
  // Without bounces the floor shows the sky only.
  auto noBounce = std::make_shared<rm::CompiledScene>(*mirrored);
  noBounce->settings.bounces = 0;
  const rm::FilmRegion s = renderScene(noBounce);
  EXPECT_NEAR(s.pixel(48, 70).color.x, 0.3, 1e-4);
  EXPECT_NEAR(s.pixel(48, 70).color.z, 0.3, 1e-4);
}

// Glow: rays passing close to the surface pick up light, the more the closer; rays far from it
// none; with glow off the image is unchanged.
TEST(Glow, RaysNearTheSurfaceGlow) {
  const std::string base =
      "render: {width: 64, height: 64, spp: 1, tone_map: none, gamma: 1}\n"
      "camera: {position: [0, -4, 0], target: [0, 0, 0], fov: 40}\n"
      "lights: []\n"
      "environment: {zenith: [0, 0, 0], horizon: [0, 0, 0], ground: [0, 0, 0], ambient: [0, 0, "
      "0]%s}\n"
      // A speck hidden behind the sphere widens the scene bound (rays outside the bound take no
      // steps, so pick up no glow).
      "objects: [{sphere: {radius: 0.8}}, {sphere: {radius: 0.01}, translate: [0, 6, 0]}]\n";
  auto text = [&](const char* glow) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, base.c_str(), glow);
    return std::string(buf);
  };
  const rm::FilmRegion off = renderScene(compile(text("")));
  const rm::FilmRegion on = renderScene(compile(text(
      ", glow: {intensity: 1, color: [0, 0, 1], core_color: [1, 0, 0], steps: 32, radius: 0.05}")));
  EXPECT_EQ(off.pixel(58, 32).color.z, 0.0f);
  // The sphere's silhouette crosses row 32 near x = 32 +- 17.9; outside it the glow fades.
  const int x = 32 + 19;
  EXPECT_FALSE(on.pixel(x, 32).alpha > 0.0f);
  const float near = on.pixel(x, 32).color.x + on.pixel(x, 32).color.z;
  const float far = on.pixel(58, 32).color.x + on.pixel(58, 32).color.z;
  EXPECT_GT(near, 2.0f * far);
  EXPECT_GT(near, 0.0f);
  // Close to the surface the core colour dominates; far out the outer colour.
  EXPECT_GT(on.pixel(x, 32).color.x, on.pixel(x, 32).color.z);
  EXPECT_GT(on.pixel(58, 32).color.z, on.pixel(58, 32).color.x);
}

}  // namespace

// Path tracing (render.integrator: path) against closed forms. A convex diffuse object under a
// uniform sky of radiance 1 ("furnace test") reflects its albedo: every path leaves it after one
// bounce, so each sample is exactly the albedo; a reflecting (phong) one, reflection + albedo.
TEST(PathTracing, AConvexObjectUnderAUniformSkyShowsItsAlbedo) {
  const std::string sky =
      "camera: {position: [0, -4, 0], target: [0, 0, 0], fov: 30}\n"
      "lights: []\n"
      "environment: {zenith: [1, 1, 1], horizon: [1, 1, 1], ground: [1, 1, 1], "
      "ambient: [0.5, 0.5, 0.5], ambient_occlusion: {strength: 1}}\n"
      "object: {sphere: {radius: 1}, material: m}\n";
  struct Case {
    std::string material;
    int spp;
    double expected[3];
    double tolerance;
  };
  const Case cases[] = {
      {"m: {color: [0.6, 0.4, 0.2], specular: 0}", 1, {0.6, 0.4, 0.2}, 2e-4},
      // Each sample follows either lobe, weighted by its probability: the mean over the samples.
      {"m: {color: [0.6, 0.4, 0.2], specular: 0, reflection: 0.25}",
       64,
       {0.25 + 0.75 * 0.6, 0.25 + 0.75 * 0.4, 0.25 + 0.75 * 0.2},
       0.02},
  };
  for (const Case& c : cases)
    for (int bounces : {1, 3}) {
      SCOPED_TRACE(c.material + ", bounces " + std::to_string(bounces));
      const auto scene = compile("render: {width: 24, height: 24, spp: " + std::to_string(c.spp) +
                                 ", integrator: path, bounces: " + std::to_string(bounces) +
                                 ", tone_map: none}\nmaterials: {" + c.material + "}\n" + sky);
      EXPECT_EQ(scene->env.aoStrength, 0.0f) << "paths replace ambient occlusion";
      for (rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar}) {
        const rm::FilmRegion film = renderScene(scene, b);
        int checked = 0;
        double worst = 0.0;
        // The pixels well inside the sphere's disc (about 8 pixels across the middle).
        for (int y = 8; y < 16; ++y)
          for (int x = 8; x < 16; ++x) {
            const rm::PixelResult p = film.pixel(x, y);
            if (p.alpha < 1.0f) continue;
            ++checked;
            worst = std::max({worst, std::fabs(p.color.x - c.expected[0]),
                              std::fabs(p.color.y - c.expected[1]),
                              std::fabs(p.color.z - c.expected[2])});
          }
        EXPECT_GT(checked, 40);
        EXPECT_LT(worst, c.tolerance);
      }
    }
}

// Inside a closed spherical room of radius R and albedo a, lit by a point light of radiance I at
// its centre: every wall point receives a I / R^2 directly and the same again, times a, from each
// bounce before (the walls are uniformly bright at every order), so the paths of B bounces see
// a I / R^2 (1 + a + ... + a^B) wherever they look. Interreflection, in closed form.
TEST(PathTracing, AClosedRoomAddsUpItsInterreflections) {
  for (int bounces : {0, 1, 2, 4}) {
    SCOPED_TRACE("bounces " + std::to_string(bounces));
    const auto scene = compile(
        "render: {width: 16, height: 12, spp: 4, integrator: path, tone_map: none, "
        "epsilon_mode: absolute, epsilon: 1e-5, bounces: " +
        std::to_string(bounces) +
        ", clamp_indirect: 0}\n"
        "camera: {position: [0.6, -0.3, 0.2], target: [0, 1, 0], fov: 60}\n"
        "lights: [{type: point, position: [0, 0, 0], intensity: 2, shadows: hard}]\n"
        "environment: {zenith: [0, 0, 0], horizon: [0, 0, 0], ground: [0, 0, 0]}\n"
        "materials: {wall: {color: [0.5, 0.5, 0.5], specular: 0}}\n"
        "object: {subtraction: [{box: {size: [4, 4, 4]}}, {sphere: {radius: 2}}], "
        "material: wall}\n");
    const double a = 0.5, direct = a * scene->lights[0].radiance.x / 4.0;
    double expected = 0.0;
    for (int k = 0; k <= bounces; ++k) expected += direct * std::pow(a, k);
    for (rm::Backend b : {rm::Backend::Cpu, rm::Backend::CpuScalar}) {
      const rm::FilmRegion film = renderScene(scene, b);
      double worst = 0.0;
      for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x)
          worst = std::max(worst, std::fabs(film.pixel(x, y).color.x - expected) / expected);
      EXPECT_LT(worst, 0.01) << "expected " << expected;
    }
  }
}

TEST(PathTracing, TheIntegratorKeyAndItsDefaults) {
  const std::string base = "object: {sphere: {}}\n";
  const rm::Scene direct = rm::parseScene(base, "t");
  EXPECT_EQ(direct.settings.integrator, rm::Integrator::Direct);
  const rm::Scene path = rm::parseScene("render: {integrator: path}\n" + base, "t");
  EXPECT_EQ(path.settings.integrator, rm::Integrator::Path);
  EXPECT_EQ(path.settings.bounces, 4);
  EXPECT_EQ(path.settings.clampIndirect, 10.0f);
  const rm::Scene given =
      rm::parseScene("render: {bounces: 2, integrator: path, clamp_indirect: 3}\n" + base, "t");
  EXPECT_EQ(given.settings.bounces, 2);
  EXPECT_EQ(given.settings.clampIndirect, 3.0f);
  EXPECT_THROW(rm::parseScene("render: {integrator: photons}\n" + base, "t"), rm::SceneError);
}
