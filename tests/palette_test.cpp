// Palettes: the kernel's lookup (render/palette.h) at its stops and between them, repeating and
// clamped, on scalars and packets; a two-colour palette is the old gradient, bit for bit; the
// parser's `palette` keys, limits and messages; coloring: position; the colours of a
// Mandelbulber palette (scene/palette.h); and a small render coloured by a palette.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "backends/backends.h"
#include "core/simd_lanes.h"
#include "render/palette.h"
#include "scene/fields.h"
#include "scene/palette.h"
#include "scene/scene.h"
#include "test_support.h"

namespace {

using rm::Vec3f;

// A program holding one material with the palette `stops`.
struct OnePalette {
  rm::Program prog{};
  rm::Material mt{};

  OnePalette(const std::vector<Vec3f>& colors, const std::vector<float>& at, bool repeat) {
    const auto stops = rm::paletteStops(colors, at, repeat);
    for (size_t i = 0; i < stops.size(); ++i) prog.palette[i] = stops[i];
    prog.numPaletteStops = static_cast<int>(stops.size());
    mt = rm::defaultMaterial();
    mt.coloring = rm::Coloring::OrbitTrap;
    mt.paletteCount = static_cast<int>(stops.size());
    mt.paletteRepeat = repeat ? 1 : 0;
  }
  Vec3f at(float t) const {
    return rm::paletteColor(prog.palette, mt.paletteCount, mt.paletteRepeat != 0, t);
  }
};

void expectColor(const Vec3f& got, const Vec3f& want, float tol = 1e-6f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

const Vec3f kRed(1, 0, 0), kGreen(0, 1, 0), kBlue(0, 0, 1);

// The scene's error message contains `text`, at line:column.
void expectError(const std::string& scene, int line, int column, const std::string& text) {
  SCOPED_TRACE(scene);
  const rm::SceneError e = rm::test::parseError(scene);
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.column(), column) << e.what();
  EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
}

std::string sphereWith(const std::string& material) {
  return "object: {sphere: {}, material: " + material + "}\n";
}

TEST(PaletteKernel, ClampedColoursAtAndBetweenStops) {
  const OnePalette p({kRed, kGreen, kBlue}, {}, false);  // at 0, 0.5, 1
  expectColor(p.at(0.0f), kRed);
  expectColor(p.at(0.5f), kGreen);
  expectColor(p.at(1.0f), kBlue);
  // Midpoints: the average in linear light (not in display values).
  expectColor(p.at(0.25f), Vec3f(0.5f, 0.5f, 0.0f));
  expectColor(p.at(0.75f), Vec3f(0.0f, 0.5f, 0.5f));
  expectColor(p.at(0.6f), Vec3f(0.0f, 0.8f, 0.2f));
  // Beyond the ends: the end colours.
  expectColor(p.at(-3.0f), kRed);
  expectColor(p.at(7.0f), kBlue);
  expectColor(p.at(1e30f), kBlue);
}

TEST(PaletteKernel, RepeatingColoursWrapFromTheLastToTheFirst) {
  const OnePalette p({kRed, kGreen, kBlue}, {}, true);  // at 0, 1/3, 2/3, red again at 1
  expectColor(p.at(0.0f), kRed);
  expectColor(p.at(1.0f / 3.0f), kGreen, 1e-5f);
  expectColor(p.at(2.0f / 3.0f), kBlue, 1e-5f);
  expectColor(p.at(0.5f), Vec3f(0.0f, 0.5f, 0.5f), 1e-5f);
  expectColor(p.at(5.0f / 6.0f), Vec3f(0.5f, 0.0f, 0.5f), 1e-5f);  // across the wrap
  // Every whole number of t is the same place; negative t too.
  for (float t : {0.1f, 0.45f, 0.9f}) {
    expectColor(p.at(t + 3.0f), p.at(t), 1e-5f);
    expectColor(p.at(t - 2.0f), p.at(t), 1e-5f);
  }
  // A primitive's trap (1e30) and an infinite value stay finite.
  for (float t : {1e30f, -1e30f, INFINITY}) {
    const Vec3f c = p.at(t);
    EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) << t;
  }
}

TEST(PaletteKernel, StopsAtTheirPositionsWithHardEdges) {
  // Red to green over [0.2, 0.4], then a hard edge to blue at 0.4.
  const OnePalette p({kRed, kGreen, kBlue, kBlue}, {0.2f, 0.4f, 0.4f, 1.0f}, false);
  expectColor(p.at(0.1f), kRed);
  expectColor(p.at(0.3f), Vec3f(0.5f, 0.5f, 0.0f));
  expectColor(p.at(0.39f), Vec3f(0.05f, 0.95f, 0.0f), 1e-5f);
  expectColor(p.at(0.41f), kBlue);
  // Repeating: the wrap blends the last stop (0.9) into the first (0.2 + 1).
  const OnePalette r({kRed, kGreen}, {0.2f, 0.9f}, true);
  expectColor(r.at(0.9f), kGreen, 1e-5f);
  expectColor(r.at(0.05f), Vec3f(0.5f, 0.5f, 0.0f), 1e-5f);  // halfway from 0.9 to 1.2
  expectColor(r.at(0.55f), Vec3f(0.5f, 0.5f, 0.0f), 1e-5f);
}

TEST(PaletteKernel, TwoColoursAreTheOldGradientBitForBit) {
  const Vec3f a(0.02f, 0.08f, 0.35f), b(0.95f, 0.9f, 0.78f);
  OnePalette p({a, b}, {}, false);
  p.mt.colorScale = 3.2f, p.mt.colorOffset = -3.1f;
  rm::Material gradient = p.mt;
  gradient.paletteCount = 0;
  for (int i = 0; i < 3; ++i) gradient.color[i] = (&a.x)[i], gradient.color2[i] = (&b.x)[i];
  for (float trap = 0.5f; trap < 1.6f; trap += 0.0137f) {
    rm::SurfaceInfo<float> info;
    info.trap = trap;
    const Vec3f got = rm::coloredColor(p.prog, p.mt, info, Vec3f(0.0f));
    const Vec3f old = rm::coloredColor(p.prog, gradient, info, Vec3f(0.0f));
    // What the gradient computed before palettes, written out.
    const float t = rm::clamp(trap * 3.2f + -3.1f, 0.0f, 1.0f);
    const Vec3f want = rm::mix(a, b, t);
    EXPECT_EQ(std::memcmp(&got, &want, sizeof want), 0) << trap;
    EXPECT_EQ(std::memcmp(&old, &want, sizeof want), 0) << trap;
  }
}

TEST(PaletteKernel, PacketsComputeTheScalarsBits) {
  for (bool repeat : {false, true}) {
    const OnePalette p({kRed, Vec3f(0.9f, 0.6f, 0.1f), kBlue, Vec3f(0.1f, 0.7f, 0.6f)},
                       {0.0f, 0.3f, 0.3f, 0.8f}, repeat);
    alignas(64) float t[rm::kPackWidth], x[rm::kPackWidth];
    for (int base = 0; base < 64; base += rm::kPackWidth) {
      for (int i = 0; i < rm::kPackWidth; ++i) t[i] = -1.3f + 0.047f * (base + i);
      const rm::Vec3<rm::FloatPack> c = rm::paletteColor(p.prog.palette, p.mt.paletteCount, repeat,
                                                         rm::FloatPack::load_aligned(t));
      c.x.store_aligned(x);
      for (int i = 0; i < rm::kPackWidth; ++i) EXPECT_EQ(x[i], p.at(t[i]).x) << t[i];
    }
  }
}

TEST(PaletteKernel, PositionColoringByAxisOrDistance) {
  rm::Material mt = rm::defaultMaterial();
  mt.coloring = rm::Coloring::Position;
  const rm::SurfaceInfo<float> info;
  EXPECT_FLOAT_EQ(rm::coloringValue(mt, info, Vec3f(3.0f, 0.0f, 4.0f)), 5.0f);
  mt.colorAxis[2] = 1.0f;
  EXPECT_FLOAT_EQ(rm::coloringValue(mt, info, Vec3f(3.0f, 0.0f, 4.0f)), 4.0f);
}

TEST(PaletteParser, ColoursAndStopsReachTheProgram) {
  auto f = rm::compileScene(rm::parseScene(
      sphereWith("{coloring: position, color_axis: [0, 0, 2], palette: [[1, 0, 0], [0, 1, 0], "
                 "[0, 0, 1]], palette_repeat: true, color_scale: 0.5}"),
      "<test>"));
  const rm::Material& m = f->program.materials[1];
  EXPECT_EQ(m.coloring, rm::Coloring::Position);
  EXPECT_FLOAT_EQ(m.colorAxis[2], 1.0f);  // normalised
  EXPECT_EQ(m.paletteCount, 3);
  EXPECT_EQ(m.paletteRepeat, 1);
  EXPECT_FLOAT_EQ(m.colorScale, 0.5f);
  EXPECT_EQ(f->program.numPaletteStops, 3);
  EXPECT_FLOAT_EQ(f->program.palette[m.paletteStart + 1].at, 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(f->program.palette[m.paletteStart + 2].color[2], 1.0f);

  auto g = rm::compileScene(rm::parseScene(
      "materials:\n"
      "  a: {coloring: orbit_trap, palette: [[1, 1, 1], [0, 0, 0]]}\n"
      "  b: {coloring: iterations, palette: [{at: 0, color: [1, 0, 0]}, {at: 0.25, color: [0, "
      "1, 0]}, {at: 1, color: [0, 0, 1]}]}\n"
      "object: {union: [{sphere: {}, material: a}, {box: {}, material: b}]}\n",
      "<test>"));
  const rm::Material& b = g->program.materials[2];
  EXPECT_EQ(b.paletteStart, 2);  // after a's two
  EXPECT_EQ(b.paletteCount, 3);
  EXPECT_EQ(b.paletteRepeat, 0);
  EXPECT_FLOAT_EQ(b.colorScale, 0.1f);  // iterations' default
  EXPECT_FLOAT_EQ(g->program.palette[3].at, 0.25f);
  EXPECT_FLOAT_EQ(g->program.palette[3].invSpan, 4.0f);
  EXPECT_EQ(g->program.numPaletteStops, 5);
}

// Each mistake is reported at the value it is about (`at`: the text there) with the key's path.
TEST(PaletteParser, MistakesSayWhereAndWhat) {
  struct Case {
    std::string material, at, message;
  };
  std::string seventeen = "[";
  for (int i = 0; i < 17; ++i) seventeen += std::string(i ? ", " : "") + "[0.5, 0.5, 0.5]";
  seventeen += "]";
  const Case cases[] = {
      {"{coloring: orbit_trap, palette: [[1, 0, 0]]}", "[[1, 0, 0]]",
       "material.palette: expected a list of 2 to 16 colours ([r, g, b]) or stops"},
      {"{coloring: orbit_trap, palette: " + seventeen + "}", "[[0.5", "got a list of 17"},
      {"{coloring: orbit_trap, palette: [[1, 0, 0], {at: 1, color: [0, 0, 1]}]}", "{at: 1",
       "material.palette[1]: expected a colour ([r, g, b]) as the first item is, got a map"},
      {"{coloring: orbit_trap, palette: [{at: 0.5, color: [1, 0, 0]}, {at: 0.25, color: [0, 0, "
       "1]}]}",
       "0.25",
       "material.palette[1].at: the stops go in order of `at`, and 0.25 comes before the stop "
       "before it (at 0.5)"},
      {"{coloring: orbit_trap, palette: [{at: 0, color: [1, 0, 0]}, {at: 1.5, color: [0, 0, 1]}]}",
       "1.5", "material.palette[1].at: expected a number from 0 to 1, got 1.5"},
      {"{coloring: orbit_trap, palette: [{at: 0}, {at: 1}]}", "{at: 0}",
       "material.palette[0]: a stop needs `at` (0 to 1) and `color`"},
      {"{coloring: orbit_trap, palette: [[1, 0, 0], [0, 0, -1]]}", "-1",
       "material.palette[1][2]: expected a number from 0"},
      {"{palette: [[1, 0, 0], [0, 0, 1]]}", "[[1",
       "material.palette: a palette needs a `coloring`"},
      {"{coloring: iterations, color2: [1, 1, 1], palette: [[1, 0, 0], [0, 0, 1]]}", "[1, 1, 1]",
       "material.color2: not with a palette"},
      {"{coloring: iterations, palette_repeat: true}", "true",
       "material.palette_repeat: only with a palette"},
      {"{coloring: orbit_trap, palette: [[1, 0, 0], [0, 0, 1]], palette_repeat: yes}", "yes",
       "material.palette_repeat: expected one of true, false, got 'yes'"},
      {"{coloring: orbit_trap, color_axis: [0, 0, 1]}", "[0, 0, 1]",
       "material.color_axis: only with `coloring: position`"},
      {"{coloring: position, color_axis: [0, 0, 0]}", "[0, 0, 0]",
       "material.color_axis: expected a non-zero vector"},
  };
  for (const Case& c : cases) {
    const std::string scene = sphereWith(c.material);
    expectError(scene, 1, static_cast<int>(scene.find(c.at)) + 1, c.message);
  }
}

TEST(PaletteParser, AScenesPalettesShareTheirLimit) {
  std::string palette = "[";
  for (int i = 0; i < 16; ++i) palette += std::string(i ? ", " : "") + "[0.5, 0.5, 0.5]";
  palette += "]";
  std::string scene = "materials:\n";
  for (int m = 0; m < 9; ++m)
    scene += "  m" + std::to_string(m) + ": {coloring: orbit_trap, palette: " + palette + "}\n";
  scene += "object: {sphere: {}}\n";
  // Eight full palettes fit (128 colours); the ninth is refused, at its palette.
  const int column = static_cast<int>(std::string("  m8: {coloring: orbit_trap, palette: ").size());
  expectError(scene, 10, column + 1,
              "materials.m8.palette: a scene's palettes hold at most 128 colours together (128 "
              "before this one)");
}

// A Mandelbulb with the material keys `keys`, compiled.
std::unique_ptr<rm::CompiledScene> bulbWith(const std::string& keys) {
  return rm::compileScene(
      rm::parseScene("object: {mandelbulb: {}, material: {" + keys + "}}\n", "<test>"));
}

TEST(MandelbulberPalette, HexColoursInLinearLight) {
  EXPECT_FLOAT_EQ(rm::srgbToLinear(0), 0.0f);
  EXPECT_FLOAT_EQ(rm::srgbToLinear(255), 1.0f);
  EXPECT_NEAR(rm::srgbToLinear(10), 10.0 / 255.0 / 12.92, 1e-7);  // the linear toe
  EXPECT_NEAR(rm::srgbToLinear(128), 0.2158605, 1e-6);
  EXPECT_NEAR(rm::srgbToLinear(0x71), 0.1651322, 1e-6);
  const std::string yaml = rm::mandelbulberPaletteYaml("ff0000 00ff80 000000 ;", 1.0, 0.0, true);
  EXPECT_EQ(yaml.rfind("coloring: orbit_trap, palette: [[1, 0, 0], [0, 1, 0.2158", 0), 0u) << yaml;
  EXPECT_NE(yaml.find("palette_repeat: true"), std::string::npos) << yaml;
  // 5000 trap speed / 256 colour indices per colour, 3 colours a cycle.
  EXPECT_NE(yaml.find("color_scale: 6.51042, color_offset: 0"), std::string::npos) << yaml;
  const std::string clamped = rm::mandelbulberPaletteYaml("ff0000 00ff80 000000", 2.0, 1.0, false);
  EXPECT_NE(clamped.find("color_scale: 19.5312, color_offset: 0.5"), std::string::npos) << clamped;
  EXPECT_NE(clamped.find("palette_repeat: false"), std::string::npos) << clamped;
  for (const char* bad : {"ff0000 zz0000", "1234567", "", " ; ", "-12345"})
    EXPECT_THROW(rm::mandelbulberPaletteYaml(bad, 1.0, 0.0, true), std::invalid_argument) << bad;
}

// The keys put Mandelbulber's colours where Mandelbulber puts them: its colour index is 5000 trap
// speed + 256 offset (shader_surface_color.cpp), colour (index / 256) mod n, blended linearly to
// the next (color_palette.cpp, IndexToColour); at whole colours the two agree exactly.
TEST(MandelbulberPalette, ColoursLandWhereMandelbulberPutsThem) {
  const std::string hex = "717171 503f1e 554b46 e0a040 2050c0";
  const int rgb[5] = {0x717171, 0x503f1e, 0x554b46, 0xe0a040, 0x2050c0};
  const double speed = 1.7, offset = 2.25;
  for (bool repeat : {true, false}) {
    const auto f = bulbWith(rm::mandelbulberPaletteYaml(hex, speed, offset, repeat));
    const rm::Material& m = f->program.materials[1];
    ASSERT_EQ(m.paletteCount, 5);
    for (int k = 3; k < 9; ++k) {
      // The trap at which Mandelbulber's index reaches colour k exactly.
      const double trap = (256.0 * k - 256.0 * offset) / (5000.0 * speed);
      rm::SurfaceInfo<float> info;
      info.trap = static_cast<float>(trap);
      const Vec3f c = rm::coloredColor(f->program, m, info, Vec3f(0.0f));
      const int i = repeat ? k % 5 : std::min(k, 4);
      SCOPED_TRACE(std::to_string(k) + (repeat ? " repeating" : " clamped"));
      expectColor(c,
                  Vec3f(rm::srgbToLinear(rgb[i] >> 16), rm::srgbToLinear((rgb[i] >> 8) & 255),
                        rm::srgbToLinear(rgb[i] & 255)),
                  2e-4f);
    }
  }
}

TEST(MandelbulberPalette, LongPalettesAreResampled) {
  std::string hex;
  for (int i = 0; i < 40; ++i) hex += (i % 2 ? "ffffff " : "000000 ");
  const std::string yaml = rm::mandelbulberPaletteYaml(hex, 1.0, 0.0, true);
  const auto f = bulbWith(yaml);
  EXPECT_EQ(f->program.materials[1].paletteCount, rm::kMaxPaletteColors);
  // The cycle is still 40 of Mandelbulber's colours long.
  EXPECT_NE(yaml.find("color_scale: 0.488281"), std::string::npos) << yaml;
  // One colour is a palette of that colour.
  const std::string one = rm::mandelbulberPaletteYaml("ff0000", 1.0, 0.0, false);
  EXPECT_NE(one.find("palette: [[1, 0, 0], [1, 0, 0]]"), std::string::npos) << one;
}

// A ball lit by ambient light alone, coloured by height along z through red, green and blue:
// its bottom red, its middle green, its top blue, on the packet and the scalar renderer alike.
TEST(PaletteRender, ABallColouredByHeight) {
  const std::string scene =
      "render: {width: 16, height: 16, spp: 1}\n"
      "camera: {position: [0, -4, 0], target: [0, 0, 0], fov: 35}\n"
      "lights: []\n"
      "environment: {ambient: [1, 1, 1], ambient_occlusion: {strength: 0}, zenith: [0, 0, 0], "
      "horizon: [0, 0, 0], ground: [0, 0, 0]}\n"
      "object: {sphere: {radius: 1}, material: {specular: 0, coloring: position, color_axis: [0, "
      "0, 1], color_scale: 0.5, color_offset: 0.5, palette: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}\n";
  const std::shared_ptr<const rm::CompiledScene> compiled =
      rm::compileScene(rm::parseScene(scene, "<test>"));
  const rm::RenderJob job = rm::wholeImageJob(compiled);
  rm::FilmRegion packets = rm::filmFor(job), scalar = rm::filmFor(job);
  rm::makeRenderer(rm::Backend::Cpu, 1)->render(job, packets);
  rm::makeRenderer(rm::Backend::CpuScalar, 1)->render(job, scalar);
  const Vec3f top = packets.pixel(8, 2).color, middle = packets.pixel(8, 8).color,
              bottom = packets.pixel(8, 13).color;
  EXPECT_GT(top.z, 0.5f);
  EXPECT_LT(top.x, 0.05f);
  EXPECT_GT(middle.y, 0.8f);
  EXPECT_GT(bottom.x, 0.5f);
  EXPECT_LT(bottom.z, 0.05f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      const Vec3f a = packets.pixel(x, y).color, b = scalar.pixel(x, y).color;
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << x << ", " << y;
    }
}

// The explorer's panel: a palette's colours are colour controls, palette_repeat a switch, and the
// keys a palette excludes (color, color2) are not offered.
TEST(PaletteFields, ThePanelShowsTheColoursAndTheSwitch) {
  const std::string text =
      "materials:\n"
      "  reef: {coloring: orbit_trap, palette: [[0, 0, 0.1], [0.9, 0.6, 0.2]]}\n"
      "  strata: {coloring: position, palette: [{at: 0, color: [1, 0, 0]}, {at: 1, color: [0, 0, "
      "1]}]}\n"
      "object: {union: [{sphere: {}, material: reef}, {box: {}, material: strata}]}\n";
  std::map<std::string, rm::SceneField> byKey;
  for (const rm::SceneField& f : rm::sceneFields(text, "<test>")) byKey[f.key] = f;
  ASSERT_TRUE(byKey.count("materials.reef.palette[1]"));
  EXPECT_EQ(byKey["materials.reef.palette[1]"].kind, rm::SceneField::Color);
  EXPECT_EQ(byKey["materials.reef.palette[1]"].label, "palette #2");
  ASSERT_TRUE(byKey.count("materials.reef.palette_repeat"));
  EXPECT_EQ(byKey["materials.reef.palette_repeat"].kind, rm::SceneField::Bool);
  EXPECT_FALSE(byKey.count("materials.reef.color2"));
  EXPECT_FALSE(byKey.count("materials.reef.color"));
  EXPECT_FALSE(byKey.count("materials.reef.color_axis"));
  ASSERT_TRUE(byKey.count("materials.strata.palette[0].at"));
  EXPECT_EQ(byKey["materials.strata.palette[0].at"].kind, rm::SceneField::Float);
  EXPECT_FLOAT_EQ(byKey["materials.strata.palette[0].at"].max, 1.0f);
  EXPECT_EQ(byKey["materials.strata.palette[1].color"].kind, rm::SceneField::Color);
  ASSERT_TRUE(byKey.count("materials.strata.color_axis"));
  EXPECT_EQ(byKey["materials.strata.color_axis"].kind, rm::SceneField::Vec3);
}

}  // namespace
