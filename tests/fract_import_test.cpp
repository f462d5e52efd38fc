// The Mandelbulber settings-file importer (src/import/): the file format's corner cases, the
// hybrid sequence's iteration ranges, the camera, and hostile files.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "import/fract_import.h"
#include "scene/scene.h"

namespace {

using rm::fract::FractError;
using rm::fract::importFract;

const std::string kHead =
    "# Mandelbulber settings file\n# version 2.20\n# only modified parameters\n";

std::string fract(const std::string& main, const std::string& fractal1 = "") {
  return kHead + "[main_parameters]\n" + main + "[fractal_1]\n" + fractal1;
}

// The error's "line:column: message" for a file that must fail.
std::string failure(const std::string& text) {
  try {
    importFract(text, "t.fract");
  } catch (const FractError& e) {
    return std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": " + e.message();
  }
  return "no error";
}

bool hasNote(const rm::fract::FractImport& im, const std::string& key) {
  for (const auto& n : im.notes)
    if (n.key == key) return true;
  return false;
}

TEST(FractImport, ReadsTheMainValuesWithDecimalCommas) {
  const auto s = rm::parseScene(fract("formula_1 8;\nimage_width 320;\nimage_height 200;\n"
                                      "camera 1,5 -2 0,25;\ntarget 0 0 0;\ncamera_top 0 0 1;\n"
                                      "fov 1;\ndetail_level 2;\n"),
                                "t.fract");
  EXPECT_EQ(s.settings.width, 320);
  EXPECT_EQ(s.settings.height, 200);
  EXPECT_FLOAT_EQ(s.camera.position.x, 1.5f);
  EXPECT_FLOAT_EQ(s.camera.position.z, 0.25f);
  // fov 1 spans the height at distance 1: 2 atan(1/2) vertically.
  EXPECT_NEAR(s.camera.fovDegrees, 2.0 * std::atan(0.5) * 180.0 / M_PI, 1e-4);
  EXPECT_FLOAT_EQ(s.settings.epsilon, 0.5f);  // detail level 2: half a pixel
}

TEST(FractImport, DefaultsStandForWhatTheFileLeavesOut) {
  // Only the formula: Mandelbulber's default camera (3, -6, 2) looking at the origin, 800 x 600.
  const auto s = rm::parseScene(fract("formula_1 8;\n"), "t.fract");
  EXPECT_EQ(s.settings.width, 800);
  EXPECT_EQ(s.settings.height, 600);
  EXPECT_FLOAT_EQ(s.camera.position.y, -6.0f);
  EXPECT_NEAR(s.camera.forward.x, -3.0 / 7.0, 1e-5);
}

TEST(FractImport, KeysItCannotUseAreReportedOneEach) {
  const auto im =
      importFract(fract("formula_1 8;\nsome_future_setting 3;\nfile_destination /tmp/x;\n",
                        "mandelbox_scale 2,5;\nnot_a_mandelbox_key 1;\n"),
                  "t.fract");
  EXPECT_TRUE(hasNote(im, "some_future_setting"));
  EXPECT_TRUE(hasNote(im, "[fractal_1] not_a_mandelbox_key"));
  EXPECT_FALSE(hasNote(im, "[fractal_1] mandelbox_scale"));
  // A setting about files, not the picture, is listed apart.
  ASSERT_EQ(im.unused.size(), 1u);
  EXPECT_EQ(im.unused[0], "file_destination");
  EXPECT_NE(im.yaml.find("mandelbox: {scale: 2.5"), std::string::npos);
}

TEST(FractImport, StrictTurnsNotesIntoErrorsAtTheCommandLine) {
  // The scene records the notes; the command line decides (tests/cli_behaviour.sh).
  const auto s = rm::parseScene(fract("formula_1 8;\nunknown_thing 1;\n"), "t.fract");
  bool found = false;
  for (const std::string& n : s.importNotes)
    found = found || n.find("t.fract:6: unknown_thing: left out") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(FractImport, BadFilesFailAtTheirLineAndColumn) {
  EXPECT_EQ(failure("hello\n"),
            "1:1: expected a Mandelbulber settings file, which starts with "
            "the line '# Mandelbulber settings file'");
  // A line that is no setting is skipped, as Mandelbulber skips it, and reported.
  EXPECT_EQ(failure(fract("formula_1 8;\nsome words here\n")), "no error");
  EXPECT_TRUE(hasNote(importFract(fract("formula_1 8;\nsome words here\n"), "t.fract"),
                      "'some words here'"));
  EXPECT_NE(failure(fract("formula_1 8;\nformula_1 8;\n")).find("given twice"), std::string::npos);
  EXPECT_EQ(failure(fract("formula_1 8;\ncamera 1 2;\n")).substr(0, 7), "6:8: ca");
  EXPECT_NE(failure(fract("formula_1 8;\nimage_width abc;\n")).find("expected a number"),
            std::string::npos);
  EXPECT_NE(failure(kHead + "formula_1 8;\n").find("before the first section"), std::string::npos);
  EXPECT_NE(failure(fract("formula_1 8;\nx\x01y 1;\n")).find("control character"),
            std::string::npos);
  EXPECT_NE(failure(fract("formula_1 8;\nbackground_color_1 fffff 0 0;\n")).find("hexadecimal"),
            std::string::npos);
  EXPECT_NE(failure("Mandelbulber 1.21\nsomething\n").find("Mandelbulber 1"), std::string::npos);
}

TEST(FractImport, AnUnknownFormulaIsAnErrorNamingIt) {
  const std::string e = failure(fract("formula_1 1234567;\n"));
  EXPECT_NE(e.find("formula_1: Mandelbulber's formula 1234567"), std::string::npos) << e;
  EXPECT_EQ(e.substr(0, 5), "5:11:");
}

TEST(FractImport, ANewerVersionIsNotedAndMissingSectionsAreDefaults) {
  const std::string text =
      "# Mandelbulber settings file\n# version 2.31\n[main_parameters]\n"
      "formula_1 8;\n";
  const auto im = importFract(text, "t.fract");
  EXPECT_TRUE(hasNote(im, "version"));
  EXPECT_NE(im.yaml.find("mandelbox: {scale: 2,"), std::string::npos);
}

TEST(FractImport, TheHybridSequenceBecomesIterationRanges) {
  // Slots 1 and 2 in turn, two iterations of slot 2 each time: 1, 2 2, 1, 2 2, ...
  const auto im = importFract(fract("formula_1 8;\nformula_2 8;\nhybrid_fractal_enable true;\n"
                                    "formula_iterations_2 2;\nN 12;\n",
                                    "mandelbox_scale 2;\n[fractal_2]\nmandelbox_scale 3;\n"),
                              "t.fract");
  EXPECT_NE(im.yaml.find("{mandelbox: {scale: 2, "), std::string::npos);
  EXPECT_NE(im.yaml.find("iterations: [1, 10], every: 3}"), std::string::npos) << im.yaml;
  EXPECT_NE(im.yaml.find("iterations: [2, 12], every: 3, run: 2}"), std::string::npos) << im.yaml;
}

TEST(FractImport, TheGlobalFoldingsComeFirstInEveryIteration) {
  // Mandelbulber applies its box and spherical foldings before each iteration's formula.
  const auto im = importFract(fract("formula_1 20;\nbox_folding true;\nbox_folding_limit 3;\n"
                                    "box_folding_value 6,5;\nspherical_folding true;\n"
                                    "spherical_folding_inner 0,25;\n"),
                              "t.fract");
  const size_t box = im.yaml.find("- {box_fold_value: {limit: 3, value: 6.5}}");
  const size_t sphere = im.yaml.find("- {sphere_fold: {min_radius: 0.25, fixed_radius: 1}}");
  const size_t formula = im.yaml.find("- {benesi");
  ASSERT_NE(box, std::string::npos) << im.yaml;
  ASSERT_NE(sphere, std::string::npos) << im.yaml;
  ASSERT_NE(formula, std::string::npos) << im.yaml;
  EXPECT_LT(box, sphere);
  EXPECT_LT(sphere, formula);
  EXPECT_FALSE(hasNote(im, "box_folding_limit"));
  // Switched off, the folds' values change nothing and are not reported.
  const auto off = importFract(fract("formula_1 20;\nbox_folding_limit 3;\n"), "t.fract");
  EXPECT_EQ(off.yaml.find("box_fold_value"), std::string::npos) << off.yaml;
  EXPECT_FALSE(hasNote(off, "box_folding_limit"));
  // Radii the fold cannot use are clamped and said.
  const auto bad = importFract(
      fract("formula_1 20;\nspherical_folding true;\nspherical_folding_inner 0;\n"), "t.fract");
  EXPECT_TRUE(hasNote(bad, "spherical_folding_inner"));
  EXPECT_NO_THROW(rm::parseScene(bad.yaml, "t.yaml"));
}

TEST(FractImport, TheLimitsCutTheFractalWithABox) {
  const auto im = importFract(fract("formula_1 8;\nlimits_enabled true;\nlimit_min -1 -2 0;\n"
                                    "limit_max 3 2 0,5;\n"),
                              "t.fract");
  EXPECT_NE(im.yaml.find("  intersection:\n    - fractal:"), std::string::npos) << im.yaml;
  EXPECT_NE(im.yaml.find("- box: {size: [2, 2, 0.25]}"), std::string::npos) << im.yaml;
  EXPECT_NE(im.yaml.find("translate: [1, 0, 0.25]"), std::string::npos) << im.yaml;
  EXPECT_NO_THROW(rm::parseScene(im.yaml, "t.yaml"));
  // An empty box is said, and the file still reads.
  const auto empty = importFract(
      fract("formula_1 8;\nlimits_enabled true;\nlimit_min 1 1 1;\nlimit_max 0 2 2;\n"), "t.fract");
  EXPECT_TRUE(hasNote(empty, "limit_max"));
  EXPECT_NO_THROW(rm::parseScene(empty.yaml, "t.yaml"));
  // Off, the limits' values change nothing and are not reported.
  const auto off = importFract(fract("formula_1 8;\nlimit_min -1 -2 0;\n"), "t.fract");
  EXPECT_EQ(off.yaml.find("intersection"), std::string::npos);
  EXPECT_FALSE(hasNote(off, "limit_min"));
}

// The rotation matrix of raymarch's `rotate: {axis, angle}` (Rodrigues' formula), degrees.
std::array<std::array<double, 3>, 3> axisAngleMatrix(double ax, double ay, double az, double deg) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az);
  const double x = ax / n, y = ay / n, z = az / n, a = deg * 3.14159265358979 / 180.0;
  const double c = std::cos(a), s = std::sin(a), t = 1.0 - c;
  return {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
           {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
           {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
}

TEST(FractImport, PrimitivesJoinTheFractalInTheirCalculationOrder) {
  const auto im = importFract(
      fract("formula_1 8;\n"
            "primitive_sphere_1_enabled true;\nprimitive_sphere_1_radius 0,5;\n"
            "primitive_sphere_1_position 1 2 3;\nprimitive_sphere_1_calculation_order 2;\n"
            "primitive_box_2_enabled true;\nprimitive_box_2_size 2 4 6;\n"
            "primitive_box_2_boolean_operator 2;\nprimitive_box_2_calculation_order 1;\n"
            "primitive_box_2_rotation 30 -40 50;\n"
            "primitive_torus_3_radius 1;\n"),  // not enabled: left out, silently
      "t.fract");
  // The box (order 1) is subtracted first, then the sphere joins: union outside, subtraction in.
  EXPECT_NE(im.yaml.find("  union:\n    - subtraction:\n        - fractal:"), std::string::npos)
      << im.yaml;
  EXPECT_NE(im.yaml.find("        - box: {size: [1, 2, 3]}"), std::string::npos) << im.yaml;
  EXPECT_NE(im.yaml.find("    - sphere: {radius: 0.5}\n      translate: [1, 2, 3]"),
            std::string::npos)
      << im.yaml;
  EXPECT_EQ(im.yaml.find("torus"), std::string::npos);
  EXPECT_FALSE(hasNote(im, "primitive_torus_3_radius"));
  EXPECT_NO_THROW(rm::parseScene(im.yaml, "t.yaml"));
  // The box's rotation: Mandelbulber evaluates Rz(50) Ry(-40) Rx(30) (p - position), so the node
  // turns by the transpose of that, read back from the axis and angle written.
  const size_t at = im.yaml.find("rotate: {axis: [");
  ASSERT_NE(at, std::string::npos) << im.yaml;
  double ax, ay, az, deg;
  ASSERT_EQ(std::sscanf(im.yaml.c_str() + at, "rotate: {axis: [%lf, %lf, %lf], angle: %lf}", &ax,
                        &ay, &az, &deg),
            4);
  const auto r = axisAngleMatrix(ax, ay, az, deg);
  const double d = 3.14159265358979 / 180.0;
  const auto rot = [&](int a, double angle) {
    std::array<std::array<double, 3>, 3> m{};
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    m[a][a] = 1.0;
    m[i][i] = m[j][j] = std::cos(angle * d);
    m[i][j] = -std::sin(angle * d);
    m[j][i] = std::sin(angle * d);
    return m;
  };
  const auto mul = [](const auto& a, const auto& b) {
    std::array<std::array<double, 3>, 3> c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    return c;
  };
  const auto mb = mul(mul(rot(2, 50.0), rot(1, -40.0)), rot(0, 30.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r[i][j], mb[j][i], 1e-6) << i << j;
  // Shapes raymarch does not have are said.
  const auto cone = importFract(fract("formula_1 8;\nprimitive_cone_1_enabled true;\n"), "t.fract");
  EXPECT_TRUE(hasNote(cone, "primitive_cone_1_enabled"));
  // Sizes Mandelbulber draws nothing with leave the primitive out, said; the file still reads.
  const auto bad = importFract(
      fract("formula_1 8;\nprimitive_sphere_1_enabled true;\nprimitive_sphere_1_radius -1;\n"
            "primitive_box_2_enabled true;\nprimitive_box_2_size 1 0 1;\n"
            "primitive_box_99999999999999999999_enabled true;\n"),
      "t.fract");
  EXPECT_TRUE(hasNote(bad, "primitive_sphere_1_radius"));
  EXPECT_TRUE(hasNote(bad, "primitive_box_2_size"));
  EXPECT_EQ(bad.yaml.find("sphere:"), std::string::npos) << bad.yaml;
  EXPECT_NO_THROW(rm::parseScene(bad.yaml, "t.yaml"));
}

TEST(FractImport, ErrorsFromTheSceneReaderNameTheFractLine) {
  // A value the importer passes on but the scene refuses: its .fract line is named.
  try {
    rm::parseScene(fract("formula_1 8;\nimage_width 0;\n"), "t.fract");
    FAIL() << "no error";
  } catch (const rm::SceneError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_NE(std::string(e.what()).find("render.width"), std::string::npos) << e.what();
  }
}

}  // namespace
