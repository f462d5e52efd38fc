// Mandelbulber example files (tests/mandelbulber/, CC-BY 4.0, see its README) imported: the scene
// tree the importer builds from them, and the fractal drawn on the pixels where Mandelbulber 2.20
// itself draws it (its own renders' coverage, stored as masks).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "backends/backends.h"
#include "engine/film.h"
#include "engine/job.h"
#include "engine/renderer.h"
#include "io/image_io.h"
#include "scene/scene.h"
#include "sdf/fractals/iteration_program.h"
#include "source_dir.h"
#include "test_support.h"

namespace {

std::string mandelbulberFile(const std::string& name) {
  return (rm::test::sourceDir() / "tests" / "mandelbulber" / (name + ".fract")).string();
}

// The share of pixels where raymarch's coverage and Mandelbulber's mask disagree.
double maskDifference(const std::string& name) {
  rm::Scene scene = rm::loadScene(mandelbulberFile(name));
  const rm::io::Image mask = rm::io::readPng(
      (rm::test::sourceDir() / "tests" / "mandelbulber" / "masks" / (name + ".png")).string());
  scene = rm::test::shrunk(std::move(scene), mask.width, mask.height, 1);
  const std::shared_ptr<const rm::CompiledScene> compiled = rm::compileScene(scene);
  const rm::RenderJob job = rm::wholeImageJob(compiled);
  rm::FilmRegion film = rm::filmFor(job);
  rm::makeRenderer(rm::Backend::Cpu, 0)->render(job, film);
  int differ = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const bool ours = film.pixel(x, y).alpha >= 0.5f;
      const bool theirs = mask.rgb[3 * (static_cast<size_t>(y) * mask.width + x)] >= 0.5f;
      differ += ours != theirs;
    }
  return static_cast<double>(differ) / (mask.width * mask.height);
}

struct Case {
  const char* name;
  double bound;  // measured, with a margin (2026-12-24)
};

class MandelbulberFile : public ::testing::TestWithParam<Case> {};

TEST_P(MandelbulberFile, DrawsTheFractalWhereMandelbulberDoes) {
#ifndef __OPTIMIZE__
  if (std::string(GetParam().name) != "iter_fog_1") GTEST_SKIP() << "unoptimised build: one file";
#endif
  const double d = maskDifference(GetParam().name);
  EXPECT_LE(d, GetParam().bound) << GetParam().name << ": " << 100.0 * d << " % of pixels differ";
}

INSTANTIATE_TEST_SUITE_P(Examples, MandelbulberFile,
                         ::testing::Values(Case{"mandelbox25_2", 0.03}, Case{"iter_fog_1", 0.04},
                                           Case{"mandelbox27", 0.03},
                                           Case{"interior_mandelbulb_power_8", 0.03},
                                           Case{"IFS_26", 0.03}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(MandelbulberFiles, TheSceneTreeHoldsTheFilesValues) {
  // mandelbox25_2.fract: its camera, image size and Mandelbox scale, as the file gives them.
  const rm::Scene s = rm::loadScene(mandelbulberFile("mandelbox25_2"));
  EXPECT_EQ(s.root.kind, rm::SceneNode::Kind::Shape);
  EXPECT_EQ(s.root.op, rm::Op::IterationProgram);
  EXPECT_EQ(s.settings.width, 1920);
  EXPECT_EQ(s.settings.height, 1080);
  EXPECT_FLOAT_EQ(s.camera.position.x, -0.7234256978394674f);
  EXPECT_FLOAT_EQ(s.camera.position.z, -6.555367696851483f);
  EXPECT_TRUE(s.camera.flipVertical);  // its legacy_coordinate_system
  // The camera on its target (2.4e-7 away): along its rotation, yaw -10 degrees.
  EXPECT_NEAR(s.camera.forward.x, std::sin(10.0 * M_PI / 180.0), 1e-5);
  // The program: one Mandelbox step, its constant after it; the Mandelbox's scale first (the
  // file leaves it at Mandelbulber's default, 2).
  ASSERT_EQ(s.root.extra.size(), static_cast<size_t>(rm::iter::kProgramFloats));
  EXPECT_EQ(s.root.extra[1], 2.0f);
  EXPECT_EQ(s.root.extra[rm::iter::kEntries], static_cast<float>(rm::iter::kFormulaOps));
  EXPECT_FLOAT_EQ(s.root.extra[rm::iter::kPool], 2.0f);
  EXPECT_FALSE(s.importNotes.empty());  // it sets things the import leaves out
}

}  // namespace
