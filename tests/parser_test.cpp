// Scene parser tests: every example parses and compiles; every malformed scene in
// tests/scenes/bad/ fails with the error (line, column, text) its first line expects; the
// documented defaults (docs/scene-format.md) reach the compiled CompiledScene; values given are
// used.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "sdf/evaluate.h"
#include "sdf/shape_table.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

using rm::test::yamlFiles;

const fs::path kSource = rm::test::sourceDir();

std::unique_ptr<rm::CompiledScene> compile(const std::string& text) {
  return rm::compileScene(rm::parseScene(text, "<test>"));
}

float distance(const rm::CompiledScene& f, float x, float y, float z) {
  return rm::distanceAt(f.program, rm::Vec3f(x, y, z));
}

using rm::test::parseError;

// The indices of the shape instructions' materials, in program order.
std::vector<int> shapeMaterials(const rm::CompiledScene& f) {
  std::vector<int> out;
  for (int i = 0; i < f.program.numInstrs; ++i)
    if (static_cast<int>(f.program.code[i].op) < rm::kShapeOpCount)
      out.push_back(f.program.code[i].material);
  return out;
}

void expectVec(const rm::Vec3f& v, float x, float y, float z, float tol = 1e-6f) {
  EXPECT_NEAR(v.x, x, tol);
  EXPECT_NEAR(v.y, y, tol);
  EXPECT_NEAR(v.z, z, tol);
}

// A few points spread through [-2, 2]^3, for comparing two distance fields.
std::vector<rm::Vec3f> probePoints() {
  std::vector<rm::Vec3f> pts;
  for (int i = 0; i < 64; ++i) {
    const float a = static_cast<float>(i);
    pts.emplace_back(2.0f * std::sin(1.3f * a + 0.2f), 2.0f * std::cos(0.7f * a + 1.1f),
                     2.0f * std::sin(2.1f * a + 0.5f));
  }
  return pts;
}

void expectSameField(const rm::CompiledScene& a, const rm::CompiledScene& b, float tol = 1e-5f) {
  for (const rm::Vec3f& p : probePoints())
    EXPECT_NEAR(rm::distanceAt(a.program, p), rm::distanceAt(b.program, p), tol)
        << "at " << p.x << ", " << p.y << ", " << p.z;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// (a) Every example parses and compiles. The directory is read at run time: examples come and go.

TEST(ParserExamples, EveryExampleParsesAndCompiles) {
  const auto files = yamlFiles(kSource / "examples");
  ASSERT_FALSE(files.empty()) << "no examples in " << (kSource / "examples");
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    try {
      auto frame = rm::compileScene(rm::loadScene(f.string()));
      EXPECT_GT(frame->program.numInstrs, 0);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// (b) Malformed scenes. Each tests/scenes/bad/*.yaml starts with
//   # expect LINE:COLUMN text the message contains

TEST(ParserBadScenes, EachFailsWhereItsFirstLineSays) {
  const auto files = yamlFiles(kSource / "tests" / "scenes" / "bad");
  EXPECT_GE(files.size(), 25u);
  const std::regex expectLine(R"(^# expect (\d+):(\d+) (.+?)\s*$)");
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    std::smatch m;
    if (!std::regex_match(first, m, expectLine)) {
      ADD_FAILURE() << "the first line is not '# expect LINE:COLUMN TEXT': " << first;
      continue;
    }
    const int line = std::stoi(m[1]), column = std::stoi(m[2]);
    const std::string text = m[3];
    try {
      rm::compileScene(rm::loadScene(f.string()));
      ADD_FAILURE() << "parsed without error";
    } catch (const rm::SceneError& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.column(), column) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
          << "message: " << e.what() << "\nexpected it to contain: " << text;
      // The message starts with file:line:column.
      const std::string prefix =
          f.string() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a SceneError: " << e.what();
    }
  }
}

TEST(ParserBadScenes, MissingFileIsASceneError) {
  try {
    rm::loadScene((kSource / "tests" / "scenes" / "no-such-scene.yaml").string());
    FAIL() << "no error";
  } catch (const rm::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ParserBadScenes, TooManyMaterialsFailsToCompile) {
  std::string text = "objects:\n";
  for (int i = 0; i < rm::Program::kMaxMaterials; ++i)
    text += "  - {sphere: {}, material: {specular: 0.1}}\n";
  const rm::SceneError e = parseError(text);
  // Refused where the 64th material is given (the default material is the first of 64).
  EXPECT_NE(std::string(e.what()).find("materials: at most 63 materials can be defined"),
            std::string::npos)
      << e.what();
  EXPECT_EQ(e.line(), rm::Program::kMaxMaterials + 1);
}

TEST(ParserBadScenes, OctalLookingIntegersAreDecimal) {
  // yaml-cpp's own conversion reads 010 as 8; the scene format is decimal.
  auto f = compile("render: {width: 010, height: 0032}\nobject: {sphere: {}}\n");
  EXPECT_EQ(f->settings.width, 10);
  EXPECT_EQ(f->settings.height, 32);
  EXPECT_EQ(compile("render: {seed: +7}\nobject: {sphere: {}}\n")->settings.seed, 7u);
  for (const char* bad : {"0x10", "1e3", "7.0", "+-1", "+", "--1", "1 2"}) {
    const rm::SceneError e =
        parseError(std::string("render: {width: ") + bad + "}\nobject: {sphere: {}}\n");
    EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// (c) Defaults: a minimal scene gets the documented values.

TEST(ParserDefaults, RenderSettings) {
  auto f = compile("object: {sphere: {}}\n");
  const rm::RenderSettings& s = f->settings;
  // The values docs/scene-format.md gives.
  EXPECT_EQ(s.width, 640);
  EXPECT_EQ(s.height, 480);
  EXPECT_EQ(s.spp, 1);
  EXPECT_EQ(s.maxSteps, 256);
  EXPECT_FLOAT_EQ(s.maxDistance, 100.0f);
  EXPECT_EQ(s.epsilonMode, rm::EpsilonMode::Pixel);
  EXPECT_FLOAT_EQ(s.epsilon, 1.0f);
  EXPECT_FLOAT_EQ(s.stepFactor, 1.0f);
  EXPECT_FLOAT_EQ(s.normalEpsilon, 1e-5f);
  EXPECT_FLOAT_EQ(s.exposure, 1.0f);
  EXPECT_FLOAT_EQ(s.gamma, 0.0f);  // the sRGB curve
  EXPECT_EQ(s.seed, 0u);
  EXPECT_EQ(s.sampler, rm::Sampler::Sobol);
  EXPECT_EQ(s.filter, rm::PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(s.filterRadius, 1.5f);
  EXPECT_EQ(s.toneMap, rm::ToneMap::Aces);
  EXPECT_FLOAT_EQ(s.whiteBalance[0], 1.0f);
  // And the parser's own table.
  const rm::RenderSettings d = rm::defaultRenderSettings();
  EXPECT_EQ(s.width, d.width);
  EXPECT_EQ(s.maxSteps, d.maxSteps);
  EXPECT_FLOAT_EQ(s.gamma, d.gamma);
  // Absolute epsilon mode has its own default threshold.
  EXPECT_FLOAT_EQ(
      compile("render: {epsilon_mode: absolute}\nobject: {sphere: {}}\n")->settings.epsilon, 1e-4f);
  // An empty section is the same as none.
  EXPECT_EQ(compile("render:\nobject: {sphere: {}}\n")->settings.width, 640);
  auto e = compile("render:\ncamera:\nenvironment:\nmaterials:\nobject: {sphere: {}}\n");
  EXPECT_EQ(e->settings.height, 480);
  EXPECT_FLOAT_EQ(e->camera.focusDistance, 4.0f);
  EXPECT_FLOAT_EQ(e->env.aoStrength, 0.0f);
  EXPECT_EQ(e->program.numMaterials, 1);
  EXPECT_EQ(e->numLights, 1);
}

// The keys of reflections, glow, height fog and physically based materials: documented defaults,
// values read, the keys of the other shading model refused.
TEST(ParserDefaults, EffectsAndMaterials) {
  auto f = compile("object: {sphere: {}}\n");
  EXPECT_EQ(f->settings.bounces, 1);
  EXPECT_FLOAT_EQ(f->settings.clampIndirect, 2.0f);
  EXPECT_FLOAT_EQ(f->env.glowIntensity, 0.0f);
  EXPECT_FLOAT_EQ(f->env.fogFalloff, 0.0f);
  const rm::Material& m = f->program.materials[0];
  EXPECT_EQ(m.model, rm::ShadingModel::Phong);
  EXPECT_FLOAT_EQ(m.reflection, 0.0f);
  EXPECT_FLOAT_EQ(m.roughness, 0.5f);
  EXPECT_FLOAT_EQ(f->lights[0].angularRadius, 0.0047f);  // a hard-shadow light: the sun's size
  auto g = compile(
      "render: {bounces: 3, clamp_indirect: 0}\n"
      "lights: [{type: directional, direction: [0, 0, 1], intensity: 2, shadows: soft, "
      "softness: 10}]\n"
      "environment: {glow: {}, fog: {density: 0.2, falloff: 1.5, height: -1, sun: 0.5}}\n"
      "materials: {m: {model: pbr, metallic: 1, roughness: 0.25}}\n"
      "object: {sphere: {}, material: m}\n");
  EXPECT_EQ(g->settings.bounces, 3);
  EXPECT_FLOAT_EQ(g->settings.clampIndirect, 0.0f);
  EXPECT_FLOAT_EQ(g->env.glowIntensity, 1.0f);  // the section turns it on
  EXPECT_FLOAT_EQ(g->env.glowSteps, 64.0f);
  EXPECT_FLOAT_EQ(g->env.fogFalloff, 1.5f);
  EXPECT_FLOAT_EQ(g->env.fogHeight, -1.0f);
  expectVec(g->env.fogSunColor, 1.0f, 1.0f, 1.0f);  // intensity 2 x sun 0.5
  expectVec(g->env.fogSunDirection, 0, 0, 1);
  EXPECT_NEAR(g->lights[0].angularRadius, std::atan(0.1f), 1e-6f);
  const rm::Material& p = g->program.materials[1];
  EXPECT_EQ(p.model, rm::ShadingModel::Pbr);
  EXPECT_FLOAT_EQ(p.metallic, 1.0f);
  EXPECT_FLOAT_EQ(p.roughness, 0.25f);
  for (const char* bad : {"{model: pbr, shininess: 8}", "{model: pbr, reflection: 0.5}",
                          "{metallic: 1}", "{model: phong, roughness: 0.2}"}) {
    const rm::SceneError e =
        parseError(std::string("materials: {m: ") + bad + "}\nobject: {sphere: {}, material: m}\n");
    EXPECT_NE(std::string(e.what()).find("pbr"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 1);
  }
  for (const char* bad : {"render: {bounces: 17}", "render: {bounces: -1}",
                          "materials: {m: {roughness: 2, model: pbr}}",
                          "environment: {glow: {steps: 0}}", "environment: {fog: {sun: -1}}"}) {
    const rm::SceneError e = parseError(std::string(bad) + "\nobject: {sphere: {}}\n");
    EXPECT_EQ(e.line(), 1) << e.what();
  }
}

TEST(ParserDefaults, Camera) {
  auto f = compile("object: {sphere: {}}\n");
  const rm::Camera& c = f->camera;
  expectVec(c.position, 0, -4, 0);
  expectVec(c.forward, 0, 1, 0);
  expectVec(c.right, 1, 0, 0);
  expectVec(c.up, 0, 0, 1);
  EXPECT_NEAR(c.tanHalfFov, std::tan(22.5f * 3.14159265f / 180.0f), 1e-6f);
  EXPECT_FLOAT_EQ(c.aperture, 0.0f);
  EXPECT_FLOAT_EQ(c.focusDistance, 4.0f);
  // The target defaults to the origin; focus_distance to the distance to the target.
  auto g = compile("camera: {position: [3, 0, 4]}\nobject: {sphere: {}}\n");
  expectVec(g->camera.forward, -0.6f, 0, -0.8f);
  EXPECT_FLOAT_EQ(g->camera.focusDistance, 5.0f);
  // With a direction instead of a target, focus_distance defaults to 1.
  auto h = compile("camera: {direction: [0, 2, 0]}\nobject: {sphere: {}}\n");
  expectVec(h->camera.forward, 0, 1, 0);
  EXPECT_FLOAT_EQ(h->camera.focusDistance, 1.0f);
}

TEST(ParserDefaults, DefaultLightWhenLightsIsAbsent) {
  auto f = compile("object: {sphere: {}}\n");
  ASSERT_EQ(f->numLights, 1);
  const rm::Light& l = f->lights[0];
  EXPECT_EQ(l.type, rm::LightType::Directional);
  EXPECT_EQ(l.shadows, rm::ShadowMode::Hard);
  const float n = std::sqrt(0.25f + 0.64f + 1.0f);
  expectVec(l.vector, 0.5f / n, -0.8f / n, 1.0f / n);
  expectVec(l.radiance, 1, 1, 1);
  EXPECT_FLOAT_EQ(l.softness, 16.0f);
  // An empty list means no lights at all.
  EXPECT_EQ(compile("lights: []\nobject: {sphere: {}}\n")->numLights, 0);
}

TEST(ParserDefaults, LightKeys) {
  auto f = compile(
      "lights:\n  - {type: directional}\n  - {type: point, position: [1, 2, 3]}\n"
      "object: {sphere: {}}\n");
  ASSERT_EQ(f->numLights, 2);
  const float n = std::sqrt(0.25f + 0.64f + 1.0f);
  expectVec(f->lights[0].vector, 0.5f / n, -0.8f / n, 1.0f / n);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(f->lights[i].shadows, rm::ShadowMode::Hard);
    expectVec(f->lights[i].radiance, 1, 1, 1);
    EXPECT_FLOAT_EQ(f->lights[i].softness, 16.0f);
  }
  EXPECT_EQ(f->lights[1].type, rm::LightType::Point);
  expectVec(f->lights[1].vector, 1, 2, 3);
}

TEST(ParserDefaults, Environment) {
  auto f = compile("object: {sphere: {}}\n");
  const rm::Environment& e = f->env;
  expectVec(e.zenith, 0.22f, 0.38f, 0.72f);
  expectVec(e.horizon, 0.72f, 0.78f, 0.86f);
  expectVec(e.ground, 0.30f, 0.28f, 0.26f);
  expectVec(e.ambient, 0.18f, 0.20f, 0.24f);
  EXPECT_FLOAT_EQ(e.aoStrength, 0.0f);
  EXPECT_FLOAT_EQ(e.aoDistance, 0.2f);
  EXPECT_EQ(e.aoSamples, 5);
  EXPECT_FLOAT_EQ(e.fogDensity, 0.0f);
  expectVec(e.fogColor, 0.72f, 0.78f, 0.86f);
  // Giving the ambient_occlusion section turns it on at strength 1.
  auto g = compile("environment: {ambient_occlusion: {}}\nobject: {sphere: {}}\n");
  EXPECT_FLOAT_EQ(g->env.aoStrength, 1.0f);
  EXPECT_FLOAT_EQ(g->env.aoDistance, 0.2f);
  EXPECT_EQ(g->env.aoSamples, 5);
}

TEST(ParserDefaults, Material) {
  auto f = compile("object: {sphere: {}}\n");
  ASSERT_EQ(f->program.numMaterials, 1);
  const rm::Material& m = f->program.materials[0];
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(m.color[i], 0.8f);
  EXPECT_FLOAT_EQ(m.color2[0], 0.9f);
  EXPECT_FLOAT_EQ(m.color2[1], 0.45f);
  EXPECT_FLOAT_EQ(m.color2[2], 0.1f);
  EXPECT_FLOAT_EQ(m.specular, 0.3f);
  EXPECT_FLOAT_EQ(m.shininess, 32.0f);
  EXPECT_EQ(m.coloring, rm::Coloring::Solid);
  EXPECT_FLOAT_EQ(m.colorScale, 1.0f);
  EXPECT_FLOAT_EQ(m.colorOffset, 0.0f);
  EXPECT_EQ(shapeMaterials(*f), std::vector<int>{0});
  // coloring: iterations changes the default color_scale to 0.1.
  auto g = compile("object: {sphere: {}, material: {coloring: iterations}}\n");
  EXPECT_FLOAT_EQ(g->program.materials[1].colorScale, 0.1f);
  auto h = compile("object: {sphere: {}, material: {color_scale: 3, coloring: iterations}}\n");
  EXPECT_FLOAT_EQ(h->program.materials[1].colorScale, 3.0f);
}

TEST(ParserDefaults, EveryShapeGetsItsParamSpecDefaults) {
  for (const rm::ShapeEntry& shape : rm::kShapeTable) {
    SCOPED_TRACE(shape.name);
    auto f = compile(std::string("object: {") + shape.name + ": {}}\n");
    ASSERT_EQ(f->program.numInstrs, 1);
    EXPECT_EQ(f->program.code[0].op, shape.op);
    std::vector<float> expected;
    for (int i = 0; i < shape.paramCount; ++i)
      for (int k = 0; k < rm::paramFloatCount(shape.params[i].type); ++k)
        expected.push_back(shape.params[i].def[k]);
    // The parsed floats, then the shape's compiler-filled extras.
    // (A polygon's and a text's extras are their outline: as long as it is.)
    if (shape.variableExtras)
      ASSERT_GT(f->program.numParams, static_cast<int>(expected.size()));
    else
      ASSERT_EQ(f->program.numParams, static_cast<int>(expected.size()) + shape.extraParams);
    for (size_t i = 0; i < expected.size(); ++i)
      EXPECT_EQ(f->program.params[f->program.code[0].param + i], expected[i]) << "float " << i;
    // An empty value is the same as an empty map.
    auto g = compile(std::string("object:\n  ") + shape.name + ":\n");
    EXPECT_EQ(g->program.numParams, f->program.numParams);
  }
}

TEST(ParserDefaults, EveryShapeParameterCanBeGiven) {
  // Give each parameter a value inside its range, different from its default.
  for (const rm::ShapeEntry& shape : rm::kShapeTable) {
    SCOPED_TRACE(shape.name);
    std::string params;
    std::vector<float> expected;
    for (int i = 0; i < shape.paramCount; ++i) {
      const rm::ParamSpec& p = shape.params[i];
      const int count = rm::paramFloatCount(p.type);
      params += std::string(i ? ", " : "") + p.name + ": ";
      if (count > 1) params += "[";
      for (int k = 0; k < count; ++k) {
        float v = p.def[k] + (p.type == rm::ParamType::Int ? 1.0f : 0.25f);
        if (v > p.maxValue) v = p.def[k] - (p.type == rm::ParamType::Int ? 1.0f : 0.25f);
        std::ostringstream s;
        s << v;
        params += (k ? ", " : "") + s.str();
        expected.push_back(std::stof(s.str()));
      }
      if (count > 1) params += "]";
    }
    const std::string text = std::string("object: {") + shape.name + ": {" + params + "}}\n";
    auto f = compile(text);
    if (!shape.variableExtras)  // (a polygon's and a text's extras are their outline)
      ASSERT_EQ(f->program.numParams, static_cast<int>(expected.size()) + shape.extraParams)
          << params;
    // The parsed values, before a shape's prepare() (the plane normalises its normal).
    const rm::Scene scene = rm::parseScene(text, "<test>");
    ASSERT_EQ(scene.root.params.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i)
      EXPECT_FLOAT_EQ(scene.root.params[i], expected[i]) << params;
  }
}

// ---------------------------------------------------------------------------------------------
// Values given are used.

TEST(ParserValues, RenderSettings) {
  auto f = compile(
      "render:\n  width: 33\n  height: 17\n  spp: 4\n  max_steps: 99\n  max_distance: 12.5\n"
      "  epsilon_mode: absolute\n  epsilon: 0.002\n  step_factor: 0.5\n  normal_epsilon: 1e-4\n"
      "  exposure: 1.5\n  gamma: 1.8\n  seed: 42\nobject: {sphere: {}}\n");
  const rm::RenderSettings& s = f->settings;
  EXPECT_EQ(s.width, 33);
  EXPECT_EQ(s.height, 17);
  EXPECT_EQ(s.spp, 4);
  EXPECT_EQ(s.maxSteps, 99);
  EXPECT_FLOAT_EQ(s.maxDistance, 12.5f);
  EXPECT_EQ(s.epsilonMode, rm::EpsilonMode::Absolute);
  EXPECT_FLOAT_EQ(s.epsilon, 0.002f);
  EXPECT_FLOAT_EQ(s.stepFactor, 0.5f);
  EXPECT_FLOAT_EQ(s.normalEpsilon, 1e-4f);
  EXPECT_FLOAT_EQ(s.exposure, 1.5f);
  EXPECT_FLOAT_EQ(s.gamma, 1.8f);
  EXPECT_EQ(s.seed, 42u);
}

TEST(ParserValues, Camera) {
  auto f = compile(
      "camera:\n  position: [0, 0, 10]\n  target: [0, 0, 0]\n  up: [0, 1, 0]\n"
      "  fov: 90\n  aperture: 0.05\n  focus_distance: 7\nobject: {sphere: {}}\n");
  const rm::Camera& c = f->camera;
  expectVec(c.position, 0, 0, 10);
  expectVec(c.forward, 0, 0, -1);
  expectVec(c.up, 0, 1, 0);
  expectVec(c.right, 1, 0, 0);  // forward x up
  EXPECT_NEAR(c.tanHalfFov, 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(c.aperture, 0.05f);
  EXPECT_FLOAT_EQ(c.focusDistance, 7.0f);
  // An up vector not perpendicular to the view is made so; its length does not matter.
  auto g = compile("camera: {position: [0, -4, 0], up: [0, 3, 3]}\nobject: {sphere: {}}\n");
  expectVec(g->camera.up, 0, 0, 1, 1e-6f);
}

TEST(ParserValues, LightsAndEnvironment) {
  auto f = compile(
      "lights:\n"
      "  - {type: directional, direction: [0, 0, 2], color: [1, 0.5, 0.25], intensity: 2,"
      " shadows: soft, softness: 8}\n"
      "  - {type: point, position: [1, 2, 3], intensity: 0, shadows: none}\n"
      "environment:\n  zenith: [0.1, 0.2, 0.3]\n  horizon: [0.4, 0.5, 0.6]\n"
      "  ground: [0.7, 0.8, 0.9]\n  ambient: [0, 0.1, 0.2]\n"
      "  ambient_occlusion: {strength: 0.5, distance: 0.3, samples: 7}\n"
      "  fog: {density: 0.02, color: [1, 1, 1]}\n"
      "object: {sphere: {}}\n");
  ASSERT_EQ(f->numLights, 2);
  expectVec(f->lights[0].vector, 0, 0, 1);
  expectVec(f->lights[0].radiance, 2, 1, 0.5f);
  EXPECT_EQ(f->lights[0].shadows, rm::ShadowMode::Soft);
  EXPECT_FLOAT_EQ(f->lights[0].softness, 8.0f);
  expectVec(f->lights[1].radiance, 0, 0, 0);
  EXPECT_EQ(f->lights[1].shadows, rm::ShadowMode::None);
  const rm::Environment& e = f->env;
  expectVec(e.zenith, 0.1f, 0.2f, 0.3f);
  expectVec(e.horizon, 0.4f, 0.5f, 0.6f);
  expectVec(e.ground, 0.7f, 0.8f, 0.9f);
  expectVec(e.ambient, 0, 0.1f, 0.2f);
  EXPECT_FLOAT_EQ(e.aoStrength, 0.5f);
  EXPECT_FLOAT_EQ(e.aoDistance, 0.3f);
  EXPECT_EQ(e.aoSamples, 7);
  EXPECT_FLOAT_EQ(e.fogDensity, 0.02f);
  expectVec(e.fogColor, 1, 1, 1);
}

TEST(ParserValues, MaterialKeys) {
  auto f = compile(
      "materials:\n  m: {color: [0.1, 0.2, 0.3], color2: [0.4, 0.5, 0.6], specular: 0.7,"
      " shininess: 8, coloring: orbit_trap, color_scale: 2, color_offset: -0.5}\n"
      "object: {sphere: {}, material: m}\n");
  ASSERT_EQ(f->program.numMaterials, 2);
  const rm::Material& m = f->program.materials[1];
  EXPECT_FLOAT_EQ(m.color[0], 0.1f);
  EXPECT_FLOAT_EQ(m.color[2], 0.3f);
  EXPECT_FLOAT_EQ(m.color2[1], 0.5f);
  EXPECT_FLOAT_EQ(m.specular, 0.7f);
  EXPECT_FLOAT_EQ(m.shininess, 8.0f);
  EXPECT_EQ(m.coloring, rm::Coloring::OrbitTrap);
  EXPECT_FLOAT_EQ(m.colorScale, 2.0f);
  EXPECT_FLOAT_EQ(m.colorOffset, -0.5f);
}

TEST(ParserValues, SphereRadius) {
  auto f = compile("object: {sphere: {radius: 0.75}}\n");
  EXPECT_NEAR(distance(*f, 2, 0, 0), 1.25f, 1e-6f);
  EXPECT_NEAR(distance(*f, 0, 0, 0), -0.75f, 1e-6f);
}

TEST(ParserValues, TranslateMovesTheField) {
  auto f = compile("object:\n  sphere: {radius: 0.5}\n  translate: [1, 2, 3]\n");
  for (const rm::Vec3f& p : probePoints()) {
    const float exact =
        std::sqrt((p.x - 1) * (p.x - 1) + (p.y - 2) * (p.y - 2) + (p.z - 3) * (p.z - 3)) - 0.5f;
    EXPECT_NEAR(rm::distanceAt(f->program, p), exact, 1e-5f);
  }
  EXPECT_NEAR(distance(*f, 1, 2, 3), -0.5f, 1e-6f);
}

TEST(ParserValues, ScaleScalesTheField) {
  auto f = compile("object:\n  sphere: {radius: 1}\n  scale: 2.5\n");
  EXPECT_NEAR(distance(*f, 4, 0, 0), 1.5f, 1e-5f);
  EXPECT_NEAR(distance(*f, 0, 0, 1), -1.5f, 1e-5f);
}

TEST(ParserValues, PlaneNormalAndOffset) {
  // The solid is the half-space below dot(p, normal) = offset.
  auto f = compile("object: {plane: {normal: [0, 0, 2], offset: 1}}\n");
  EXPECT_NEAR(distance(*f, 5, 5, 3), 2.0f, 1e-6f);
  EXPECT_NEAR(distance(*f, 0, 0, 0), -1.0f, 1e-6f);
}

TEST(ParserValues, OtherPrimitives) {
  auto box = compile("object: {box: {size: [1, 2, 3]}}\n");
  EXPECT_NEAR(distance(*box, 3, 0, 0), 2.0f, 1e-6f);
  EXPECT_NEAR(distance(*box, 0, 4, 0), 2.0f, 1e-6f);
  EXPECT_NEAR(distance(*box, 0, 0, 5), 2.0f, 1e-6f);
  auto torus = compile("object: {torus: {major_radius: 2, minor_radius: 0.5}}\n");
  EXPECT_NEAR(distance(*torus, 0, 2, 0), -0.5f, 1e-6f);
  EXPECT_NEAR(distance(*torus, 0, 0, 0), 1.5f, 1e-6f);  // the hole is around z
  auto cyl = compile("object: {cylinder: {radius: 1, half_height: 2}}\n");
  EXPECT_NEAR(distance(*cyl, 0, 0, 3), 1.0f, 1e-6f);
  EXPECT_NEAR(distance(*cyl, 3, 0, 0), 2.0f, 1e-6f);
  auto cap = compile("object: {capsule: {a: [-1, 0, 0], b: [1, 0, 0], radius: 0.5}}\n");
  EXPECT_NEAR(distance(*cap, 3, 0, 0), 1.5f, 1e-6f);
  EXPECT_NEAR(distance(*cap, 0, 0, 2), 1.5f, 1e-6f);
}

TEST(ParserValues, EulerAnglesAgreeWithAxisAngle) {
  const std::string shape = "  box: {size: [1, 0.5, 0.25]}\n";
  const struct {
    const char* euler;
    const char* axisAngle;
  } cases[] = {
      {"[30, 0, 0]", "{axis: [1, 0, 0], angle: 30}"},
      {"[0, 45, 0]", "{axis: [0, 1, 0], angle: 45}"},
      {"[0, 0, -60]", "{axis: [0, 0, 2], angle: -60}"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.euler);
    auto a = compile("object:\n" + shape + "  rotate: " + c.euler + "\n");
    auto b = compile("object:\n" + shape + "  rotate: " + c.axisAngle + "\n");
    expectSameField(*a, *b);
  }
  // [x, y, z]: about x first, then y, then z (fixed axes), i.e. the same as nesting a z rotation
  // around a y rotation around an x rotation.
  auto euler = compile("object:\n" + shape + "  rotate: [30, 45, 60]\n");
  auto nested = compile(
      "object:\n  rotate: {axis: [0, 0, 1], angle: 60}\n  union:\n"
      "    - rotate: {axis: [0, 1, 0], angle: 45}\n      union:\n"
      "        - rotate: {axis: [1, 0, 0], angle: 30}\n"
      "          box: {size: [1, 0.5, 0.25]}\n");
  expectSameField(*euler, *nested);
  // And not the other order.
  auto reversed = compile(
      "object:\n  rotate: {axis: [1, 0, 0], angle: 30}\n  union:\n"
      "    - rotate: {axis: [0, 1, 0], angle: 45}\n      union:\n"
      "        - rotate: {axis: [0, 0, 1], angle: 60}\n"
      "          box: {size: [1, 0.5, 0.25]}\n");
  float maxDiff = 0.0f;
  for (const rm::Vec3f& p : probePoints())
    maxDiff = std::max(maxDiff, std::fabs(rm::distanceAt(euler->program, p) -
                                          rm::distanceAt(reversed->program, p)));
  EXPECT_GT(maxDiff, 0.05f);
}

TEST(ParserValues, RotationIsRightHanded) {
  // A segment along +x, turned +90 degrees about z, lies along +y.
  const std::string cap = "  capsule: {a: [0, 0, 0], b: [1, 0, 0], radius: 0.1}\n";
  for (const char* rot : {"[0, 0, 90]", "{axis: [0, 0, 1], angle: 90}"}) {
    SCOPED_TRACE(rot);
    auto f = compile("object:\n" + cap + "  rotate: " + rot + "\n");
    EXPECT_NEAR(distance(*f, 0, 1, 0), -0.1f, 1e-5f);
    EXPECT_NEAR(distance(*f, 1, 0, 0), 0.9f, 1e-5f);   // nearest: the end at the origin
    EXPECT_NEAR(distance(*f, 0, -1, 0), 0.9f, 1e-5f);  // not along -y either
  }
  // +90 about x takes +y to +z.
  auto g = compile(
      "object:\n  capsule: {a: [0, 0, 0], b: [0, 1, 0], radius: 0.1}\n"
      "  rotate: [90, 0, 0]\n");
  EXPECT_NEAR(distance(*g, 0, 0, 1), -0.1f, 1e-5f);
}

TEST(ParserValues, ModifierOrderOnOneNode) {
  // translate is outermost: the sphere is scaled about its own centre, then moved.
  auto f = compile("object:\n  sphere: {radius: 1}\n  translate: [3, 0, 0]\n  scale: 2\n");
  EXPECT_NEAR(distance(*f, 3, 0, 0), -2.0f, 1e-5f);
  EXPECT_NEAR(distance(*f, 6, 0, 0), 1.0f, 1e-5f);
  // Translate, then rotate: the object is rotated about its own origin, then moved.
  auto g = compile(
      "object:\n  capsule: {a: [0, 0, 0], b: [1, 0, 0], radius: 0.1}\n"
      "  translate: [5, 0, 0]\n  rotate: [0, 0, 90]\n");
  EXPECT_NEAR(distance(*g, 5, 1, 0), -0.1f, 1e-5f);
  // Mirror inside translate: the mirrored pair is centred on the translation.
  auto h = compile(
      "object:\n  union:\n    - sphere: {radius: 0.5}\n      translate: [2, 0, 0]\n"
      "  translate: [10, 0, 0]\n  mirror: x\n");
  EXPECT_NEAR(distance(*h, 8, 0, 0), -0.5f, 1e-5f);
  EXPECT_NEAR(distance(*h, 12, 0, 0), -0.5f, 1e-5f);
  EXPECT_GT(distance(*h, -8, 0, 0), 1.0f);
  // Repeat inside scale: the copies are scaled along with the object (period 1 becomes 2).
  auto r =
      compile("object:\n  sphere: {radius: 0.25}\n  scale: 2\n  repeat: {period: [1, 0, 0]}\n");
  EXPECT_NEAR(distance(*r, 2, 0, 0), -0.5f, 1e-5f);
  EXPECT_NEAR(distance(*r, 1, 0, 0), 0.5f, 1e-5f);
  // Repeat inside rotate: a row of copies along x, then turned.
  auto m = compile(
      "object:\n  union:\n    - sphere: {radius: 0.25}\n      translate: [1, 0, 0]\n"
      "  rotate: [0, 0, 90]\n  repeat: {period: [3, 0, 0]}\n");
  // The repeated row of spheres (x = 1 + 3k) is rotated onto the y axis: y = 1 + 3k.
  EXPECT_NEAR(distance(*m, 0, 4, 0), -0.25f, 1e-5f);
  EXPECT_NEAR(distance(*m, 0, -2, 0), -0.25f, 1e-5f);
  EXPECT_GT(distance(*m, 4, 0, 0), 1.0f);
}

TEST(ParserValues, MirrorAxes) {
  auto f = compile(
      "object:\n  union:\n    - sphere: {radius: 0.5}\n      translate: [1, 1, 1]\n"
      "  mirror: [x, z]\n");
  EXPECT_NEAR(distance(*f, -1, 1, -1), -0.5f, 1e-5f);
  EXPECT_NEAR(distance(*f, 1, 1, -1), -0.5f, 1e-5f);
  EXPECT_GT(distance(*f, 1, -1, 1), 1.0f);  // y is not mirrored
}

TEST(ParserValues, RepeatPeriodAndLimit) {
  auto f = compile("object:\n  sphere: {radius: 0.25}\n  repeat: {period: [1, 0, 0]}\n");
  EXPECT_NEAR(distance(*f, 7, 0, 0), -0.25f, 1e-5f);
  EXPECT_NEAR(distance(*f, -7.5f, 0, 0), 0.25f, 1e-5f);
  EXPECT_NEAR(distance(*f, 0, 2, 0), 1.75f, 1e-5f);  // no repetition along y
  auto g = compile(
      "object:\n  sphere: {radius: 0.25}\n  repeat: {period: [1, 1, 0], limit: [2, 0, 5]}\n");
  EXPECT_NEAR(distance(*g, 2, 0, 0), -0.25f, 1e-5f);
  EXPECT_NEAR(distance(*g, -2, 0, 0), -0.25f, 1e-5f);
  EXPECT_NEAR(distance(*g, 4, 0, 0), 1.75f, 1e-5f);  // 2 copies each side: the last is at 2
  EXPECT_NEAR(distance(*g, 0, 1, 0), 0.75f, 1e-5f);  // limit 0: just the original along y
}

TEST(ParserValues, CombinationsAndBlend) {
  const std::string two =
      "    - sphere: {radius: 1}\n      translate: [-1.5, 0, 0]\n"
      "    - sphere: {radius: 1}\n      translate: [1.5, 0, 0]\n";
  auto sharp = compile("object:\n  union:\n" + two);
  EXPECT_NEAR(distance(*sharp, 0, 0, 0), 0.5f, 1e-5f);
  auto smooth = compile("object:\n  blend: 0.4\n  union:\n" + two);
  EXPECT_NEAR(distance(*smooth, 0, 0, 0), 0.5f - 0.4f / 4.0f, 1e-5f);  // min - k/4 where equal
  EXPECT_NEAR(distance(*smooth, 3, 0, 0), 0.5f, 1e-5f);  // far from the seam: unchanged
  // objects: is a union.
  auto list = compile("objects:\n" + two);
  expectSameField(*sharp, *list);
  // Subtraction: the first minus the rest.
  auto sub = compile(
      "object:\n  subtraction:\n    - box: {size: [1, 1, 1]}\n"
      "    - sphere: {radius: 0.5}\n");
  EXPECT_NEAR(distance(*sub, 0, 0, 0), 0.5f, 1e-5f);
  EXPECT_NEAR(distance(*sub, 0, 0, 0.75f), -0.25f, 1e-5f);
  auto inter = compile(
      "object:\n  intersection:\n    - box: {size: [1, 1, 1]}\n"
      "    - sphere: {radius: 1.2}\n");
  EXPECT_NEAR(distance(*inter, 0, 0, 3), 2.0f, 1e-5f);
  EXPECT_NEAR(distance(*inter, 2, 2, 2), std::sqrt(12.0f) - 1.2f, 1e-5f);
}

TEST(ParserValues, NamedAndInlineMaterials) {
  auto named = compile(
      "materials:\n  red: {color: [1, 0, 0], specular: 0.5}\n"
      "objects:\n  - {sphere: {}, material: red}\n  - {box: {}, material: red}\n");
  auto inl = compile(
      "objects:\n  - {sphere: {}, material: {color: [1, 0, 0], specular: 0.5}}\n"
      "  - {box: {}, material: {color: [1, 0, 0], specular: 0.5}}\n");
  // A named material is one entry, shared; each inline material is its own.
  EXPECT_EQ(named->program.numMaterials, 2);
  EXPECT_EQ(shapeMaterials(*named), (std::vector<int>{1, 1}));
  EXPECT_EQ(inl->program.numMaterials, 3);
  EXPECT_EQ(shapeMaterials(*inl), (std::vector<int>{1, 2}));
  for (int i : {1, 2}) {
    const rm::Material& a = named->program.materials[1];
    const rm::Material& b = inl->program.materials[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a.color[k], b.color[k]);
      EXPECT_EQ(a.color2[k], b.color2[k]);
    }
    EXPECT_EQ(a.specular, b.specular);
    EXPECT_EQ(a.shininess, b.shininess);  // unspecified keys take the defaults
    EXPECT_EQ(a.shininess, 32.0f);
    EXPECT_EQ(a.coloring, b.coloring);
    EXPECT_EQ(a.colorScale, b.colorScale);
  }
  // A material defined but not used still occupies its slot.
  EXPECT_EQ(compile("materials: {a: {}, b: {}}\nobject: {sphere: {}, material: b}\n")
                ->program.numMaterials,
            3);
}

TEST(ParserValues, MaterialsAreInherited) {
  auto f = compile(
      "materials:\n  red: {color: [1, 0, 0]}\n  blue: {color: [0, 0, 1]}\n"
      "objects:\n"
      "  - sphere: {}\n"  // no material: the default (0)
      "  - union:\n"
      "      - box: {}\n"                            // inherits red
      "      - torus: {}\n        material: blue\n"  // its own
      "      - union:\n          - cylinder: {}\n"   // inherits red through two levels
      "    material: red\n");
  EXPECT_EQ(shapeMaterials(*f), (std::vector<int>{0, 1, 2, 1}));
}

TEST(ParserValues, MaterialsMayFollowTheObject) {
  // Materials may be defined after the object that uses them.
  auto f = compile("object: {sphere: {}, material: m}\nmaterials: {m: {specular: 0.9}}\n");
  EXPECT_FLOAT_EQ(f->program.materials[1].specular, 0.9f);
}

TEST(ParserValues, ErrorMessagesFromText) {
  // Errors name the file given to parseScene.
  try {
    rm::parseScene("object: {sphere: {radius: 0}}\n", "mine.yaml");
    FAIL() << "no error";
  } catch (const rm::SceneError& e) {
    EXPECT_EQ(e.file(), "mine.yaml");
    EXPECT_STREQ(e.what(),
                 "mine.yaml:1:27: error: object.sphere.radius: expected a number greater than 0 "
                 "and at most 1e9, got 0");
  }
}

// Any non-zero length is allowed for directions and normals, down to the smallest float: they are
// normalised in double.
TEST(ParserValues, TinyVectorsKeepTheirDirection) {
  const rm::Scene s = rm::parseScene(
      "camera: {position: [0, -4, 0], direction: [0, 1e-11, 0], up: [0, 0, 3e-30]}\n"
      "lights: [{type: directional, direction: [2e-38, 0, 2e-38]}]\n"
      "object: {plane: {normal: [0, 0, 1e-37], offset: -1}}\n",
      "<test>");
  EXPECT_EQ(s.camera.forward.y, 1.0f);
  EXPECT_EQ(s.camera.up.z, 1.0f);
  EXPECT_NEAR(s.lights[0].vector.x, 0.70710678f, 1e-7f);
  const auto f = rm::compileScene(s);
  EXPECT_EQ(f->program.params[2], 1.0f);  // the plane's normal, made unit length
  EXPECT_FLOAT_EQ(rm::distanceAt(f->program, rm::Vec3f(0.0f, 0.0f, 0.5f)), 1.5f);
}

// ---------------------------------------------------------------------------------------------
// docs/scene-format.md: its examples parse, and it lists every shape parameter with its default.

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string formatDefault(const rm::ParamSpec& p) {
  auto num = [](float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", static_cast<double>(v));
    return std::string(buf);
  };
  const int count = rm::paramFloatCount(p.type);
  if (count == 1) return num(p.def[0]);
  std::string s = "[";
  for (int i = 0; i < count; ++i) s += (i ? ", " : "") + num(p.def[i]);
  return s + "]";
}

}  // namespace

TEST(ParserDocs, EveryYamlExampleParses) {
  const std::string doc = readFile(kSource / "docs" / "scene-format.md");
  ASSERT_FALSE(doc.empty());
  size_t pos = 0;
  int count = 0;
  while ((pos = doc.find("```yaml\n", pos)) != std::string::npos) {
    pos += 8;
    const size_t end = doc.find("```", pos);
    ASSERT_NE(end, std::string::npos);
    const std::string block = doc.substr(pos, end - pos);
    const int line = 1 + static_cast<int>(std::count(doc.begin(), doc.begin() + pos, '\n'));
    try {
      rm::compileScene(rm::parseScene(
          block, "docs/scene-format.md (the block at line " + std::to_string(line) + ")"));
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what() << "\n" << block;
    }
    pos = end + 3;
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(ParserDocs, EveryShapeParameterIsDocumentedWithItsDefault) {
  const std::string doc = readFile(kSource / "docs" / "scene-format.md");
  for (const rm::ShapeEntry& shape : rm::kShapeTable) {
    SCOPED_TRACE(shape.name);
    const std::string heading = std::string("#### `") + shape.name + "`\n";
    const size_t start = doc.find(heading);
    if (start == std::string::npos) {
      ADD_FAILURE() << "no section '" << heading << "'";
      continue;
    }
    const size_t end = std::min(doc.find("\n#", start + heading.size()), doc.size());
    const std::string section = doc.substr(start, end - start);
    for (int i = 0; i < shape.paramCount; ++i) {
      const rm::ParamSpec& p = shape.params[i];
      const std::string type = p.type == rm::ParamType::Float  ? "number"
                               : p.type == rm::ParamType::Int  ? "integer"
                               : p.type == rm::ParamType::Vec3 ? "vector"
                                                               : "4 numbers";
      const std::string row =
          std::string("\n| `") + p.name + "` | " + type + " | " + formatDefault(p) + " |";
      EXPECT_NE(section.find(row), std::string::npos)
          << "expected a row starting " << row.substr(1);
    }
  }
}

// A --set value is held to the same limits as a file, at once and with the edit named: an alias
// cycle (which once recursed until the stack overflowed), an alias bomb of 1 KB (which grew to
// gigabytes), a long list (whose bookkeeping once cost memory as its length squared) and a
// second YAML document (whose rest was dropped without a word).
TEST(InputLimits, SetValuesAreHeldToTheFilesLimits) {
  auto editError = [](const std::string& key, const std::string& value) {
    const rm::SceneEdit e{key, value, "--set " + key + "=..."};
    try {
      rm::parseScene("object: {sphere: {}}\n", "<test>", {e});
    } catch (const rm::SceneError& err) {
      return std::string(err.what());
    }
    return std::string("accepted");
  };
  auto expectRefused = [&](const std::string& key, const std::string& value,
                           const std::string& part) {
    const std::string got = editError(key, value);
    EXPECT_NE(got.find("--set " + key + "=...: error: "), std::string::npos) << got;
    EXPECT_NE(got.find(part), std::string::npos) << got;
  };
  expectRefused("a", "&x [1, *x]", "uses a YAML alias inside the list or map it names");
  expectRefused("object", "&a {union: [*a]}", "uses a YAML alias inside the list or map it names");
  std::string bomb = "- &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i)
    bomb += "- &a" + std::to_string(i) + " [" + [&] {
      std::string l;
      for (int k = 0; k < 10; ++k) l += (k ? ", *a" : "*a") + std::to_string(i - 1);
      return l;
    }() + "]\n";
  ASSERT_LT(bomb.size(), 1200u);
  expectRefused("object", bomb, "expands to more than 1,000,000 values");
  std::string list = "[";
  for (int i = 0; i < 30000; ++i) list += (i ? ", " : "") + std::to_string(i);
  list += "]";
  expectRefused("camera.position", list, "expected a list of 3 numbers, got a list of 30000");
  expectRefused("camera.fov", "30\n---\nobject: {box: {}}", "holds one YAML document");
  expectRefused("camera.fov", std::string(2u << 20, '1'), "one value holds at most 1,048,576");
  // Texts on which yaml-cpp's LoadAll loops for ever (a stray ',' or ']' at the top): refused.
  expectRefused("camera.fov", ",nan", "camera.fov: expected a number");
  expectRefused("camera.position", "[0], 1, 2]", "expected a list of 3 numbers");
  expectRefused("camera.fov", "30\n...\nx: 1", "holds one YAML document");
  // A file is held to the same limits, at the position.
  const rm::SceneError e = parseError("camera: {fov: 30}\n---\nobject: {box: {}}\n");
  EXPECT_EQ(e.line(), 2);  // the "---" that starts it
  EXPECT_NE(std::string(e.what()).find("holds one YAML document"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// render.adaptive (src/engine/adaptive.h): true or false, a noise target, or a map.

TEST(AdaptiveScene, TrueANumberOrAMap) {
  const std::string object = "object: {sphere: {}}\n";
  rm::RenderSettings s = compile(object)->settings;
  EXPECT_EQ(s.adaptive, 0);
  s = compile("render: {adaptive: true}\n" + object)->settings;
  EXPECT_EQ(s.adaptive, 1);
  EXPECT_FLOAT_EQ(s.adaptiveNoise, 0.01f);
  EXPECT_EQ(s.adaptiveMinSamples, 8);
  s = compile("render: {adaptive: 0.005}\n" + object)->settings;
  EXPECT_EQ(s.adaptive, 1);
  EXPECT_FLOAT_EQ(s.adaptiveNoise, 0.005f);
  s = compile("render: {adaptive: {noise: 0.02, min_samples: 16}}\n" + object)->settings;
  EXPECT_EQ(s.adaptive, 1);
  EXPECT_FLOAT_EQ(s.adaptiveNoise, 0.02f);
  EXPECT_EQ(s.adaptiveMinSamples, 16);
  EXPECT_EQ(compile("render: {adaptive: false}\n" + object)->settings.adaptive, 0);
  // --set reaches it like any key.
  const rm::Scene edited =
      rm::parseScene(object, "<test>", {{"render.adaptive", "0.03", "--set render.adaptive"}});
  EXPECT_EQ(edited.settings.adaptive, 1);
  EXPECT_FLOAT_EQ(edited.settings.adaptiveNoise, 0.03f);
}

TEST(AdaptiveScene, BadValuesSayWhereAndWhat) {
  struct Bad {
    const char* value;
    int column;
    const char* says;
  };
  for (const Bad& b : {Bad{"yes", 20, "render.adaptive: expected true, false, a noise target"},
                       Bad{"[0.01]", 20, "render.adaptive: expected true, false"},
                       Bad{"2", 20, "render.adaptive: expected a number from 0 to 1"},
                       Bad{"-0.1", 20, "render.adaptive: expected a number from 0 to 1"},
                       Bad{"{noise: high}", 28, "render.adaptive.noise: expected a number"},
                       Bad{"{min_samples: 12}", 34, "expected a power of two"},
                       Bad{"{min_samples: 1}", 34, "render.adaptive.min_samples"},
                       Bad{"{samples: 8}", 21, "unknown key 'samples' in render.adaptive"}}) {
    SCOPED_TRACE(b.value);
    const rm::SceneError e =
        parseError(std::string("render: {adaptive: ") + b.value + "}\nobject: {sphere: {}}\n");
    EXPECT_EQ(e.line(), 1) << e.what();
    EXPECT_EQ(e.column(), b.column) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos) << e.what();
  }
}
