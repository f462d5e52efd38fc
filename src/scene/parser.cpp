// YAML scene files (yaml-cpp). Strict: every key is known, every value has the expected type and
// range, and each error names the file, line and column. This file: the entry points, the
// defaults and the sections (render, camera, environment, lights, materials); parser_internal.h
// says where the rest is.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "import/fract_import.h"
#include "scene/input_limits.h"
#include "scene/palette.h"
#include "scene/parser_internal.h"

namespace rm {

extern const char* const kDefaultSceneText;  // generated from examples/mandelbulb.yaml

RenderSettings defaultRenderSettings() {
  RenderSettings s{};
  s.width = 640;
  s.height = 480;
  s.spp = 1;
  s.maxSteps = 256;
  s.maxDistance = 100.0f;
  s.epsilonMode = EpsilonMode::Pixel;
  s.epsilon = 1.0f;
  s.stepFactor = 1.0f;
  s.normalEpsilon = 1e-5f;
  s.exposure = 1.0f;
  s.gamma = 0.0f;  // sRGB
  s.seed = 0;
  s.features = kFeatureAll;
  s.sampler = Sampler::Sobol;
  s.filter = PixelFilter::Gaussian;
  s.filterRadius = 1.5f;
  s.toneMap = ToneMap::Aces;
  s.whiteBalance[0] = s.whiteBalance[1] = s.whiteBalance[2] = 1.0f;
  s.bounces = 1;
  s.passes = 0;
  s.integrator = Integrator::Direct;
  s.clampIndirect = 2.0f;
  s.adaptive = 0;
  s.adaptiveNoise = 0.01f;
  s.adaptiveMinSamples = 8;
  return s;
}

Environment defaultEnvironment() {
  Environment e{};
  e.zenith = Vec3f(0.22f, 0.38f, 0.72f);
  e.horizon = Vec3f(0.72f, 0.78f, 0.86f);
  e.ground = Vec3f(0.30f, 0.28f, 0.26f);
  e.ambient = Vec3f(0.18f, 0.20f, 0.24f);
  e.aoStrength = 0.0f;
  e.aoDistance = 0.2f;
  e.aoSamples = 5;
  e.fogDensity = 0.0f;
  e.fogColor = Vec3f(0.72f, 0.78f, 0.86f);
  e.fogFalloff = 0.0f;
  e.fogHeight = 0.0f;
  e.fogSunDirection = Vec3f(0.0f, 0.0f, 1.0f);
  e.fogSunColor = Vec3f(0.0f);
  e.glowIntensity = 0.0f;
  e.glowColor = Vec3f(0.35f, 0.55f, 1.0f);
  e.glowCore = Vec3f(1.0f, 0.85f, 0.6f);
  e.glowSteps = 64.0f;
  e.glowRadius = 0.01f;
  e.mapAsset = 0;
  e.mapTexels = nullptr;
  e.mapIntensity = 1.0f;
  e.mapRotationCos = 1.0f;
  e.mapRotationSin = 0.0f;
  return e;
}

Material defaultMaterial() {
  Material m{};
  m.color[0] = m.color[1] = m.color[2] = 0.8f;
  m.color2[0] = 0.9f, m.color2[1] = 0.45f, m.color2[2] = 0.1f;
  m.specular = 0.3f;
  m.shininess = 32.0f;
  m.coloring = Coloring::Solid;
  m.colorScale = 1.0f;
  m.colorOffset = 0.0f;
  m.model = ShadingModel::Phong;
  m.metallic = 0.0f;
  m.roughness = 0.5f;
  m.reflection = 0.0f;
  return m;
}

namespace parsing {

Scene SceneParser::parse(const YAML::Node& root) {
  Scene s;
  scene_ = &s;
  s.file = r_.file();
  s.settings = defaultRenderSettings();
  s.env = defaultEnvironment();
  s.materials.push_back(defaultMaterial());
  if (!root.IsMap())
    r_.fail(root,
            "the scene: expected a map of sections (render, camera, lights, "
            "environment, materials, object), got " +
                Reader::show(root));
  MapReader top(r_, root, "the scene");
  if (auto n = top.get("render")) render(*n, s.settings);
  if (auto n = top.get("camera")) camera(*n, s.camera);
  if (auto n = top.get("environment")) environment(*n, s);
  if (auto n = top.get("materials")) materials(*n, s);
  if (auto n = top.get("lights")) {
    lights(*n, s.lights);
  } else {
    Light l{};
    l.type = LightType::Directional;
    l.shadows = ShadowMode::Hard;
    l.vector = normalize(Vec3f(0.5f, -0.8f, 1.0f));
    l.radiance = Vec3f(1.0f);
    l.softness = 16.0f;
    s.lights.push_back(l);
  }
  auto object = top.get("object");
  auto objects = top.get("objects");
  if (object && objects)
    r_.failEither(*object, *objects, "the scene: give either 'object' or 'objects', not both");
  if (!object && !objects)
    r_.fail(root, "the scene: expected an 'object' (one node) or 'objects' (a list of nodes)");
  if (object) {
    s.root = node(*object, "object");
  } else {
    s.root = combinationOf(*objects, "objects", Op::Union);
  }
  if (auto n = top.get("animation")) s.animation = animation(*n);
  top.finish();
  s.integerOrigins.assign(r_.integerOrigins().begin(), r_.integerOrigins().end());
  return s;
}

void SceneParser::render(const YAML::Node& n, RenderSettings& s) {
  MapReader m(r_, n, "render");
  if (auto v = m.get("width")) s.width = r_.integer(*v, "render.width", 1, 32768);
  if (auto v = m.get("height")) s.height = r_.integer(*v, "render.height", 1, 32768);
  if (auto v = m.get("spp")) s.spp = r_.integer(*v, "render.spp", 1, 65536);
  if (auto v = m.get("max_steps")) s.maxSteps = r_.integer(*v, "render.max_steps", 1, 100000);
  if (auto v = m.get("max_distance"))
    s.maxDistance = r_.number(*v, "render.max_distance", 0.0f, kNoMax, true);
  if (auto v = m.get("epsilon_mode"))
    s.epsilonMode = r_.word(*v, "render.epsilon_mode", {"pixel", "absolute"}) == "pixel"
                        ? EpsilonMode::Pixel
                        : EpsilonMode::Absolute;
  if (auto v = m.get("epsilon")) {
    s.epsilon = r_.number(*v, "render.epsilon", 0.0f, kNoMax, true);
  } else if (s.epsilonMode == EpsilonMode::Absolute) {
    s.epsilon = 1e-4f;
  }
  if (auto v = m.get("step_factor"))
    s.stepFactor = r_.number(*v, "render.step_factor", 0.0f, 1.0f, true);
  if (auto v = m.get("normal_epsilon"))
    s.normalEpsilon = r_.number(*v, "render.normal_epsilon", 0.0f, kNoMax, true);
  if (auto v = m.get("exposure"))
    s.exposure = r_.number(*v, "render.exposure", 0.0f, kMaxColor, true);
  if (auto v = m.get("gamma")) s.gamma = r_.number(*v, "render.gamma", 0.0f, 10.0f, true);
  if (auto v = m.get("seed"))
    s.seed = static_cast<uint32_t>(r_.integer(*v, "render.seed", 0, 2147483647));
  if (auto v = m.get("sampler"))
    s.sampler = r_.word(*v, "render.sampler", {"sobol", "random"}) == "sobol" ? Sampler::Sobol
                                                                              : Sampler::Random;
  if (auto v = m.get("filter")) {
    const std::string f = r_.word(*v, "render.filter", {"gaussian", "blackman_harris", "box"});
    s.filter = f == "gaussian"          ? PixelFilter::Gaussian
               : f == "blackman_harris" ? PixelFilter::BlackmanHarris
                                        : PixelFilter::Box;
    s.filterRadius = s.filter == PixelFilter::Box ? 0.5f : 1.5f;
  }
  if (auto v = m.get("integrator")) {
    s.integrator = r_.word(*v, "render.integrator", {"direct", "path"}) == "path"
                       ? Integrator::Path
                       : Integrator::Direct;
    // Paths need more bounces than reflections, and their indirect light is brighter.
    if (s.integrator == Integrator::Path) s.bounces = 4, s.clampIndirect = 10.0f;
  }
  if (auto v = m.get("bounces")) s.bounces = r_.integer(*v, "render.bounces", 0, 16);
  if (auto v = m.get("clamp_indirect"))
    s.clampIndirect = r_.number(*v, "render.clamp_indirect", 0.0f, kNoMax);
  if (auto v = m.get("passes"))
    s.passes = r_.word(*v, "render.passes", {"true", "false"}) == "true" ? 1 : 0;
  if (auto v = m.get("tone_map"))
    s.toneMap =
        r_.word(*v, "render.tone_map", {"aces", "none"}) == "aces" ? ToneMap::Aces : ToneMap::None;
  if (auto v = m.get("white_balance")) {
    // A colour temperature (the light to neutralise), or gains.
    if (v->IsSequence()) {
      const Vec3f g = r_.vec3(*v, "render.white_balance", 0.0f, 100.0f);
      if (!(g.x > 0.0f && g.y > 0.0f && g.z > 0.0f))
        r_.fail(*v, "render.white_balance: expected gains above 0, got " + Reader::show(*v));
      s.whiteBalance[0] = g.x, s.whiteBalance[1] = g.y, s.whiteBalance[2] = g.z;
    } else {
      const Vec3f g = whiteBalanceGains(r_.number(*v, "render.white_balance", 1667.0f, 25000.0f));
      s.whiteBalance[0] = g.x, s.whiteBalance[1] = g.y, s.whiteBalance[2] = g.z;
    }
  }
  if (auto v = m.get("filter_radius"))
    s.filterRadius = r_.number(*v, "render.filter_radius", 0.0f, 4.0f, true);
  if (auto v = m.get("adaptive")) adaptive(*v, s);
  m.finish();
}

// render.adaptive: true or false, a noise target, or {noise, min_samples}.
void SceneParser::adaptive(const YAML::Node& n, RenderSettings& s) {
  const char* expected =
      "render.adaptive: expected true, false, a noise target (a number from 0 to 1) or "
      "{noise: N, min_samples: M}, got ";
  if (n.IsMap()) {
    MapReader m(r_, n, "render.adaptive");
    s.adaptive = 1;
    if (auto v = m.get("noise"))
      s.adaptiveNoise = r_.number(*v, "render.adaptive.noise", 0.0f, 1.0f);
    if (auto v = m.get("min_samples")) {
      const int k = r_.integer(*v, "render.adaptive.min_samples", 2, 65536);
      if ((k & (k - 1)) != 0)
        r_.fail(*v,
                "render.adaptive.min_samples: expected a power of two (the sampler's rounds "
                "double), got " +
                    Reader::show(*v));
      s.adaptiveMinSamples = k;
    }
    m.finish();
    return;
  }
  if (!n.IsScalar()) r_.fail(n, expected + Reader::show(n));
  const std::string& text = n.Scalar();
  if (text == "true" || text == "false") {
    s.adaptive = r_.word(n, "render.adaptive", {"true", "false"}) == "true" ? 1 : 0;
    return;
  }
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) r_.fail(n, expected + Reader::show(n));
  s.adaptive = 1;
  s.adaptiveNoise = r_.number(n, "render.adaptive", 0.0f, 1.0f);
}

void SceneParser::camera(const YAML::Node& n, CameraSpec& c) {
  MapReader m(r_, n, "camera");
  if (auto v = m.get("position")) c.position = r_.vec3(*v, "camera.position");
  Vec3f target(0.0f);
  auto t = m.get("target");
  auto d = m.get("direction");
  if (t && d) r_.failEither(*t, *d, "camera: give either 'target' or 'direction', not both");
  if (t) target = r_.vec3(*t, "camera.target");
  c.fromDirection = d.has_value();
  if (d) {
    c.forward = r_.direction(*d, "camera.direction");
  } else {
    const double dx = double(target.x) - c.position.x, dy = double(target.y) - c.position.y,
                 dz = double(target.z) - c.position.z;
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (!(len > 0.0))
      r_.fail(t ? *t : n, "camera.target: expected a point away from camera.position");
    c.forward = Vec3f(static_cast<float>(dx / len), static_cast<float>(dy / len),
                      static_cast<float>(dz / len));
    c.focusDistance = static_cast<float>(len);
  }
  auto u = m.get("up");
  if (u) c.up = r_.direction(*u, "camera.up");
  if (length(cross(c.forward, c.up)) < 1e-4f)
    r_.fail(u   ? *u
            : d ? *d
            : t ? *t
                : n,
            std::string("camera: 'up' must not be parallel to the viewing direction") +
                (u ? "" : " (up defaults to [0, 0, 1]; give another 'up')"));
  if (auto v = m.get("fov")) c.fovDegrees = r_.number(*v, "camera.fov", 0.0f, 179.0f, true);
  if (auto v = m.get("flip_vertical"))
    c.flipVertical = r_.word(*v, "camera.flip_vertical", {"false", "true"}) == "true";
  if (auto v = m.get("aperture")) c.aperture = r_.number(*v, "camera.aperture", 0.0f);
  if (auto v = m.get("focus_distance"))
    c.focusDistance = r_.number(*v, "camera.focus_distance", 0.0f, kNoMax, true);
  else if (d)
    c.focusDistance = 1.0f;
  c.target = d ? c.position + c.forward : target;
  m.finish();
}

// environment.map: a file name, or {file, intensity, rotation}. The file is read here (once per
// process), so that a bad one is reported at its line.
void SceneParser::environmentMap(const YAML::Node& n, Scene& s) {
  YAML::Node fileNode = n;
  if (n.IsMap()) {
    MapReader m(r_, n, "environment.map");
    auto f = m.get("file");
    if (!f) r_.fail(n, "environment.map: expected a 'file' (an .exr or .hdr image)");
    fileNode = *f;
    if (auto v = m.get("intensity"))
      s.env.mapIntensity = r_.number(*v, "environment.map.intensity", 0.0f, kMaxColor);
    if (auto v = m.get("rotation")) {
      const double a = r_.number(*v, "environment.map.rotation", -3600.0f, 3600.0f) *
                       3.14159265358979323846 / 180.0;
      s.env.mapRotationCos = static_cast<float>(std::cos(a));
      s.env.mapRotationSin = static_cast<float>(std::sin(a));
    }
    m.finish();
  }
  if (!fileNode.IsScalar() || fileNode.Scalar().empty())
    r_.fail(fileNode, "environment.map: expected an image file name (.exr or .hdr)");
  std::filesystem::path path(fileNode.Scalar());
  std::error_code ec;
  // Relative to the scene file's directory (the working directory for standard input).
  if (path.is_relative() && std::filesystem::is_regular_file(r_.file(), ec))
    path = std::filesystem::path(r_.file()).parent_path() / path;
  try {
    s.environmentMap = assets::loadEnvironmentMap(path.string());
  } catch (const assets::EnvironmentMapError& e) {
    r_.fail(fileNode, std::string("environment.map: ") + e.what());
  }
}

void SceneParser::environment(const YAML::Node& n, Scene& s) {
  Environment& e = s.env;
  float& fogSun = s.fogSun;
  MapReader m(r_, n, "environment");
  if (auto v = m.get("map")) {
    environmentMap(*v, s);
    // The map lights the scene: no other ambient light unless the scene asks for it.
    if (!m.has("ambient")) e.ambient = Vec3f(0.0f);
  }
  if (auto v = m.get("zenith")) e.zenith = r_.color(*v, "environment.zenith");
  if (auto v = m.get("horizon")) e.horizon = r_.color(*v, "environment.horizon");
  if (auto v = m.get("ground")) e.ground = r_.color(*v, "environment.ground");
  if (auto v = m.get("ambient")) e.ambient = r_.color(*v, "environment.ambient");
  if (auto v = m.get("ambient_occlusion")) {
    MapReader a(r_, *v, "environment.ambient_occlusion");
    e.aoStrength = 1.0f;
    if (auto x = a.get("strength"))
      e.aoStrength = r_.number(*x, "ambient_occlusion.strength", 0.0f, 10.0f);
    if (auto x = a.get("distance"))
      e.aoDistance = r_.number(*x, "ambient_occlusion.distance", 0.0f, kNoMax, true);
    if (auto x = a.get("samples")) e.aoSamples = r_.integer(*x, "ambient_occlusion.samples", 1, 64);
    a.finish();
  }
  if (auto v = m.get("fog")) {
    MapReader f(r_, *v, "environment.fog");
    if (auto x = f.get("density")) e.fogDensity = r_.number(*x, "fog.density", 0.0f);
    if (auto x = f.get("color")) e.fogColor = r_.color(*x, "fog.color");
    if (auto x = f.get("falloff")) e.fogFalloff = r_.number(*x, "fog.falloff", 0.0f, 1e4f);
    if (auto x = f.get("height")) e.fogHeight = r_.number(*x, "fog.height");
    if (auto x = f.get("sun")) fogSun = r_.number(*x, "fog.sun", 0.0f, kMaxColor);
    f.finish();
  }
  if (auto v = m.get("glow")) {
    MapReader g(r_, *v, "environment.glow");
    e.glowIntensity = 1.0f;
    if (auto x = g.get("intensity"))
      e.glowIntensity = r_.number(*x, "glow.intensity", 0.0f, kMaxColor);
    if (auto x = g.get("color")) e.glowColor = r_.color(*x, "glow.color");
    if (auto x = g.get("core_color")) e.glowCore = r_.color(*x, "glow.core_color");
    if (auto x = g.get("steps")) e.glowSteps = r_.number(*x, "glow.steps", 0.0f, 1e6f, true);
    if (auto x = g.get("radius")) e.glowRadius = r_.number(*x, "glow.radius", 0.0f, 10.0f, true);
    g.finish();
  }
  m.finish();
}

void SceneParser::lights(const YAML::Node& n, std::vector<Light>& out) {
  r_.plain(n, "lights");
  if (!n.IsSequence() && !n.IsNull())
    r_.fail(n, "lights: expected a list of lights, got " + Reader::show(n));
  if (n.IsSequence() && n.size() > static_cast<size_t>(CompiledScene::kMaxLights))
    r_.fail(n, "lights: at most " + std::to_string(CompiledScene::kMaxLights) +
                   " lights are supported");
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string what = "lights[" + std::to_string(i) + "]";
    MapReader m(r_, n[i], what);
    Light l{};
    auto type = m.get("type");
    if (!type) r_.fail(n[i], what + ": expected a 'type' (directional or point)");
    l.type = r_.word(*type, what + ".type", {"directional", "point"}) == "directional"
                 ? LightType::Directional
                 : LightType::Point;
    if (l.type == LightType::Directional) {
      auto d = m.get("direction");
      l.vector = d ? r_.direction(*d, what + ".direction") : normalize(Vec3f(0.5f, -0.8f, 1.0f));
    } else {
      auto p = m.get("position");
      if (!p) r_.fail(n[i], what + ": a point light needs a 'position'");
      l.vector = r_.vec3(*p, what + ".position");
    }
    Vec3f color(1.0f);
    float intensity = 1.0f;
    if (auto v = m.get("color")) color = r_.color(*v, what + ".color");
    if (auto v = m.get("intensity"))
      intensity = r_.number(*v, what + ".intensity", 0.0f, kMaxColor);
    l.radiance = color * intensity;
    l.shadows = ShadowMode::Hard;
    if (auto v = m.get("shadows")) {
      const std::string s = r_.word(*v, what + ".shadows", {"hard", "soft", "none"});
      l.shadows = s == "hard"   ? ShadowMode::Hard
                  : s == "soft" ? ShadowMode::Soft
                                : ShadowMode::None;
    }
    l.softness = 16.0f;
    if (auto v = m.get("softness"))
      l.softness = r_.number(*v, what + ".softness", 0.0f, kNoMax, true);
    if (auto v = m.get("reach")) l.reach = r_.number(*v, what + ".reach", 0.0f, 1e6f);
    m.finish();
    out.push_back(l);
  }
}

Material SceneParser::material(const YAML::Node& n, const std::string& what) {
  Material mt = defaultMaterial();
  MapReader m(r_, n, what);
  if (auto v = m.get("model"))
    mt.model = r_.word(*v, what + ".model", {"phong", "pbr"}) == "pbr" ? ShadingModel::Pbr
                                                                       : ShadingModel::Phong;
  const bool pbr = mt.model == ShadingModel::Pbr;
  // Keys of the other model are refused, not ignored.
  auto only = [&](const char* key, bool forPbr) {
    auto v = m.get(key);
    if (v && forPbr != pbr)
      r_.fail(*v, what + "." + key +
                      (forPbr ? ": only for `model: pbr` materials"
                              : ": not for `model: pbr` materials (their highlight and "
                                "reflection come from metallic and roughness)"));
    return v;
  };
  if (auto v = only("specular", false))
    mt.specular = r_.number(*v, what + ".specular", 0.0f, kMaxColor);
  if (auto v = only("shininess", false))
    mt.shininess = r_.number(*v, what + ".shininess", 1.0f, 10000.0f);
  if (auto v = only("reflection", false))
    mt.reflection = r_.number(*v, what + ".reflection", 0.0f, 1.0f);
  if (auto v = only("metallic", true)) mt.metallic = r_.number(*v, what + ".metallic", 0.0f, 1.0f);
  if (auto v = only("roughness", true))
    mt.roughness = r_.number(*v, what + ".roughness", 0.0f, 1.0f);
  coloring(m, mt);
  m.finish();
  return mt;
}

// The material's colour: solid, or a gradient (color -> color2) or palette by what `coloring`
// names. Keys that would do nothing (color2 with a palette, color_axis without position) are
// refused, and not asked for, so the explorer offers only the keys that count.
void SceneParser::coloring(MapReader& m, Material& mt) {
  const std::string& what = m.what();
  const YAML::Node& given = m.node();
  auto refuse = [&](const char* key, const std::string& why) {
    if (m.has(key)) r_.fail(given[key], what + "." + key + ": " + why);
  };
  if (auto v = m.get("coloring")) {
    const std::string c =
        r_.word(*v, what + ".coloring", {"solid", "orbit_trap", "iterations", "position"});
    mt.coloring = c == "solid"        ? Coloring::Solid
                  : c == "orbit_trap" ? Coloring::OrbitTrap
                  : c == "iterations" ? Coloring::Iterations
                                      : Coloring::Position;
    if (mt.coloring == Coloring::Iterations) mt.colorScale = 0.1f;
  }
  if (mt.coloring == Coloring::Position) {
    if (auto v = m.get("color_axis")) {
      const Vec3f a = r_.direction(*v, what + ".color_axis");
      mt.colorAxis[0] = a.x, mt.colorAxis[1] = a.y, mt.colorAxis[2] = a.z;
    }
  } else {
    refuse("color_axis", "only with `coloring: position`");
  }
  const bool hasPalette = m.has("palette");
  if (!hasPalette) {
    if (auto v = m.get("color")) {
      const Vec3f c = r_.color(*v, what + ".color");
      mt.color[0] = c.x, mt.color[1] = c.y, mt.color[2] = c.z;
    }
    if (auto v = m.get("color2")) {
      const Vec3f c = r_.color(*v, what + ".color2");
      mt.color2[0] = c.x, mt.color2[1] = c.y, mt.color2[2] = c.z;
    }
    refuse("palette_repeat", "only with a palette");
  } else {
    const char* why = "not with a palette (the palette gives the colours)";
    refuse("color", why);
    refuse("color2", why);
    bool repeat = false;
    if (auto v = m.get("palette_repeat"))
      repeat = r_.word(*v, what + ".palette_repeat", {"true", "false"}) == "true";
    palette(*m.get("palette"), what + ".palette", repeat, mt);
    if (mt.coloring == Coloring::Solid)
      r_.fail(given["palette"], what + ".palette: a palette needs a `coloring` to choose its " +
                                    "colours by (orbit_trap, iterations or position)");
  }
  if (auto v = m.get("color_scale")) mt.colorScale = r_.number(*v, what + ".color_scale");
  if (auto v = m.get("color_offset")) mt.colorOffset = r_.number(*v, what + ".color_offset");
}

// `palette`: colours ([r, g, b], evenly spaced) or stops ({at: t, color: [r, g, b]}), into the
// scene's stops.
void SceneParser::palette(const YAML::Node& n, const std::string& what, bool repeat, Material& mt) {
  r_.plain(n, what);
  const std::string expected = "expected a list of 2 to " + std::to_string(kMaxPaletteColors) +
                               " colours ([r, g, b]) or stops ({at: t, color: [r, g, b]})";
  if (!n.IsSequence()) r_.fail(n, what + ": " + expected + ", got " + Reader::show(n));
  if (n.size() < 2 || n.size() > static_cast<size_t>(kMaxPaletteColors))
    r_.fail(n, what + ": " + expected + ", got " + Reader::show(n));
  const size_t used = scene_->paletteStops.size();
  if (used + n.size() > static_cast<size_t>(Program::kMaxPaletteStops))
    r_.fail(n, what + ": a scene's palettes hold at most " +
                   std::to_string(Program::kMaxPaletteStops) + " colours together (" +
                   std::to_string(used) + " before this one)");
  const bool stops = n[0].IsMap();
  std::vector<Vec3f> colors;
  std::vector<float> at;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string item = what + "[" + std::to_string(i) + "]";
    if (n[i].IsMap() != stops)
      r_.fail(n[i], item +
                        (stops ? ": expected a stop ({at: t, color: [r, g, b]}) as the first"
                               : ": expected a colour ([r, g, b]) as the first") +
                        " item is, got " + Reader::show(n[i]));
    if (!stops) {
      colors.push_back(r_.color(n[i], item));
      continue;
    }
    MapReader s(r_, n[i], item);
    auto t = s.get("at");
    auto c = s.get("color");
    s.finish();
    if (!t || !c) r_.fail(n[i], item + ": a stop needs `at` (0 to 1) and `color` ([r, g, b])");
    at.push_back(r_.number(*t, item + ".at", 0.0f, 1.0f));
    if (i > 0 && at[i] < at[i - 1])
      r_.fail(*t, item + ".at: the stops go in order of `at`, and " + t->Scalar() +
                      " comes before the stop before it (at " + n[i - 1]["at"].Scalar() + ")");
    colors.push_back(r_.color(*c, item + ".color"));
  }
  const std::vector<PaletteStop> made = paletteStops(colors, at, repeat);
  mt.paletteStart = static_cast<int32_t>(used);
  mt.paletteCount = static_cast<int32_t>(made.size());
  mt.paletteRepeat = repeat ? 1 : 0;
  scene_->paletteStops.insert(scene_->paletteStops.end(), made.begin(), made.end());
}

void SceneParser::materials(const YAML::Node& n, Scene& s) {
  if (n.IsNull()) return;  // `materials:` with nothing under it, like every other section
  r_.plain(n, "materials");
  if (!n.IsMap())
    r_.fail(n, "materials: expected a map from names to materials, got " + Reader::show(n));
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = r_.key(it->first, "materials");
    if (named_.count(name)) r_.fail(it->first, "materials: '" + name + "' is defined twice");
    named_[name] = static_cast<int>(s.materials.size());
    addMaterial(s, material(it->second, "materials." + name), it->first);
  }
}

// The program holds kMaxMaterials, the default material among them.
void SceneParser::addMaterial(Scene& s, const Material& m, const YAML::Node& at) {
  if (s.materials.size() >= static_cast<size_t>(Program::kMaxMaterials))
    r_.fail(at, "materials: at most " + std::to_string(Program::kMaxMaterials - 1) +
                    " materials can be defined, counting those given inline in nodes");
  s.materials.push_back(m);
}

int SceneParser::materialRef(const YAML::Node& n, const std::string& what, Scene& s) {
  r_.plain(n, what);
  if (n.IsScalar()) {
    auto it = named_.find(n.Scalar());
    if (it == named_.end()) {
      std::string list;
      for (const auto& [k, v] : named_) list += (list.empty() ? "" : ", ") + k;
      r_.fail(n, what + ": no material named '" + n.Scalar() + "'" +
                     (list.empty() ? " (the scene defines none)" : "; defined: " + list));
    }
    return it->second;
  }
  addMaterial(s, material(n, what), n);
  return static_cast<int>(s.materials.size()) - 1;
}

}  // namespace parsing

namespace {

void remapLines(SceneNode& n, const std::vector<int>& lines) {
  const int src = n.line > 0 && n.line <= static_cast<int>(lines.size())
                      ? lines[static_cast<size_t>(n.line - 1)]
                      : 0;
  n.line = src > 0 ? src : 1;
  n.column = 1;
  for (SceneNode& c : n.children) remapLines(c, lines);
}

Scene parseImported(const std::string& text, const std::string& file,
                    const std::vector<SceneEdit>& edits) {
  fract::FractImport im;
  try {
    im = fract::importFract(text, file);
  } catch (const fract::FractError& e) {
    throw SceneError(file, e.line(), e.column(), e.message());
  }
  parsing::Reader r(file);
  r.setSourceLines(&im.sourceLines);
  YAML::Node root = limits::loadYamlDocument(
      im.yaml, "the file",
      [&r](const YAML::Mark& at, const std::string& what) { r.fail(at, what); });
  parsing::applyEdits(root, edits, r);
  parsing::SceneParser p(r);
  Scene s = p.parse(root);
  remapLines(s.root, im.sourceLines);
  s.importNotes = fract::noteLines(im, file);
  return s;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& file,
                 const std::vector<SceneEdit>& edits) {
  if (fract::isFractFile(file, text)) return parseImported(text, file, edits);
  parsing::Reader r(file);
  YAML::Node root = limits::loadYamlDocument(
      text, "the file", [&r](const YAML::Mark& at, const std::string& what) { r.fail(at, what); });
  parsing::applyEdits(root, edits, r);
  parsing::SceneParser p(r);
  return p.parse(root);
}

Scene loadScene(const std::string& path, const std::vector<SceneEdit>& edits) {
  std::ostringstream ss;
  if (path == "-") {
    ss << std::cin.rdbuf();
    return parseScene(ss.str(), "<stdin>", edits);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "cannot open the scene file");
  ss << in.rdbuf();
  return parseScene(ss.str(), path, edits);
}

Scene defaultScene(const std::vector<SceneEdit>& edits) {
  return parseScene(kDefaultSceneText, "<built-in default scene>", edits);
}

}  // namespace rm
